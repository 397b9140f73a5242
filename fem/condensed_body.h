// One linear-elastic body condensed onto its contact nodes: ccx assembles its stiffness once
// (*FREQUENCY, SOLVER=MATRIXSTORAGE), gearval clamps it, factorises it (CHOLMOD supernodal
// Cholesky) and solves for a unit load at every dof of the load nodes, keeping the displacements at
// the nodes of interest (the compliance block) and the internal forces at the clamped dofs. A
// contact solve at any placement then needs only this block: the body moves rigidly, so a load
// and its displacement turn with it.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fem/ccx_deck.h"
#include "meshing/mesh_model.h"

namespace gearval::fem {

struct CondensedBody {
  int body = 0;                     // Element::body of the elements condensed
  std::vector<int> load_nodes;      // node ids, ascending
  std::vector<int> interest_nodes;  // node ids, ascending, every load node among them
  // Displacement (x, y) of interest node i per unit load (x, y) at load node j [m/N]: rows
  // 2 i + {0, 1}, columns 2 j + {0, 1}. Zero where a dof is clamped.
  Eigen::MatrixXd compliance;
  std::vector<std::array<int, 2>> support_dofs;  // clamped (node, dof 1 | 2)
  Eigen::MatrixXd support;          // internal force K_cf u at them per unit load [N/N]
  int free_dofs = 0;
  // Cost (metadata, never in data files): ccx, reading its matrix, factorisation, condensation.
  double ccx_s = 0, read_s = 0, factor_s = 0, condense_s = 0;
  long max_rss_kb = 0;
  // BodyCondensation::check: ccx's static solve against the block, max |du| / max |u| and the same
  // for the support forces (NaN without the check).
  double check_displacement = std::numeric_limits<double>::quiet_NaN();
  double check_reaction = std::numeric_limits<double>::quiet_NaN();
  double check_s = 0;

  int interest_index(int node) const;  // position in interest_nodes, -1 if absent
  int load_index(int node) const;      // position in load_nodes, -1 if absent
};

struct BodyCondensation {
  std::string name;                 // job label
  std::filesystem::path dir;        // ccx work directory
  Plane plane = Plane::stress;
  double thickness = 0, youngs_modulus = 0, poisson_ratio = 0;
  int body = 0;
  std::vector<Clamp> clamps;
  std::vector<int> load_nodes, interest_nodes;  // any order; load nodes are added to the interest
  int threads = 1;
  double timeout_s = 3600;
  bool keep_heap = true;
  // The check of the matrix path (reading, dof map, clamping, factorisation, condensation): ccx
  // also solves the body statically, in the same run, under loads at every 16th load node, and its
  // displacements and support forces must agree with the block's to ccx's printed precision.
  bool check = true;
};

// Throws ToolError (ccx failed or wrote no matrix; the matrix is not positive definite; the check
// failed) or InputError (a node is not on the body).
CondensedBody condense_body(const meshing::Mesh& mesh, const BodyCondensation& request);

// ccx's static solve of the body (job `name` in `dir`) under nodal loads (node ids of `mesh`, the
// body's frame [N]) against the block: the largest displacement difference at the loaded nodes and
// the largest displacement there, the same for the support forces [m], [N]. Throws ToolError if ccx
// fails or prints no force at a clamped dof.
struct CcxAgreement {
  double displacement_diff = 0, displacement_max = 0, support_diff = 0, support_max = 0;
  double wall_s = 0;
  long max_rss_kb = 0;
};
CcxAgreement ccx_agreement(const meshing::Mesh& mesh, const BodyCondensation& request, const CondensedBody& body,
                           const std::map<int, std::array<double, 2>>& loads, const std::string& name,
                           const std::filesystem::path& dir);

// Binary image (host byte order) appended to / read from a byte string.
void append_condensed_body(std::string& out, const CondensedBody& b);
CondensedBody read_condensed_body(const std::string& in, std::size_t& pos, const std::string& where);

}  // namespace gearval::fem
