// CalculiX input deck from an in-memory 2-D mesh: plane stress/strain, frictionless penalty
// contact on element-edge surfaces, fixed node sets, and one rigid hub loaded step by step.
//
// Units: SI throughout (m, N, Pa, N m, rad); the deck header says so.
// Numbering: the hub's reference nodes get ids max+1 (REF, translations) and max+2 (ROT,
// rotations) — ccx sizes its arrays by the largest node id, so no far-away ids.
#pragma once
#include <string>
#include <vector>

#include "fem/fem_settings.h"
#include "meshing/mesh_model.h"

namespace gearval::fem {

const char* plane_name(Plane p);                       // "stress" / "strain" / "slab"
// The material ccx's elements get for a plane state (element_name): E*, nu* for plane stress.
struct PlaneMaterial {
  double youngs_modulus = 0, poisson_ratio = 0;
};
PlaneMaterial plane_material(Plane p, double E, double nu);
const char* contact_name(ContactFormulation f);        // "node_to_surface" / "surface_to_surface"
ContactFormulation contact_for_order(bool quadratic);  // N2S for linear, S2S for quadratic (fem.md §2)

// One contact pair: names of element-edge surfaces in the mesh. The slave should be the finer
// (or convex, or more compliant) side.
struct ContactPair {
  std::string slave, master;
};

// A rigid hub: every node of `node_set` moves with the rigid body (*RIGID BODY); the REF node
// sits at `centre`. Degrees of freedom: 0 = u_x, 1 = u_y (REF node), 2 = rotation about z (ROT).
struct RigidHub {
  std::string node_set;
  double centre_x = 0, centre_y = 0;  // [m]
  int loaded_dof = 2;                 // dof that carries the load; the other two are fixed
  bool displacement_control = false;  // false: force [N] / moment [N m]; true: u [m] / rot [rad]
};

struct DeckSpec {
  std::string title;             // one line, goes into the header comment
  Plane plane = Plane::stress;
  double thickness = 0;          // out-of-plane thickness [m] (face width b)
  double youngs_modulus = 0;     // [Pa]
  double poisson_ratio = 0;
  ContactFormulation contact = ContactFormulation::node_to_surface;
  double penalty_stiffness = 0;  // contact pressure per overclosure [Pa/m]
  std::vector<ContactPair> contacts;
  std::vector<std::string> fixed_sets;     // node sets with u_x = u_y = 0
  std::vector<std::string> symmetry_x_sets;  // node sets with u_x = 0 only
  RigidHub hub;
  std::vector<double> load_steps;          // hub load per *STATIC step (cumulative value, not increment)
  double initial_increment = 1.0;          // first increment, fraction of step 1 (later steps start at 1)
  // ccx's R_n^alpha (*CONTROLS, PARAMETERS=FIELD): largest residual force / average force that
  // ends the Newton iterations; 0 keeps ccx's default (0.005).
  double residual_ratio = 0;
  std::vector<std::string> displacement_sets;  // U per node at each step end
  std::vector<std::string> reaction_sets;  // RF per node ("forces") and totals ("total force") at each step end
  bool contact_output = true;              // CSTR per slave node (expanded node ids)
};

struct DeckInfo {
  std::string text;
  int ref_node = 0, rot_node = 0;  // the hub's reference nodes
  int max_node = 0;                // largest node id in the deck
};

// Throws InputError if a referenced set/surface is missing, an element is clockwise, a node is
// unused or a face number is out of range.
DeckInfo write_deck(const meshing::Mesh& mesh, const DeckSpec& spec);

// A linear deck of one body of the mesh (Element::body), for the condensed contact solver
// (fem/condensed_contact.h): either the unconstrained stiffness matrix stored (*FREQUENCY,
// SOLVER=MATRIXSTORAGE: job.sti, job.dof), or the clamps applied and one *STATIC step under nodal
// loads with U printed for `displacement_nodes` (NSET WATCH) and RF (with totals) for the clamped
// nodes (NSET FIXED). Node ids stay the mesh's.
struct NodalLoad {
  int node = 0;
  double fx = 0, fy = 0;  // [N]
};
// Nodes of `set` (those of the deck's body; a set may span bodies) held in x and/or y.
struct Clamp {
  std::string set;
  bool x = true, y = true;
};
struct BodyDeckSpec {
  std::string title;
  Plane plane = Plane::stress;
  double thickness = 0, youngs_modulus = 0, poisson_ratio = 0;  // [m], [Pa], [-]
  int body = 0;
  std::vector<Clamp> clamps;
  // store_matrix: a step storing the unclamped stiffness; `loads`: a clamped static step under
  // them (before the matrix step if both).
  bool store_matrix = true;
  // Plane stress / strain as one layer of 3-D elements (C3D8, C3D6; linear meshes only) between
  // z = -b/2 and +b/2 with z held: the same stiffness as the CPE elements (folded, see
  // fold_layers), without ccx's expansion of 2-D elements, which takes ~40 kB per element.
  bool layered = false;
  std::vector<NodalLoad> loads;
  std::vector<int> displacement_nodes;  // printed as NSET=WATCH
};
std::string write_body_deck(const meshing::Mesh& mesh, const BodyDeckSpec& spec);

// CalculiX element name for a mesh element type, e.g. quad4 + stress -> "CPS4".
std::string element_name(meshing::ElementType t, Plane p);
// Corner nodes (indices into Element::nodes) of edge S`face` (1-based), in element order, and the
// mid-edge node index (-1 for linear elements).
struct EdgeNodes {
  int a = 0, b = 0, mid = -1;
};
EdgeNodes edge_nodes(meshing::ElementType t, int face);
// Signed area of the element's corner polygon [m^2]; > 0 for counter-clockwise.
double signed_area(const meshing::Mesh& mesh, const meshing::Element& e);

}  // namespace gearval::fem
