// Requirement: the potential-energy tooth compliances equal an independent integration of the
// beam energies in physical coordinates, in the seed's own sign convention, for both scenarios.
#include <catch2/catch.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "analytic/mesh_stiffness.h"
#include "tolerance.h"
#include "util/numbers.h"

using gearval::pi;

using namespace gearval::analytic;
using gearval::test::near;

namespace {

GearPairParameters table1(double c = 0.5) {
  GearPairParameters p;
  p.teeth_pinion = 16;
  p.teeth_wheel = 24;
  p.module = 4.5e-3;
  p.pressure_angle = 20 * pi / 180;
  p.tip_clearance_coefficient = c;
  p.face_width = 14e-3;
  p.youngs_modulus = 210e9;
  p.poisson_ratio = 0.3;
  return p;
}

double quad(const std::function<double(double)>& f, double a, double b) {
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, a, b, 15, 1e-13);
}

// Beam energies of Yang & Lin / Tian written in the seed's convention (alpha2_s < 0, Eq. B.2),
// integrated over the physical coordinate x with dx/dalpha from a finite-difference stencil:
// no closed form or moment split of the production code is reused.
ToothCompliance seed_sign_reference(const GearGeometry& g, double e, double nu, double b,
                                    double alpha1) {
  const double rb = g.base_radius, rf = g.root_radius;
  const double a2s = -g.alpha2;
  const bool below = g.scenario == RootScenario::root_below_base;
  const double x_root = below ? rf * std::cos(g.root_half_angle) : rf * std::cos(g.root_half_angle);
  auto x_of = [&](double a) { return rb * ((a - a2s) * std::sin(a) + std::cos(a)) - x_root; };
  auto h_of = [&](double a) { return rb * ((a - a2s) * std::cos(a) - std::sin(a)); };
  const double d = rb * ((alpha1 - a2s) * std::sin(alpha1) + std::cos(alpha1)) - x_root;
  const double h = rb * ((alpha1 - a2s) * std::cos(alpha1) - std::sin(alpha1));
  const double c1 = std::cos(alpha1), s1 = std::sin(alpha1), G = e / (2 * (1 + nu));
  auto dxda = [&](double a) {
    const double step = 1e-5;
    return (-x_of(a + 2 * step) + 8 * x_of(a + step) - 8 * x_of(a - step) + x_of(a - 2 * step)) /
           (12 * step);
  };
  auto lever = [&](double x, double hx) { (void)hx; return (d - x) * c1 - h * s1; };
  // Involute part: seed integrates alpha from the base circle (alpha2_s) or the root circle
  // (Scenario 2: alpha_s = alpha2_s + tan(gamma)) up to alpha1.
  const double a_lo = below ? a2s : a2s + std::sqrt(std::pow(rf / rb, 2) - 1);
  ToothCompliance r;
  r.bending = quad([&](double a) {
    const double hx = h_of(a), I = std::pow(2 * hx, 3) * b / 12;
    return std::pow(lever(x_of(a), hx), 2) / (e * I) * dxda(a);
  }, a_lo, alpha1);
  r.shear = quad([&](double a) { return 1.2 * c1 * c1 / (G * 2 * h_of(a) * b) * dxda(a); }, a_lo, alpha1);
  r.axial = quad([&](double a) { return s1 * s1 / (e * 2 * h_of(a) * b) * dxda(a); }, a_lo, alpha1);
  if (below) {  // straight segment of constant half thickness |r_b sin alpha2| from x = 0
    const double hx = rb * std::sin(g.alpha2), I = std::pow(2 * hx, 3) * b / 12, A = 2 * hx * b;
    const double d1 = x_of(a2s);
    r.bending += quad([&](double x) { return std::pow(lever(x, hx), 2) / (e * I); }, 0, d1);
    r.shear += 1.2 * c1 * c1 / (G * A) * d1;
    r.axial += s1 * s1 / (e * A) * d1;
  }
  return r;
}

void compare_with_reference(const GearPairParameters& p, bool wheel) {
  const GearPair pair(p);
  StiffnessOptions opt;
  opt.include_foundation = false;
  const GearGeometry& g = wheel ? pair.wheel() : pair.pinion();
  const ToothStiffness tooth(g, p.youngs_modulus, p.poisson_ratio, p.face_width, opt);
  for (double theta : {0.0, 0.1, 0.21, 0.3, 0.39, 0.5, 0.6}) {
    const auto c = pair.pair_contact(theta * pair.mesh_period() / 0.6088, 0);
    const double a1 = wheel ? c.alpha1_wheel : c.alpha1_pinion;
    const auto got = tooth.compliance(a1);
    const auto ref = seed_sign_reference(g, p.youngs_modulus, p.poisson_ratio, p.face_width, a1);
    INFO("alpha1 = " << a1);
    CHECK(got.bending == near(ref.bending, 1e-8));
    CHECK(got.shear == near(ref.shear, 1e-8));
    CHECK(got.axial == near(ref.axial, 1e-8, 1e-22));
  }
}
}  // namespace

TEST_CASE("Scenario 1 compliances match the seed-sign x-integration", "[stiffness]") {
  compare_with_reference(table1(0.5), false);
  compare_with_reference(table1(0.5), true);
  compare_with_reference(table1(0.25), false);
}

TEST_CASE("Scenario 2 compliances match the seed-sign x-integration", "[stiffness]") {
  GearPairParameters p = table1(0.25);
  p.teeth_wheel = 48;
  p.bore_radius_wheel = 40e-3;
  REQUIRE(GearPair(p).wheel().scenario == RootScenario::root_above_base);
  compare_with_reference(p, true);
}

TEST_CASE("Straight root segment: closed forms equal numerical integration", "[stiffness]") {
  const GearPair pair(table1());
  const GearGeometry& g = pair.pinion();
  const double e = 210e9, nu = 0.3, b = 14e-3, G = e / (2 * (1 + nu));
  const ToothStiffness tooth(g, e, nu, b, StiffnessOptions{});
  const double rb = g.base_radius, a2 = g.alpha2, a3 = g.root_half_angle, rf = g.root_radius;
  for (double a1 : {-0.0636, 0.0, 0.15, 0.33, 0.545}) {
    const double c1 = std::cos(a1), s1 = std::sin(a1);
    const double d = rb * (c1 + (a1 + a2) * s1) - rf * std::cos(a3);
    const double h = rb * ((a1 + a2) * c1 - s1);
    const double hx = rb * std::sin(a2), d1 = rb * std::cos(a2) - rf * std::cos(a3);
    const double I = std::pow(2 * hx, 3) * b / 12, A = 2 * hx * b;
    const double kb = quad([&](double x) { return std::pow((d - x) * c1 - h * s1, 2) / (e * I); }, 0, d1);
    const auto r = tooth.root_segment(a1);
    CHECK(r.bending == near(kb, 1e-11));
    CHECK(r.shear == near(1.2 * c1 * c1 * d1 / (G * A), 1e-12));
    CHECK(r.axial == near(s1 * s1 * d1 / (e * A), 1e-12, 1e-30));
  }
}

TEST_CASE("Hertz stiffness is pi E b / (4 (1 - nu^2))", "[stiffness]") {
  CHECK(hertz_stiffness(210e9, 0.3, 14e-3) == near(2.537440e9, 1e-6));
  CHECK(hertz_stiffness(210e9, 0.3, 28e-3) == near(2 * hertz_stiffness(210e9, 0.3, 14e-3), 1e-14));
}

TEST_CASE("Foundation lever u_f: the line of action crosses the tooth axis at r_b / cos(alpha1)",
          "[stiffness]") {
  const GearPair pair(table1());
  const GearGeometry& g = pair.pinion();
  const ToothStiffness tooth(g, 210e9, 0.3, 14e-3, StiffnessOptions{});
  const auto [L, M, P, Q] = tooth.sainsot();
  for (double a1 : {-0.05, 0.1, 0.4}) {
    const double u = g.base_radius / std::cos(a1) - g.root_radius;
    const double us = u / tooth.root_thickness();
    const double expected = std::pow(std::cos(a1), 2) / (210e9 * 14e-3) *
                            (L * us * us + M * us + P * (1 + Q * std::pow(std::tan(a1), 2)));
    CHECK(tooth.compliance(a1).foundation == near(expected, 1e-12));
  }
}

TEST_CASE("Fillet-foundation conventions are distinct options", "[stiffness]") {
  const GearPair pair(table1(0.25));
  const GearGeometry& g = pair.pinion();
  StiffnessOptions opt;
  const ToothStiffness straight(g, 210e9, 0.3, 14e-3, opt);
  CHECK(straight.fillet_angle() == near(g.root_half_angle, 1e-15));
  CHECK(straight.root_thickness() == near(2 * g.root_radius * g.root_half_angle, 1e-15));
  opt.fillet_angle = FilletAngle::rack_generated;  // Ma et al. 2014 with rho* = c*/(1 - sin a0)
  const ToothStiffness rack(g, 210e9, 0.3, 14e-3, opt);
  const double rho = 0.25 / (1 - std::sin(20 * pi / 180));
  CHECK(rack.fillet_angle() == near((pi / 2 + 2 * std::tan(20 * pi / 180) * (1 - rho) +
                                     2 * rho / std::cos(20 * pi / 180)) / 16, 1e-14));
  opt.root_thickness = RootThickness::chord;
  const ToothStiffness chord(g, 210e9, 0.3, 14e-3, opt);
  CHECK(chord.root_thickness() < rack.root_thickness());
  opt = StiffnessOptions{};
  opt.fillet_lever = FilletLever::radial;
  const ToothStiffness radial(g, 210e9, 0.3, 14e-3, opt);
  CHECK(radial.compliance(0.3).foundation != near(straight.compliance(0.3).foundation, 1e-3));
}

TEST_CASE("Compliance is continuous when the root circle crosses the base circle", "[stiffness]") {
  // z = 42: r_f = r_b at c* = (1 - cos a0) z/2 - h_a* ; either side picks the other scenario.
  GearPairParameters p = table1(0.25);
  p.teeth_wheel = 42;
  const double c_switch = (1 - std::cos(p.pressure_angle)) * 42 / 2 - 1.0;
  StiffnessOptions opt;
  opt.include_foundation = false;
  auto total = [&](double c) {
    p.tip_clearance_coefficient = c;
    p.bore_radius_wheel = 30e-3;
    const GearPair pair(p);
    const ToothStiffness t(pair.wheel(), 210e9, 0.3, 14e-3, opt);
    return std::make_pair(t.compliance(0.3).total(), pair.wheel().scenario);
  };
  const auto below = total(c_switch + 1e-7), above = total(c_switch - 1e-7);
  CHECK(below.second == RootScenario::root_below_base);
  CHECK(above.second == RootScenario::root_above_base);
  CHECK(below.first == near(above.first, 1e-5));
}

TEST_CASE("Dimensional scaling: all lengths x lambda gives stiffness x lambda", "[stiffness]") {
  const GearPairParameters p = table1();
  GearPairParameters q = p;
  const double lambda = 3.7;
  q.module *= lambda;
  q.face_width *= lambda;
  q.bore_radius_pinion *= lambda;
  q.bore_radius_wheel *= lambda;
  const GearPair a(p), b(q);
  const MeshStiffness ma(a, StiffnessOptions{}), mb(b, StiffnessOptions{});
  for (double theta : {0.0, 0.1, 0.25, 0.35})
    CHECK(mb.at(theta).stiffness == near(lambda * ma.at(theta).stiffness, 1e-9));
}

TEST_CASE("Identical gears give a TVMS symmetric about the middle of each zone", "[stiffness]") {
  GearPairParameters p = table1(0.25);
  p.teeth_wheel = 16;
  const GearPair pair(p);
  const MeshStiffness mesh(pair, StiffnessOptions{});
  const double td = pair.dtp_duration(), T = pair.mesh_period();
  for (double f : {0.05, 0.2, 0.4}) {
    CHECK(mesh.at(f * td).stiffness == near(mesh.at((1 - f) * td).stiffness, 1e-9));
    const double s = td + f * (T - td), s_mirror = T - f * (T - td);
    CHECK(mesh.at(s).stiffness == near(mesh.at(s_mirror).stiffness, 1e-9));
  }
}

TEST_CASE("DTP is the sum of both pairs, STP the entering pair alone", "[stiffness]") {
  const GearPair pair(table1());
  const MeshStiffness mesh(pair, StiffnessOptions{});
  const auto dtp = mesh.at(0.1), stp = mesh.at(0.3);
  CHECK(dtp.zone == MeshZone::dtp);
  CHECK(dtp.pair2.stiffness > 0);
  CHECK(dtp.stiffness == near(dtp.pair1.stiffness + dtp.pair2.stiffness, 1e-15));
  CHECK(stp.pair2.stiffness == 0);
  CHECK(stp.stiffness == stp.pair1.stiffness);
  // Series combination, Eq. 3.34.
  const auto& q = stp.pair1;
  CHECK(1 / q.stiffness == near(q.hertz_compliance + q.pinion.total() + q.wheel.total(), 1e-14));
  // Magnitude: single pair of the Table 1 pair is O(1e8) N/m (deflection ~56 um at 8.9 kN).
  CHECK(stp.stiffness > 1.0e8);
  CHECK(stp.stiffness < 2.5e8);
}
