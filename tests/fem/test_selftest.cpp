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
