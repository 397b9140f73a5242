// Mesh settings of a case ([mesh] section of the case file). Header-only and Gmsh-free, so the
// case library can hold them without linking the mesher.
#pragma once
#include "meshing/mesh_model.h"

namespace gearval::meshing {

// Which tooth outline is meshed.
enum class ProfileGeometry {
  generated,  // what a standard rack cutter with rounded tips generates: involute, trochoidal
              // fillet, tip circle, undercut where it occurs (the physical tooth)
  idealised,  // the analytical model's outline (seed App. B): involute down to the base circle,
              // then a straight segment parallel to the tooth axis down to the root circle
};

// What happens to the teeth far from the mesh zone.
enum class FarTeeth {
  coarse,   // kept, meshed with the far-field size (body stiffness of the full gear)
  removed,  // replaced by the root circle (smaller model; the rim loses the far teeth)
};

struct MeshSettings {
  int level = 2;                       // mesh-size level: level 0 coarsest, every level divides
                                       // all sizes by level_ratio (systematic refinement for GCI)
  ElementType element = ElementType::quad4;  // quad-dominant for quad4/quad8 (a few triangles
                                             // remain where Blossom recombination cannot pair)
  int teeth_modelled = 5;              // teeth per gear meshed finely around the mesh zone (>= 3)
  FarTeeth far_teeth = FarTeeth::coarse;
  double fillet_radius_coefficient = 0;  // cutter tip radius rho* = rho/m; 0 = c*/(1 - sin a0),
                                         // clipped to the largest radius that fits the cutter tip
  ProfileGeometry geometry = ProfileGeometry::generated;
  // Element size at the kinematic contact points relative to the built-in 0.4 m/4.5 at level 0
  // (the Hertz half-width at the case load is ~0.2-0.3 mm, two or three level-2 elements).
  double contact_size_factor = 0.35;  // fem/README.md, "Contact refinement"
  // Round on both tip corners of the finely meshed teeth [m] (an edge break). 0 = sharp corners,
  // the tooth the analytical model integrates. A sharp corner bearing on a flank (load-extended
  // contact past the kinematic path) is a singular contact with no grid-converged value up to
  // level 5; 0.05 mm removes it and moves k by -0.1...+0.04 % inside the zones (0.25 mm moved k
  // beside the switches by 2-12 %: fem/README.md, "Tip edge round").
  double tip_edge_radius = 0.05e-3;
  // Refine at the drive-flank ends (involute start, tip corner) of a pair whose kinematic contact
  // lies off the involutes (the undercut c* = 0.5 pinion at the STP->DTP switch), where the
  // contact-point refinement has no vertex to sit on: without it that switch did not converge up
  // to level 4 (fem/README.md, "Mesh convergence and the default level").
  bool refine_off_flank_contact = true;
  // With it, the involute start of such a pair's teeth gets the tip-corner size too: there the
  // undercut pinion's lip (involute meets trochoid in a convex edge) bears on the wheel; without
  // it chen2021's STP->DTP switch drifted by -0.12 % then -0.29 % per level at L2-L4 (model 0.7.0,
  // fem/README.md, "Default level").
  bool off_flank_corner_refinement = true;
  // Element size at the drive-side tip corners of the teeth with contact surfaces (both gears
  // refined around each corner), relative to the contact-point size; 0 = no corner refinement.
  // Beside the zone switches a corner carries load on the other flank past the kinematic path
  // (load-extended contact) over a patch of ~0.1 mm with a singular edge; at the fine-tooth size
  // (0.3 mm at level 2) the study did not converge there for c* = 0.25 (fem/README.md, "Corner
  // refinement").
  double corner_size_factor = 0.125;
};

// Ratio between the element sizes of consecutive levels (>= 1.3 for Roache's GCI; sqrt 2
// roughly doubles the element count per level in 2-D).
constexpr double level_ratio = 1.4142135623730951;

}  // namespace gearval::meshing
