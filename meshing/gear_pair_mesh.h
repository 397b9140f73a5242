// 2-D finite-element model of a (worn) spur gear pair at one pinion rotation, meshed with Gmsh
// in a child process. This is the interface fem/ codes against.
//
// Global frame (all SI, z = 0):
//   * pinion centre at (0, 0), wheel centre at (a, 0), a = centre distance;
//   * the pinion drives COUNTER-CLOCKWISE (positive torque about +z), the wheel turns clockwise;
//   * the line of action runs from the pinion base-circle tangent point
//       T1 = r_b1 (cos a0, -sin a0)   in the direction   d = (sin a0, cos a0);
//     contact point of pair j:  X_j = T1 + r_b1 xi_1,j d   (xi = roll angle = tan of the local
//     pressure angle); the force of the pinion on the wheel acts along +d.
//   * theta is GearPair's pinion rotation (analytic/gear_geometry.h): theta = 0 is the start of
//     contact of pair 0 (wheel tip on the pinion's lowest point of contact). Geometry is periodic
//     in theta with the mesh period 2 pi / z1.
// Drive flanks: the pinion's driving flank and the wheel's driven flank. Only these carry
// contact surfaces, so the coast side (which also touches at zero backlash) never closes.
//
// Mesh contents (meshing/mesh_model.h), ids compact and 1-based, only nodes used by elements:
//   element_sets  "pinion", "wheel"                       (Element::body 0 = pinion, 1 = wheel)
//   node_sets     "pinion_bore", "wheel_bore"             (nodes on the bore circles)
//   surfaces      "pinion_bore", "wheel_bore"             (bore edges, for plotting/coupling)
//                 ContactPair::pinion_surface / wheel_surface, e.g. "pinion_flank_1": element
//                 edges (Face) on the involute part of one drive flank (fillet excluded), listed
//                 from the root towards the tip; "<gear>_root_<j>" and "<gear>_tip_<j>": the
//                 drive-side fillet (or straight root) and the tip land of the same tooth (fem/
//                 may join them to the flank for tip-corner contact).
// Elements are counter-clockwise in CalculiX order. For quad4/quad8 requests the mesh is
// quad-dominant: a few tri3/tri6 elements may remain (check Element::type per element).
#pragma once
#include <array>
#include <memory>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "analytic/gear_geometry.h"
#include "analytic/wear_state.h"
#include "meshing/mesh_model.h"
#include "meshing/mesh_settings.h"

namespace gearval::meshing {

struct MeshRequest {
  double theta = 0;                           // pinion rotation [rad] (GearPair convention)
  const analytic::WearState* wear = nullptr;  // nullptr = healthy; depth along the profile normal
  MeshSettings settings;                      // usually Case::mesh, possibly overridden by the CLI
  double timeout_seconds = 600;               // the Gmsh child is killed after this (ToolError)
};

// One tooth pair that can be in contact during the mesh cycle starting at theta.
struct ContactPair {
  int pair = 0;                    // GearPair pair index j at the reduced theta: 0 entering,
                                   // 1 leaving, -1 the next pair to enter
  bool in_contact = false;         // kinematics (unloaded, rigid): contact point on the path
  bool on_flanks = false;          // the contact point lies on both modelled involutes (false
                                   // e.g. where the pinion's undercut reaches above its lowest
                                   // point of contact, c* = 0.5); surfaces exist either way
  analytic::PairContact kinematics;  // rolls, alpha1, y at the reduced theta
  std::array<double, 2> contact_point{};  // X_j on the line of action [m] (also when the pair
                                          // is out of contact: then it lies off the flank)
  std::string pinion_surface, wheel_surface;  // names in Mesh::surfaces
  // Measured on the MESH (element edges) on the line X_j + t d: distance between the two drive
  // flanks, > 0 gap, < 0 overlap [m]; NaN unless on_flanks. Both flanks carry a mesh node where
  // that line crosses them, so healthy pairs give ~1e-17 m and worn pairs their exact wear gap.
  double gap = 0;
  // The same gap on the exact (worn) curves [m]: 0 for healthy flanks and for the worn pair
  // that touches after the wear closure, the remaining wear gap for the other pair.
  double wear_gap = 0;
  // Off the involutes (in_contact, !on_flanks): the smallest signed distance between the pair's
  // drive-side surfaces (flank, root, tip of both teeth), node to edge both ways, > 0 gap [m];
  // NaN otherwise. There is no kinematic point to aim at, so this is what shows a preload.
  double surface_gap = std::numeric_limits<double>::quiet_NaN();
};

struct MeshQuality {
  std::size_t elements = 0, nodes = 0;
  std::size_t tri = 0, quad = 0;   // element counts by shape
  double min_scaled_jacobian = 0;  // min over elements of det J / (|J_1| |J_2|) at corners (and
                                   // Gauss points for quadratic elements); 1 = square/equilateral
  double max_aspect_ratio = 0;     // longest / shortest corner-to-corner edge
  double min_signed_area = 0;      // [m^2], > 0 means all elements counter-clockwise
  std::array<double, 2> min_area_at{};  // [m] centroid of that element (where to look)
  double min_jacobian_ratio = 0;   // min over elements of min det J / max det J over the nodes
                                   // and Gauss points (curved quadratic elements; 1 if affine)
};

struct GearPairModel {
  Mesh mesh;
  std::array<double, 2> pinion_centre{}, wheel_centre{};  // [m]
  double theta = 0;           // requested pinion rotation [rad]
  double theta_reduced = 0;   // theta mod mesh period: the rotation actually applied [rad]
  double wheel_rotation = 0;  // conjugate wheel rotation applied, -(z1/z2) theta_reduced [rad]
                              // (about the wheel centre, counter-clockwise positive), plus
                              // wear_closure / r_b2 for worn flanks
  double wear_closure = 0;    // smallest wear gap of the in-contact pairs, closed by that
                              // extra wheel rotation [m]
  // Rigid rotation of each body about its centre relative to its gear body mesh (GearBodies):
  // theta_reduced and wheel_rotation [rad].
  std::array<double, 2> body_rotation{};
  std::vector<ContactPair> pairs;  // increasing pinion roll (entering side first)
  double pinion_base_radius = 0, wheel_base_radius = 0;  // r_b1, r_b2 [m] (lever arms)
  MeshQuality quality;
  double mesh_seconds = 0;    // wall time of the Gmsh child (metadata: never write into data)
  std::vector<std::string> warnings;  // e.g. undercut, wear taper, Gmsh warnings
};

// Builds the model. Throws InputError for an impossible geometry or request (message names the
// case and theta), ToolError if Gmsh refuses, crashes or times out (names case, theta and
// Gmsh's message). Deterministic: the same inputs give the same mesh, byte for byte.
// case_name labels the messages.
GearPairModel build_gear_pair_mesh(const analytic::GearPairParameters& gear,
                                   const MeshRequest& request, const std::string& case_name);

MeshQuality mesh_quality(const Mesh& mesh);

// Both gears meshed once, each alone, with its teeth where they stand at pinion rotation 0 (no
// wear closure): every drive flank that carries a contact surface (teeth -1, 0, 1) is meshed at
// the contact size over its whole length, its tip corners at the corner size, and so is the flank
// where the other gear's tip corner (and undercut lip) passes. A position is the same mesh turned
// rigidly (place_gear_bodies), so a gear's stiffness is assembled and condensed once.
struct BodyMeshRequest {
  const analytic::WearState* wear = nullptr;  // meshed worn flanks (fem.wear_representation = geometry)
  MeshSettings settings;
  double timeout_seconds = 600;
};
struct GearBodies {
  analytic::GearPairParameters params;
  MeshSettings settings;
  bool worn_geometry = false;       // flanks meshed worn
  std::array<Mesh, 2> body;         // pinion, wheel; each with ids of its own, Element::body 0 / 1,
                                    // node set "<gear>_bore", surfaces as in GearPairModel::mesh
  std::array<MeshQuality, 2> quality;
  double mesh_seconds = 0;          // metadata
  std::vector<std::string> warnings;
  std::array<std::string, 2> mesh_log;  // each gear's Gmsh output; not stored with the bodies
};
GearBodies build_gear_bodies(const analytic::GearPairParameters& gear, const BodyMeshRequest& request,
                             const std::string& case_name);

// The pair at pinion rotation theta from the bodies: pinion turned by theta_reduced, wheel by its
// conjugate rotation plus the closure of `wear` (the worn flanks whose smallest gap along the line
// of action is closed; for healthy-meshed bodies the wear enters the contact as a separation).
// Gaps and surfaces as build_gear_pair_mesh gives them; wheel ids follow the pinion's.
GearPairModel place_gear_bodies(const GearBodies& bodies, double theta, const analytic::WearState* wear,
                                const std::string& case_name);

// Wear depth of each gear's drive flank, along its normal, at a point `radius` from the gear
// centre [m]: the tapered depth the worn outline is built from (FlankWearProfile), at the roll of
// the healthy involute through that radius; 0 below the involute start.
class FlankWearDepth {
 public:
  FlankWearDepth(const analytic::GearPairParameters& gear, const MeshSettings& settings,
                 const analytic::WearState& wear);
  ~FlankWearDepth();
  double at_radius(int body, double radius) const;
  double at_roll(int body, double roll) const;
  // On the drive-side root curve, `s` [m] of arc below the involute start (root_wear_depth).
  double at_root(int body, double s) const;
  // The depth at every corner node of the model's drive-side contact surfaces (node id -> [m]):
  // flank and tip nodes at the roll of their radius, root nodes by their distance from the
  // involute start (the root surface's outermost node; chord for arc length).
  std::map<int, double> separations(const GearPairModel& model) const;

 private:
  struct Gear;
  std::array<std::unique_ptr<Gear>, 2> gear_;
};

}  // namespace gearval::meshing
