// Gmsh meshing of gear outlines in a forked child process: a crash, abort or hang inside libgmsh
// cannot take gearval down; it comes back as a ToolError with Gmsh's own messages.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "meshing/gear_outline.h"
#include "meshing/mesh_model.h"

namespace gearval::meshing {

// Target element sizes [m] and the distances [m] over which they grade.
struct SizeField {
  double h_contact = 0;   // at the kinematic contact points (GearOutline::refine_points)
  double h_fine = 0;      // on the curves of the finely modelled teeth
  double h_far = 0;       // everywhere else
  double contact_dist_min = 0, contact_dist_max = 0;  // h_contact up to min, h_far beyond max
  double fine_dist_max = 0;                           // h_fine on the curve, h_far beyond
  // At the tip corners of every outline (GearOutline::corner_points), in both gears: a corner
  // bearing on the other gear's flank needs both sides refined. Size h_corner at the corner,
  // growing linearly to h_fine at corner_dist. 0 = off.
  double h_corner = 0, corner_dist = 0;
  // On every tip edge round of this gear (OutlineCurve::edge_round), growing linearly to h_fine
  // at corner_dist. A round of 0.05 mm beside h_fine elements would leave slivers. 0 = off.
  double h_round = 0;
  // Relative precision of the integral of 1 / h along a curve that places its nodes (Gmsh's
  // Mesh.LcIntegrationPrecision; Gmsh's default 1e-9 costs seconds per gear on the splined flanks
  // of a fine mesh, 1e-6 a tenth of that for a node count within 0.2 %).
  double integration_precision = 1e-9;
};

// Mesh of one gear as Gmsh returned it (Gmsh node tags, not yet compacted or oriented).
struct RawMesh {
  std::vector<std::size_t> node_tags;
  std::vector<double> xy;  // 2 per node
  struct Element {
    int gmsh_type = 0;     // 2 tri3, 3 quad4, 9 tri6, 16 quad8
    std::vector<std::size_t> nodes;
  };
  std::vector<Element> elements;
  // Per outline curve (GearOutline::curves, then GearOutline::bore): the curve's line elements
  // (2 or 3 node tags each) and the nodes classified on its interior.
  std::vector<std::vector<std::vector<std::size_t>>> curve_lines;
  std::vector<std::vector<std::size_t>> curve_nodes;
};

struct MesherResult {
  std::vector<RawMesh> gears;         // one per outline, same order
  std::vector<std::string> warnings;  // Gmsh warnings
  std::string log;                    // Gmsh's whole terminal output (timings, warnings)
  double seconds = 0;                 // wall time of the child
};

// Meshes every outline (one Gmsh model each) in a child process. `context` ("case X, theta Y")
// prefixes every error. Throws ToolError on a Gmsh error, crash, timeout or garbled output.
// algorithm: Gmsh's Mesh.Algorithm, 0 = the default choice (5 for quads, 6 for triangles);
// tests pass 8, which segfaults in Gmsh 4.8.4, to exercise the crash path.
// shared_corners: every outline is refined at the corner_points of all outlines (a pair meshed in
// place, where one gear's corner bears on the other's flank); false: at its own only (a gear meshed
// alone, whose corner_points already hold where the other gear's corners pass).
MesherResult mesh_outlines(const std::vector<const GearOutline*>& outlines, const SizeField& sizes,
                           ElementType type, const std::string& context, double timeout_seconds,
                           int algorithm = 0, bool shared_corners = true);

}  // namespace gearval::meshing
