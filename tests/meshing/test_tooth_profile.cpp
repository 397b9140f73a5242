// Tooth profile generator (analytic/tooth_profile.h) against closed forms and identities.
#include <cmath>

#include "analytic/tooth_profile.h"
#include "tolerance.h"
#include "util/error.h"
#include "util/numbers.h"

using gearval::pi;

using namespace gearval::analytic;

namespace {

GearGeometry gear(int z, double c_star) {
  GearPairParameters p;
  p.tip_clearance_coefficient = c_star;
  return make_gear(z, p, 20e-3);
}

double inv(double a) { return std::tan(a) - a; }

// Distance from a point to the rack cutter's tip-circle centre, minimised over the rolling
// angle phi: the generated fillet is the envelope, so this minimum must equal rho.
double min_distance_to_cutter_centre(const GearGeometry& g, double rho, const Point2& x) {
  const double m = g.module, a0 = g.pressure_angle, r = g.pitch_radius;
  const double a1 = (g.addendum_coefficient + g.tip_clearance_coefficient) * m - rho;
  const double uc = pi * m / 4 + a1 * std::tan(a0) + rho / std::cos(a0);
  auto dist = [&](double phi) {
    const double c = std::cos(phi), s = std::sin(phi);
    const double cx = (r - a1) * c - (uc - r * phi) * s, cy = (r - a1) * s + (uc - r * phi) * c;
    return std::hypot(x[0] - cx, x[1] - cy);
  };
  double best = 1e300, best_phi = 0;
  for (int i = 0; i <= 4000; ++i) {
    const double phi = -0.2 + 0.8 * i / 4000.0;
    if (dist(phi) < best) best = dist(phi), best_phi = phi;
  }
  double a = best_phi - 0.8 / 4000, b = best_phi + 0.8 / 4000;
  for (int i = 0; i < 200; ++i) {  // golden section
    const double c1 = b - 0.618033988749895 * (b - a), c2 = a + 0.618033988749895 * (b - a);
    if (dist(c1) < dist(c2)) b = c2; else a = c1;
  }
  return dist(0.5 * (a + b));
}
}  // namespace

TEST_CASE("generated flank points lie on the involute (polar angle identity)", "[profile]") {
  for (int z : {16, 24, 40}) {
    const GearGeometry g = gear(z, 0.25);
    const ToothProfile tp(g);
    for (const auto& seg : tp.upper_half(0.05e-3)) {
      if (seg.kind != SegmentKind::involute) continue;
      REQUIRE(seg.points.size() > 50);
      for (const auto& p : seg.points) {
        const double r = std::hypot(p[0], p[1]);
        const double expected = g.alpha2 - inv(std::acos(std::min(1.0, g.base_radius / r)));
        CHECK(std::abs(std::atan2(p[1], p[0]) - expected) * r <= 1e-9 * g.module);
      }
    }
  }
}

TEST_CASE("pitch-circle tooth thickness is pi m / 2 for zero profile shift", "[profile]") {
  for (int z : {16, 24, 57}) {
    const GearGeometry g = gear(z, 0.5);
    const ToothProfile tp(g);
    // Find the involute point on the pitch circle by bisection on the roll.
    double lo = tp.involute_roll_min(), hi = tp.tip_roll();
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      const Point2 p = tp.involute(mid);
      (std::hypot(p[0], p[1]) < g.pitch_radius ? lo : hi) = mid;
    }
    const Point2 p = tp.involute(lo);
    const double thickness = 2 * g.pitch_radius * std::atan2(p[1], p[0]);
    CHECK(thickness == gearval::test::near(pi * g.module / 2, 0, 1e-12 * g.module));
  }
}

TEST_CASE("fillet meets the root circle tangentially", "[profile]") {
  for (double c : {0.25, 0.5}) {
    for (int z : {16, 24, 60}) {
      const GearGeometry g = gear(z, c);
      const ToothProfile tp(g);
      const Point2 q = tp.fillet(1.5 * pi);
      CHECK(std::hypot(q[0], q[1]) == gearval::test::near(g.root_radius, 1e-13));
      const double d = 1e-6;
      const Point2 q1 = tp.fillet(1.5 * pi - d);
      const double tx = q[0] - q1[0], ty = q[1] - q1[1];
      const double radial = (tx * q[0] + ty * q[1]) / (std::hypot(tx, ty) * std::hypot(q[0], q[1]));
      CHECK(std::abs(radial) < 1e-5);  // first-order difference: O(d)
    }
  }
}

TEST_CASE("fillet is the envelope of the cutter tip circle", "[profile]") {
  for (double c : {0.25, 0.5}) {
    for (int z : {16, 24}) {
      const GearGeometry g = gear(z, c);
      const ToothProfile tp(g);
      for (int i = 0; i <= 10; ++i) {
        const double nu = tp.fillet_nu_top() + (1.5 * pi - tp.fillet_nu_top()) * i / 10.0;
        CHECK(min_distance_to_cutter_centre(g, tp.fillet_radius(), tp.fillet(nu)) ==
              gearval::test::near(tp.fillet_radius(), 1e-8));
      }
    }
  }
}

TEST_CASE("fillet radius: default c*/(1 - sin a0), clipped to what fits", "[profile]") {
  const GearGeometry g25 = gear(24, 0.25), g50 = gear(24, 0.5);
  CHECK(ToothProfile(g25).fillet_radius() ==
        gearval::test::near(0.25 / (1 - std::sin(g25.pressure_angle)) * g25.module));
  const double rmax = (pi / 4 - 1.5 * std::tan(g50.pressure_angle)) *
                      std::cos(g50.pressure_angle) / (1 - std::sin(g50.pressure_angle));
  CHECK(ToothProfile(g50).fillet_radius() == gearval::test::near(rmax * g50.module));
  // Clipped: the fillets of neighbouring teeth meet at the space centre, no root arc.
  for (const auto& seg : ToothProfile(g50).upper_half(0.1e-3)) CHECK(seg.kind != SegmentKind::root);
}

TEST_CASE("no undercut: fillet joins the involute tangentially", "[profile]") {
  const GearGeometry g = gear(24, 0.25);
  const ToothProfile tp(g);
  REQUIRE_FALSE(tp.undercut());
  const Point2 a = tp.fillet(tp.fillet_nu_top()), b = tp.involute(tp.involute_roll_min());
  CHECK(std::hypot(a[0] - b[0], a[1] - b[1]) < 1e-12 * g.module);
  const Point2 a1 = tp.fillet(tp.fillet_nu_top() + 1e-7);
  const Point2 t = tp.involute_tangent(tp.involute_roll_min());
  const double cross = ((a[0] - a1[0]) * t[1] - (a[1] - a1[1]) * t[0]) /
                       std::hypot(a[0] - a1[0], a[1] - a1[1]);
  CHECK(std::abs(cross) < 1e-5);
}

TEST_CASE("Table-1 pinion (16 teeth) is undercut, with c* = 0.5 up into the path of contact", "[profile]") {
  for (double c : {0.25, 0.5}) {
    const GearGeometry g = gear(16, c);
    const ToothProfile tp(g);
    CHECK(tp.undercut());
    const Point2 a = tp.fillet(tp.fillet_nu_top()), b = tp.involute(tp.involute_roll_min());
    CHECK(std::hypot(a[0] - b[0], a[1] - b[1]) < 1e-9 * g.module);
    CHECK(tp.junction_radius() > g.base_radius);
    // Lowest point of contact of the Table-1 pair: roll tan(beta1) = 0.04944 (notes 2.5). With
    // c* = 0.25 the involute reaches below it; with c* = 0.5 the deeper cutter undercuts above
    // it (roll 0.059): the first ~0.56 deg of contact would meet the undercut.
    if (c == 0.25) CHECK(tp.involute_roll_min() < 0.0494);
    if (c == 0.5) CHECK(tp.involute_roll_min() > 0.0494);
    // Involute points just below the junction are removed by the cutter (inside its tip circle).
    const Point2 below = tp.involute(0.5 * tp.involute_roll_min());
    CHECK(min_distance_to_cutter_centre(g, tp.fillet_radius(), below) < tp.fillet_radius());
  }
}

TEST_CASE("outline segments are continuous from the tip to the space centre", "[profile]") {
  for (auto model : {ProfileModel::rack_generated, ProfileModel::idealised}) {
    for (int z : {16, 24, 60}) {
      const GearGeometry g = gear(z, 0.25);
      ToothProfileOptions o;
      o.model = model;
      const auto segs = ToothProfile(g, o).upper_half(0.1e-3);
      CHECK(segs.front().points.front()[1] == 0.0);
      CHECK(std::atan2(segs.back().points.back()[1], segs.back().points.back()[0]) ==
            gearval::test::near(pi / z, 1e-12));
      for (std::size_t i = 1; i < segs.size(); ++i) {
        const auto& p = segs[i - 1].points.back();
        const auto& q = segs[i].points.front();
        CHECK(std::hypot(p[0] - q[0], p[1] - q[1]) < 1e-12 * g.module);
      }
    }
  }
}

TEST_CASE("idealised profile: straight root segment parallel to the tooth axis", "[profile]") {
  const GearGeometry g = gear(16, 0.5);
  ToothProfileOptions o;
  o.model = ProfileModel::idealised;
  const ToothProfile tp(g, o);
  bool found = false;
  for (const auto& seg : tp.upper_half(0.1e-3)) {
    if (seg.kind != SegmentKind::straight_root) continue;
    found = true;
    for (const auto& p : seg.points)
      CHECK(p[1] == gearval::test::near(g.base_radius * std::sin(g.alpha2), 1e-12));
    CHECK(std::hypot(seg.points.back()[0], seg.points.back()[1]) ==
          gearval::test::near(g.root_radius, 1e-12));
  }
  CHECK(found);
}

TEST_CASE("a cutter without tip radius is an input error", "[profile]") {
  const GearGeometry g = gear(24, 0.0);
  CHECK_THROWS_AS(ToothProfile(g), gearval::InputError);
}
