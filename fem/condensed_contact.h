// Frictionless contact between two linear-elastic gears, solved outside ccx.
//
// ccx assembles each gear's stiffness with its bore clamped (*FREQUENCY, SOLVER=MATRIXSTORAGE);
// gearval factorises it (Eigen sparse LDL^T) and condenses it onto the candidate contact
// constraints. The pinion's rigid hub adds one unknown, its rotation theta. Node-to-segment
// constraints (slave node against the master's edge polyline, linearised about the unloaded
// geometry: small sliding) give gap_i = g0_i + (A lambda)_i + theta a_i, and the contact forces
// lambda >= 0 [N] with torque balance -a.lambda = T minimise the complementary energy
//     1/2 lambda' A lambda + g0' lambda   subject to   lambda >= 0,  -a' lambda = T,
// a strictly convex QP whose multiplier of the equality is theta (solved exactly, no penalty).
// Candidates: slave nodes whose unloaded gap is below a window; after each solve the loaded gap
// of every other slave node is checked and the window grows until none would penetrate.
// The bore is clamped in gearval, so its rows of the stored matrix give the bore reactions. On
// request ccx re-solves each gear under the final contact forces (*STATIC); its displacements and
// reactions must reproduce the condensed ones (fem/README.md, "Condensed contact").
#pragma once
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fem/ccx_deck.h"
#include "fem/condensed_body.h"
#include "fem/fem_settings.h"
#include "meshing/mesh_model.h"
#include "util/numbers.h"

namespace gearval::fem {

// Strictly convex QP above with a dense SPD A (m x m), one equality -a'lambda = T (T > 0).
// Primal active-set method (Nocedal & Wright, Alg. 16.3). Throws std::runtime_error if no a_i < 0
// (nothing can carry the torque) or it does not converge.
struct ContactQpResult {
  Eigen::VectorXd force;  // lambda [N]
  double rotation = 0;    // theta [rad]
  Eigen::VectorXd gap;    // loaded gaps [m] (0 where lambda > 0)
  int iterations = 0;
};
ContactQpResult solve_contact_qp(const Eigen::MatrixXd& A, const Eigen::VectorXd& g0, const Eigen::VectorXd& a,
                                 double torque);

// ccx's stored stiffness matrix (job.sti: "row col value", upper triangle, 1-based; job.dof:
// "node.dof" per row). layer_offset > 0: a layered deck's (BodyDeckSpec::layered), whose node
// id + layer_offset is the back-face twin of id: both faces move alike (the mirror symmetry of
// in-plane loads), so their rows are summed into one (K folded: T' K T). Throws InputError naming
// `where` on a malformed or truncated file.
struct StoredStiffness {
  std::vector<std::array<int, 2>> dofs;  // (node id, dof 1..3) per row
  std::vector<Eigen::Triplet<double>> upper;  // upper triangle, 0-based
};
StoredStiffness parse_stored_stiffness(const std::string& sti, const std::string& dof, const std::string& where,
                                       int layer_offset = 0);
// The same, streaming the .sti file (ToolError if it cannot be opened).
StoredStiffness read_stored_stiffness(const std::filesystem::path& sti, const std::filesystem::path& dof,
                                      const std::string& where, int layer_offset = 0);

struct CondensedPair {
  std::string slave_surface, master_surface;  // names in Mesh::surfaces
  int slave_body = 0;                         // 0 pinion, 1 wheel
};

// The rigid motion of body 0's clamped nodes that the load drives: a rotation about `centre`
// (the pinion hub; load = torque [N m]) or a translation along the unit `direction` (load = force
// [N]). Its displacement field per unit amplitude is z x (x - centre), or direction.
struct RigidMode {
  bool rotation = true;
  std::array<double, 2> centre{}, direction{};
};

struct CondensedRequest {
  std::string name;               // job label
  std::filesystem::path dir;      // work directory (one sub-directory per ccx job)
  Plane plane = Plane::stress;
  double thickness = 0, youngs_modulus = 0, poisson_ratio = 0;
  std::array<std::string, 2> body_names = {"pinion", "wheel"};  // bodies 0 and 1 (job names)
  std::array<std::vector<Clamp>, 2> clamps;  // body 0: moved rigidly by the mode; body 1: fixed
  RigidMode mode;
  std::vector<CondensedPair> pairs;
  std::vector<double> loads;      // mode loads, ascending [N m] or [N]
  std::vector<int> watch_nodes;   // nodes whose displacements are reported at every load
  int threads = 1;
  double timeout_s = 3600;
  bool keep_heap = true;
  double candidate_window = 10e-6;  // first candidates: unloaded gap below this [m]
  bool ccx_recheck = true;          // ccx re-solves both bodies under the final forces (a check)
  // Re-project the constraints on the geometry deformed at the middle load and solve again until
  // no contact point moves by more than sliding_tolerance [m] (finite sliding); false: the
  // projection of the unloaded geometry (small sliding).
  bool finite_sliding = true;
  double sliding_tolerance = 1e-8;
  // A surface vertex turning outward by more than this is a convex corner [rad] (fem.condensed_
  // corner_angle_deg): meshed involute vertices turn up to 6.1 deg (level 0), an undercut lip 9.6,
  // a tooth tip corner ~57.
  double corner_angle = 7.0 * pi / 180.0;
  // Mortar (segment-to-segment) rows for the slave nodes instead of node-to-segment ones: a slave
  // node's gap is its shape-function-weighted mean gap over its edges, so a loaded slave corner
  // spreads its force over the master under its edge instead of pressing one point (fem/README.md,
  // "Mortar rows"). Gauss points whose slave edge faces the master at more than
  // mortar_facing_angle [rad] add nothing (flank on flank: < 5 deg; a tooth tip face: ~60).
  bool mortar = false;
  double mortar_facing_angle = 30.0 * pi / 180.0;
  // Bodies condensed beforehand (condense_body), both or neither; without them both are condensed
  // here on `mesh`. Each is the body of `mesh` turned rigidly by `angle` about `centre` from the
  // mesh it was condensed on (`own_mesh`, whose node ids are this mesh's minus `node_offset`).
  struct PlacedBody {
    const CondensedBody* body = nullptr;
    const meshing::Mesh* own_mesh = nullptr;
    double angle = 0;
    std::array<double, 2> centre{};
    int node_offset = 0;
  };
  std::array<PlacedBody, 2> bodies;
  // Initial separation of surface nodes beyond what the mesh geometry gives [m], e.g. the wear
  // depth of a worn flank on a healthy mesh (fem.wear_representation = "gap"): a row's gap grows by
  // the separations of its slave and master points, interpolated like the points themselves.
  std::map<int, double> separation;
};

struct CondensedState {
  double load = 0, amplitude = 0;       // [N m] / [N], and the mode's rotation [rad] / translation [m]
  std::vector<double> pair_force;       // per request pair [N]
  std::map<int, std::array<double, 2>> displacement;  // watch nodes [m] (body 0: with its rigid motion)
  std::vector<double> force;            // per contact constraint [N]
  std::vector<std::array<double, 2>> position;  // the constraints' slave nodes [m]
  int active = 0;                       // constraints in contact
  // Smallest loaded gap of a master node against the slave surface [m], < 0 an overlap that
  // single-pass node-to-segment contact does not prevent (a master corner pressing into the
  // slave's flank between its nodes).
  double master_gap = 0;
  int master_gap_node = 0;              // where
  double master_gap_g0 = 0;             // its unloaded gap [m]
};

struct CondensedResult {
  std::vector<CondensedState> states;   // one per request load
  // Reactions K_cf u_f at body 1's clamped nodes at the middle request load.
  std::vector<int> support_ids;
  std::vector<std::array<double, 2>> support_forces;  // [N]
  // With ccx_recheck: max |u_ccx - u_condensed| / max |u_condensed| over the loaded nodes, and the
  // same for the bore reactions; NaN without.
  double recheck_displacement = std::numeric_limits<double>::quiet_NaN();
  double recheck_reaction = std::numeric_limits<double>::quiet_NaN();
  int candidates = 0, rounds = 0, qp_iterations = 0;
  int corner_constraints = 0;    // master-side convex corners constrained from both sides
  // Small-sliding check at the middle load: the largest distance a contact point slid along the
  // master surface (undeformed coordinates) [m], and the exact gap with the largest magnitude of
  // the constraints in contact on the deformed geometry [m] (> 0 open, < 0 overlap).
  double sliding = 0, sliding_gap = 0;
  // Smallest exact gap of a master node to the deformed slave surface at the middle load [m]
  // (< 0: it lies inside), and which node.
  double master_penetration = std::numeric_limits<double>::infinity();
  int master_penetration_node = 0;
  int sliding_iterations = 0;    // re-projection passes (finite_sliding)
  double sliding_shift = 0;      // the last pass's largest move of a contact's master point [m]
  int dofs_pinion = 0, dofs_wheel = 0;
  double wall_s = 0;             // ccx runs + factorisation + QP [s]
  double ccx_s = 0;              // of which ccx [s]
  double factor_s = 0, columns_s = 0, qp_s = 0;  // factorisations, K^-1 b columns, QPs [s]
  long max_rss_kb = 0;           // largest ccx child
  std::vector<std::string> warnings;
};

// Throws ToolError (ccx failed, or a check of the matrix path failed) or InputError. Writes
// request.dir/condensed.txt: candidates, rounds, active constraints, recovery error, timings.
CondensedResult solve_condensed(const meshing::Mesh& mesh, const CondensedRequest& request);

}  // namespace gearval::fem
