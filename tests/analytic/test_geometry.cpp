// Requirement: geometry and kinematics of the Table 1 pair match the seed and closed forms.
#include <catch2/catch.hpp>
#include <cmath>

#include "analytic/gear_geometry.h"
#include "analytic/iso6336.h"
#include "tolerance.h"
#include "util/error.h"
#include "util/numbers.h"

using namespace gearval;
using namespace gearval::analytic;
using gearval::test::near;

namespace {
GearPairParameters table1(double c = 0.5) {
  GearPairParameters p;  // defaults are Table 1, restated here so a changed default cannot hide
  p.teeth_pinion = 16;
  p.teeth_wheel = 24;
  p.module = 4.5e-3;
  p.pressure_angle = 20 * pi / 180;
  p.tip_clearance_coefficient = c;
  p.face_width = 14e-3;
  return p;
}
}  // namespace

TEST_CASE("Table 1 pair: contact ratio and DTP duration", "[geometry]") {
  const GearPair pair(table1());
  CHECK(pair.contact_ratio() == near(1.5503, 1e-4));           // Table 1: 1.55
  CHECK(pair.mesh_period() * 180 / pi == near(22.5, 1e-12));
  CHECK(pair.dtp_duration() * 180 / pi == near(12.382, 1e-4));  // notes §3
  CHECK(pair.zone(0.1) == MeshZone::dtp);
  CHECK(pair.zone(0.3) == MeshZone::stp);
  CHECK(pair.zone(0.1 + pair.mesh_period()) == MeshZone::dtp);
}

TEST_CASE("Table 1 pair: radii and lowest points of contact", "[geometry]") {
  const GearPair pair(table1());
  CHECK(pair.pinion().base_radius == near(33.8289e-3, 1e-5));
  CHECK(pair.wheel().base_radius == near(50.7434e-3, 1e-5));
  CHECK(pair.pinion().root_radius == near(29.25e-3, 1e-12));  // 36 - 1.5*4.5
  CHECK(std::atan(pair.lowest_contact_roll_pinion()) * 180 / pi == near(2.8302, 1e-4));
  CHECK(pair.lowest_contact_roll_wheel() == near(0.16779, 1e-4));
  // LPTC radius r_b / cos(beta1) = 33.870 mm
  CHECK(pair.pinion().base_radius * std::sqrt(1 + std::pow(pair.lowest_contact_roll_pinion(), 2)) ==
        near(33.870e-3, 1e-4));
}

TEST_CASE("alpha1 of both pairs at the zone boundaries (notes §3 table)", "[geometry]") {
  const GearPair pair(table1());
  auto c0 = pair.pair_contact(0.0, 0);
  CHECK(c0.alpha1_pinion == near(-0.06364, 2e-4));  // negative: Q not in quadrant I
  CHECK(c0.alpha1_wheel == near(0.49330, 1e-4));
  auto cd = pair.pair_contact(0.21611, 0);
  CHECK(cd.alpha1_pinion == near(0.15247, 1e-4));
  CHECK(cd.alpha1_wheel == near(0.34923, 1e-4));
  // Leading pair leaves exactly at theta_d (pinion tip), entering pair at theta_d + period.
  auto lead = pair.pair_contact(pair.dtp_duration(), 1);
  CHECK(lead.roll_pinion == near(pair.pinion().tip_roll, 1e-12));
  CHECK(lead.in_contact);
  CHECK_FALSE(pair.pair_contact(pair.dtp_duration() + 1e-6, 1).in_contact);
  auto last = pair.pair_contact(0.60881, 0);
  CHECK(last.alpha1_pinion == near(0.54517, 1e-4));
  CHECK(last.alpha1_wheel == near(0.08743, 1e-3));
}

TEST_CASE("Roll distance is linear in theta and y is zero at the pitch point", "[geometry]") {
  const GearPair pair(table1());
  const double th = 0.05;
  const auto a = pair.pair_contact(th, 0), b = pair.pair_contact(2 * th, 0);
  CHECK(b.roll_pinion - a.roll_pinion == near(th, 1e-12));
  // wheel roll decreases by z1/z2 per unit pinion rotation
  CHECK(a.roll_wheel - b.roll_wheel == near(th * 16.0 / 24.0, 1e-12));
  // pitch point: roll = tan(alpha0)
  const double th_pitch = std::tan(20 * pi / 180) - pair.lowest_contact_roll_pinion();
  CHECK(std::abs(pair.pair_contact(th_pitch, 0).y) < 1e-15);
}

TEST_CASE("Scenario comes from the radii, not from a tooth count", "[geometry]") {
  GearPairParameters p = table1(0.25);
  p.teeth_wheel = 48;  // r_f = 108 - 5.625 = 102.375 > r_b = 101.49 (c* = 0.25)
  CHECK(GearPair(p).wheel().scenario == RootScenario::root_above_base);
  p.tip_clearance_coefficient = 0.5;  // r_f = 101.25 < r_b: threshold moves to 49.7 teeth
  CHECK(GearPair(p).wheel().scenario == RootScenario::root_below_base);
  p.teeth_wheel = 41;
  p.tip_clearance_coefficient = 0.25;  // 41.5 threshold
  CHECK(GearPair(p).wheel().scenario == RootScenario::root_below_base);
  p.teeth_wheel = 42;
  CHECK(GearPair(p).wheel().scenario == RootScenario::root_above_base);
}

TEST_CASE("Non-physical input is rejected with a clear error", "[geometry]") {
  auto fails_with = [](GearPairParameters p, const std::string& fragment) {
    try {
      GearPair pair(p);
      FAIL("accepted: " << fragment);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  GearPairParameters p = table1();
  p.addendum_coefficient = 0.3;  // contact ratio ~0.5
  fails_with(p, "contact ratio");
  p = table1();
  p.teeth_pinion = 8;
  p.teeth_wheel = 8;
  p.addendum_coefficient = 1.4;
  p.tip_clearance_coefficient = 0.1;
  p.bore_radius_pinion = p.bore_radius_wheel = 5e-3;
  fails_with(p, "pointed tooth");
  p = table1();
  p.bore_radius_pinion = 30e-3;  // root radius 29.25 mm
  fails_with(p, "bore radius");
  p = table1();
  p.module = -1;
  fails_with(p, "module must be positive");
  p = table1();
  p.face_width = 0;
  fails_with(p, "face width must be positive");
  p = table1();
  p.poisson_ratio = 0.5;
  fails_with(p, "Poisson");
  p.poisson_ratio = 0.0;
  fails_with(p, "Poisson");
}

TEST_CASE("Undercut is a warning, not an error", "[geometry]") {
  const GearPair pair(table1());
  CHECK(pair.pinion().undercut);  // 16 < 17.1 teeth
  CHECK_FALSE(pair.wheel().undercut);
  REQUIRE(pair.warnings().size() == 1);
  CHECK(pair.warnings()[0].find("undercut") != std::string::npos);
}

TEST_CASE("ISO 6336-1 method B q' matches an independent recomputation", "[iso6336]") {
  GearPairParameters p = table1(0.25);
  p.teeth_pinion = 17;
  p.teeth_wheel = 43;
  const auto iso = iso6336_method_b(GearPair(p), 302);
  CHECK(iso.q_prime == near(0.062376, 2e-5));  // notes §7.3
  // Basic rack 1.25 m dedendum, 20 deg: C_B = 1 - 0.5*0.05 = 0.975
  CHECK(iso.correction_b == near(0.975, 1e-12));
  CHECK(iso.c_gamma_alpha == near(iso.c_prime * (0.75 * GearPair(p).contact_ratio() + 0.25), 1e-12));
}
