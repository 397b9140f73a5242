// FE-chain self-tests with exact answers: they run the same deck writer, runner and readers as
// the gear-pair solves, so a broken torque path or contact setup shows up in seconds.
#pragma once
#include <filesystem>

#include "fem/ccx_deck.h"

namespace gearval::fem {

// Thick annulus a..b, thickness t, rim fixed, hub a rigid body carrying torque T (same *RIGID BODY
// + ROT-node torque path as the pinion bore). Exact: theta = T/(4 pi G t) (1/a^2 - 1/b^2).
struct AnnulusResult {
  double rotation = 0;        // FE hub rotation [rad]
  double exact_rotation = 0;  // [rad]
  double rim_moment = 0;      // moment of the rim reactions about the centre [N m] (= -T)
  int nodes = 0;
};
AnnulusResult annulus_torsion(const std::filesystem::path& dir, double a, double b, double t, double torque,
                              double youngs_modulus, double poisson_ratio, int radial, int circumferential,
                              bool quadratic);

// Plane-strain cylinder (radius R) on a flat, both of the same material, frictionless penalty
// contact, pressed by a prescribed approach of the cylinder's top; load per unit length P from the
// block's reactions. Hertz: b_H = sqrt(8 P R (1 - nu^2) / (pi E)) for two equal bodies
// (E* = E / (2 (1 - nu^2))), p0 = 2 P / (pi b_H).
struct HertzResult {
  double load_per_length = 0;       // P [N/m] (full model)
  double half_width = 0;            // FE, from a least-squares fit of p^2 = p0^2 (1 - x^2/b^2) [m]
  double peak_pressure = 0;         // FE fit p0 [Pa]
  double max_nodal_pressure = 0;    // largest sampled contact pressure (node for N2S, element mean for S2S) [Pa]
  double exact_half_width = 0;      // [m]
  double exact_peak_pressure = 0;   // [Pa]
  int contact_nodes = 0;
};
HertzResult hertz_line_contact(const std::filesystem::path& dir, double radius, double approach,
                               double youngs_modulus, double poisson_ratio, double size_at_contact,
                               double penalty_factor, ContactFormulation contact);
// The same contact through the condensed solver (fem/condensed_contact.h): the cylinder's top is
// the rigid body pushed down by the force per unit length P [N/m] (exact contact, no penalty);
// ccx re-solves both bodies as a check. P in the result comes from the block's reactions.
HertzResult hertz_line_contact_condensed(const std::filesystem::path& dir, double radius, double load_per_length,
                                         double youngs_modulus, double poisson_ratio, double size_at_contact,
                                         bool finite_sliding = false, bool mortar = false);

// Beam `length` x `depth`, thickness t, in pure bending under an end moment M [N m]: x = 0 held in
// x, its centre in y; the end x = length loaded by the consistent nodal forces of the linear
// traction -M y / I (quad8: Simpson's weights, exact). The exact 2-D solution is quadratic, so
// quad8 elements reproduce it: the end-centre deflection is M L^2 / (2 E' I), I = t d^3 / 12, with
// E' = E in plane stress and E / (1 - nu^2) in plane strain (the slab has no exact value).
struct BeamResult {
  double deflection = 0;        // FE u_y at (length, 0) [m]
  double plane_stress = 0;      // exact, plane stress [m]
  double plane_strain = 0;      // exact, plane strain [m]
};
BeamResult beam_bending(const std::filesystem::path& dir, double length, double depth, double t, double moment,
                        double youngs_modulus, double poisson_ratio, int cells_x, int cells_y, Plane plane);

}  // namespace gearval::fem
