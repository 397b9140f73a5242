// FE-chain self-tests against exact solutions (need ccx): the torque -> rigid hub -> rotation
// path of the gear solves (Lamé annulus), and frictionless penalty contact (Hertz line contact).
#include <catch2/catch.hpp>
#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "fem/selftest.h"
#include "tolerance.h"

using namespace gearval::fem;
using gearval::test::near;
namespace fs = std::filesystem;

namespace {
fs::path work(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gearval_fem_selftest_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

TEST_CASE("Annulus in torsion through the rigid hub: exact rotation within 0.2 %", "[fem][requires_ccx]") {
  // Requirement: the same *RIGID BODY + ROT-node torque path as the pinion bore reproduces
  // theta = T/(4 pi G t) (1/a^2 - 1/b^2) (a = 20 mm, b = 40 mm, t = 14 mm, T = 302 N m).
  for (bool quadratic : {false, true}) {
    const auto r = annulus_torsion(work(quadratic ? "annulus8" : "annulus4"), 0.02, 0.04, 0.014, 302.0, 210e9, 0.3,
                                   quadratic ? 8 : 16, quadratic ? 64 : 128, quadratic);
    INFO("quadratic " << quadratic << " rotation " << r.rotation << " exact " << r.exact_rotation);
    CHECK(r.exact_rotation == near(3.98496e-5, 1e-5));  // closed form, evaluated by hand
    CHECK(r.rotation == near(r.exact_rotation, 2e-3));
    // Equilibrium: the rim reactions balance the hub torque.
    CHECK(r.rim_moment == near(-302.0, 1e-4));
  }
}

TEST_CASE("2-D Hertz line contact: half-width and peak pressure within 3 %", "[fem][requires_ccx]") {
  // Requirement: frictionless penalty contact between element-edge surfaces (the flank contact
  // of the gear model) reproduces Hertz for a steel cylinder R = 10 mm on a steel flat.
  for (auto f : {ContactFormulation::node_to_surface, ContactFormulation::surface_to_surface}) {
    const auto r = hertz_line_contact(work(contact_name(f)), 0.01, 5e-6, 210e9, 0.3, 1e-5, 10.0, f);
    INFO(contact_name(f) << ": P " << r.load_per_length << " N/m, b " << r.half_width << " (exact "
                         << r.exact_half_width << "), p0 " << r.peak_pressure << " (exact "
                         << r.exact_peak_pressure << "), nodes " << r.contact_nodes);
    CHECK(r.load_per_length > 1e5);
    CHECK(r.half_width == near(r.exact_half_width, 0.03));
    CHECK(r.peak_pressure == near(r.exact_peak_pressure, 0.03));
    CHECK(r.max_nodal_pressure == near(r.exact_peak_pressure, 0.03));
  }
}

TEST_CASE("2-D Hertz line contact through the condensed solver: within 3 %", "[fem][requires_ccx][condensed]") {
  // Requirement: the condensed contact (ccx's stiffness matrices, exact node-to-segment contact
  // solved by gearval) reproduces Hertz for the same cylinder on a flat, P = 3e5 N/m.
  for (bool finite : {false, true})
  for (bool mortar : {false, true}) {
    const auto r = hertz_line_contact_condensed(
        work(std::string(finite ? "condensed_finite" : "condensed") + (mortar ? "_mortar" : "")), 0.01, 3e5, 210e9, 0.3,
        1e-5, finite, mortar);
    INFO("finite sliding " << finite << ", mortar " << mortar << ": P " << r.load_per_length << " N/m, b " << r.half_width << " (exact "
                           << r.exact_half_width << "), p0 " << r.peak_pressure << " (exact " << r.exact_peak_pressure << "), nodes " << r.contact_nodes);
    CHECK(r.load_per_length == near(3e5, 1e-6));  // the block's reactions balance the load
    CHECK(r.half_width == near(r.exact_half_width, 0.03));
    CHECK(r.peak_pressure == near(r.exact_peak_pressure, 0.03));
    CHECK(r.max_nodal_pressure == near(r.exact_peak_pressure, 0.03));
  }
}

TEST_CASE("Beam in pure bending: plane stress and plane strain exact, the CPS slab stiffer", "[fem][requires_ccx]") {
  // Requirement: fem.plane = "stress" is plane stress and "strain" plane strain to the digits ccx
  // prints (quad8 holds the exact quadratic field): u_y(L, 0) = M L^2 / (2 E' I). A 20 x 5 mm
  // beam 14 mm thick, the proportions of a gear tooth. ccx's own plane-stress elements ("slab")
  // are one layer of 3-D elements 14 mm thick: several per cent stiffer in bending.
  const double L = 0.02, d = 0.005, t = 0.014, M = 10, E = 210e9, nu = 0.3;
  const double exact_stress = M * L * L / (2 * E * t * d * d * d / 12);
  for (auto [nx, ny] : {std::pair{4, 2}, std::pair{16, 8}}) {
    const auto s = beam_bending(work("beam_stress"), L, d, t, M, E, nu, nx, ny, Plane::stress);
    const auto e = beam_bending(work("beam_strain"), L, d, t, M, E, nu, nx, ny, Plane::strain);
    const auto b = beam_bending(work("beam_slab"), L, d, t, M, E, nu, nx, ny, Plane::slab);
    INFO(nx << " x " << ny << ": stress " << s.deflection << ", strain " << e.deflection << ", slab " << b.deflection
            << " (exact " << s.plane_stress << " / " << s.plane_strain << ")");
    CHECK(s.plane_stress == near(exact_stress, 1e-12));
    CHECK(s.deflection == near(s.plane_stress, 2e-6));
    CHECK(e.deflection == near(e.plane_strain, 2e-6));
    CHECK(b.deflection < 0.98 * s.plane_stress);
    CHECK(b.deflection > e.plane_strain);
  }
}
