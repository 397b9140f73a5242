// FE reference settings of a case ([fem] section of the case file). Header-only, so the case
// library can hold them without linking the FE library.
#pragma once
#include <vector>
#include "util/numbers.h"

namespace gearval::fem {

// The 2-D section's state through the face width b. stress: plane stress (sigma_zz = 0), exact:
// ccx's plane-strain elements with E* = E (1 + 2 nu) / (1 + nu)^2, nu* = nu / (1 + nu), which give
// the plane-stress in-plane stiffness identically. strain: plane strain (eps_zz = 0). slab: ccx's
// own plane-stress elements (CPS*), which are one layer of 3-D elements b thick with the thickness
// strain free but linear through b and coupled by transverse shear: over a bending-dominated
// section b thick (a tooth) they fall between plane stress and plane strain (a 5 mm deep, 14 mm
// wide cantilever deflects 6.5 % less than in plane stress, at any mesh density).
enum class Plane { stress, strain, slab };
enum class ContactFormulation { node_to_surface, surface_to_surface };
// What the pinion hub is loaded with: the torque T (CLOAD on the rigid hub), or prescribed
// rotations bracketing the one that gives T, with the torque measured from the wheel-bore
// reactions (ccx 2.20's surface-to-surface contact makes no contact elements in the first
// iteration, so a torque-loaded pinion is free and the system singular; fem/README.md).
enum class LoadControl { automatic, torque, rotation };
// Which tooth edges carry contact: the involute only, or fillet + involute + tip land (a loaded
// tip corner near the zone switches slides past the end of an involute-only surface).
enum class ContactExtent { involute, tooth };
// Which gear is the slave of a pair (node-to-surface is not symmetric): always one gear, or per
// pair the gear whose tip is nearer the contact point, so the convex tip corner is a slave node
// pressing on the other gear's smooth flank instead of a master corner that slave nodes slip off.
enum class SlaveChoice { tip_side, pinion, wheel };
// Which levels a level's GCI comes from in the convergence study (fem/README.md, "Mesh convergence").
// Who solves the contact: ccx (penalty contact inside its Newton loop, the reference up to
// model 0.10.0), or gearval on ccx's stiffness matrices (fem/condensed_contact.h): exact
// frictionless node-to-segment contact, one factorisation per gear instead of 55-97 Newton
// iterations of the pair.
enum class ContactSolver { ccx, condensed };
// How a worn state enters the condensed FE reference: the wear depth as an initial separation of
// the healthy flanks in the gap function (the bodies are condensed once for every wear state), or
// the worn profile meshed (new bodies per wear state; the check of the former).
enum class WearRepresentation { gap, geometry };
enum class GciReference {
  finest_triplet,  // Roache's GCI of every level against the Richardson extrapolate of the three
                   // finest levels solved: u_L = Fs |k_L - k_ext| / k_L (the finest level's is its
                   // GCI_fine); a coarse level is judged by the best estimate of the exact answer
  own_triplet,     // GCI_fine of the triplet in which L is the finest level (L and the two coarser
                   // ones): a level is judged by coarser grids only; none for the two coarsest
};

struct FemSettings {
  Plane plane = Plane::stress;  // plane stress with thickness b (most TVMS papers), strain or slab
  // Condensed by default: with mortar rows and the 0.05 mm tip edge round its study certifies the
  // default level at a fraction of ccx's time and memory. ccx's own penalty contact
  // (surface-to-surface) remains the cross-check (fem/README.md).
  ContactSolver contact_solver = ContactSolver::condensed;
  // Condensed solver: ccx re-solves both gears under the final contact forces at every n-th
  // position of a run (the first, n + 1-th, ...): a check of the matrix path, 7 s of a 20 s solve
  // at level 3, and the same code for every position (fem/README.md, "Condensed contact").
  int condensed_recheck_every = 8;
  // Condensed solver: each gear meshed and condensed once and placed rigidly at every position
  // (false), or the pair re-meshed at each position with nodes on the kinematic contact points and
  // both gears condensed for that position alone (true: the cross-check, about 15 x slower).
  bool mesh_per_position = false;
  WearRepresentation wear_representation = WearRepresentation::gap;
  // Condensed solver: constraints linearised about the unloaded geometry (small sliding), or
  // re-projected on the deformed geometry until the contact points stop moving (finite sliding;
  // fem/README.md, "Condensed contact").
  bool condensed_finite_sliding = true;
  // Condensed solver: a vertex of a contact surface that turns outward by more than this [rad] is a
  // convex corner, constrained against the other surface too (fem/README.md, "Condensed contact").
  double condensed_corner_angle = 7.0 * pi / 180.0;
  // Condensed solver: node-to-segment rows for the slave nodes, or mortar (segment-to-segment) rows
  // (fem/README.md, "Mortar rows").
  bool condensed_mortar = true;
  bool contact_auto = false;  // true: formulation from the element order (fem.md §2) ...
  ContactFormulation contact = ContactFormulation::surface_to_surface;  // ... else this one
  ContactExtent contact_extent = ContactExtent::tooth;
  LoadControl load_control = LoadControl::automatic;  // torque for N2S, rotation for S2S
  SlaveChoice slave = SlaveChoice::tip_side;
  // Penalty K = penalty_factor * E / h [Pa/m], h the mean element-edge length on the drive
  // flanks: a stiffness relative to the contact elements' own, so it scales with refinement.
  // 100 since model 0.9.0: the tip-corner elements are h/8, and at 10 S2S was still 0.5 % soft
  // there at every level (10 -> 100: +0.81 / +0.52 / +0.52 % at L1-L3; 100 -> 1000: +0.04 %).
  double penalty_factor = 100.0;
  int level = 3;          // mesh level of FE solves (overrides mesh.level): chen2021's study
                          // certifies level 2 (largest GCI 0.710 %), level 3 has 0.430 %
                          // (fem/README.md, "Default level")
  int positions = 24;     // positions per mesh period (sweep default)
  std::vector<double> cycles = {0.0, 2.25e5};  // wear states a campaign solves (Table 2's)
  int threads = 1;        // ccx threads per solve: positions run in parallel instead (fem.md §4)
  // Wall-clock limit per ccx solve [s]. A guard against a hung solve, not a budget: at level 4 a
  // solve took 311-568 s two at a time on 2 cores, and a campaign runs three at once (the study's
  // two beside a sweep's), so 900 s would be too close.
  double timeout = 3600;
  bool ccx_keep_heap = true;  // CcxJob::keep_heap: faster solves, higher peak memory
  double tangent_step = 0.1;  // tangent stiffness from extra steps at (1 -/+ this) T
  // Rotation control: solve a centred pass at the bracketing pass's interpolated rotations of
  // (1 - s) T, T, (1 + s) T, or take k and k_t from the bracketing pass's samples (10 % apart).
  bool centred_pass = false;
  // ccx's Newton stopping ratio R_n^alpha (largest residual / average nodal force). ccx's 0.005
  // stalls at a residual floor of ~1e-5 of the contact force in a few contact states (the
  // iterations repeat the same correction): fem/README.md, "Solver tolerance".
  double residual_ratio = 0.05;
  double first_increment = 0.5;  // first load increment, fraction of step 1 (fem/README.md)
  // ... at the load-extended positions (theory STP within extended_window * P of a switch): there
  // a tip corner starts bearing during step 1 and ccx loses 12-22 iterations per failed attempt
  // while the contact set flips; a small start avoids them (fem/README.md, "Period benchmark").
  double first_increment_extended = 0.05;
  // Convergence study (gearval fem --convergence, campaigns): its levels and how a level's GCI is
  // attributed. finest_triplet needs two levels above fem.level to certify fem.level.
  std::vector<int> convergence_levels = {2, 3, 4, 5};
  GciReference gci_reference = GciReference::finest_triplet;
};

}  // namespace gearval::fem
