// Worn-tooth compliance (seed Eqs. 3.9-3.19, shared notes 2.6) checked against an independent
// implementation written in the seed's own sign convention (alpha2 < 0, alpha from alpha2 up to
// alpha1) and integrated by composite Simpson, plus physical identities of worn teeth.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "analytic/mesh_stiffness.h"
#include "analytic/tooth_stiffness.h"
#include "analytic/wear_state.h"
#include "tolerance.h"
#include "util/numbers.h"

using gearval::pi;

using namespace gearval::analytic;
using gearval::test::near;

namespace {

// Smooth wear bump A sin^2(pi (xi - r0)/(r1 - r0)) on [r0, r1]: C1, no steps.
class Bump final : public FlankWear {
 public:
  Bump(double a, double r0, double r1) : a_(a), r0_(r0), r1_(r1) {}
  double depth(double r) const override {
    if (r < r0_ || r > r1_) return 0;
    const double s = std::sin(pi * (r - r0_) / (r1_ - r0_));
    return a_ * s * s;
  }
  double slope(double r) const override {
    if (r < r0_ || r > r1_) return 0;
    const double u = pi * (r - r0_) / (r1_ - r0_);
    return a_ * 2 * std::sin(u) * std::cos(u) * pi / (r1_ - r0_);
  }
 private:
  double a_, r0_, r1_;
};

// Same depth as a profile, but hides its steps (what the seed's split integrals do).
class NoSteps final : public FlankWear {
 public:
  explicit NoSteps(const FlankWear& w) : w_(w) {}
  double depth(double r) const override { return w_.depth(r); }
  double slope(double r) const override { return w_.slope(r); }
 private:
  const FlankWear& w_;
};

struct Parts { double bending = 0, shear = 0, axial = 0; };

// Involute part of Eqs. 3.17-3.19 in the seed's sign: alpha2s = -(pi/2z + inv a0) < 0, the
// integration variable runs from alpha2s (base circle) to alpha1 (contact point). The wear
// depth at the section with tangent-point angle a is h(xi), xi = a - alpha2s. h and dh/dxi are
// given as functions; `pieces` are breakpoints where the Simpson grid must have a node.
Parts seed_involute(const GearGeometry& g, double e, double nu, double b, double alpha1,
                    const std::function<double(double)>& h, const std::function<double(double)>& dh,
                    std::vector<double> pieces, int n_per_piece) {
  const double rb = g.base_radius;
  const double a2s = -(pi / (2.0 * g.teeth) + std::tan(g.pressure_angle) - g.pressure_angle);
  const double c1 = std::cos(alpha1), s1 = std::sin(alpha1);
  auto f = [&](double a) {
    const double xi = a - a2s;
    const double hw = h(xi), dhw = dh(xi);  // dh/dalpha_seed = dh/dxi
    const double D = 1 + c1 * ((a2s - a) * std::sin(a) - std::cos(a));
    const double S = dhw * std::sin(a) + hw * std::cos(a);
    const double H = 2 * rb * ((a - a2s) * std::cos(a) - std::sin(a)) - hw * std::cos(a);
    const double dx = rb * (a - a2s) * std::cos(a) - S;
    const double arm = D * rb + hw * c1 * std::sin(a);
    Parts p;
    p.bending = 12 * arm * arm * dx / (e * b * H * H * H);
    p.shear = 12 * (1 + nu) * c1 * c1 * dx / (5 * e * b * H);
    p.axial = s1 * s1 * dx / (e * b * H);
    return p;
  };
  pieces.push_back(a2s);
  pieces.push_back(alpha1);
  std::sort(pieces.begin(), pieces.end());
  Parts sum;
  for (std::size_t k = 0; k + 1 < pieces.size(); ++k) {
    const double lo = std::max(pieces[k], a2s), hi = std::min(pieces[k + 1], alpha1);
    if (!(hi > lo)) continue;
    const int n = n_per_piece;  // even
    const double step = (hi - lo) / n;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      const Parts p = f(lo + i * step);
      sum.bending += w * p.bending * step / 3;
      sum.shear += w * p.shear * step / 3;
      sum.axial += w * p.axial * step / 3;
    }
  }
  return sum;
}

Parts involute_part(const ToothStiffness& t, double alpha1) {
  const ToothCompliance all = t.compliance(alpha1), root = t.root_segment(alpha1);
  return {all.bending - root.bending, all.shear - root.shear, all.axial - root.axial};
}

GearPair table1() { return GearPair(GearPairParameters{}); }
StiffnessOptions no_foundation() {
  StiffnessOptions o;
  o.include_foundation = false;
  return o;
}
}  // namespace

TEST_CASE("worn integrands (Eqs. 3.17-3.19) match an independent seed-sign implementation",
          "[wear][tooth]") {
  const GearPair pair = table1();
  const auto& p = pair.parameters();
  for (const GearGeometry* g : {&pair.pinion(), &pair.wheel()}) {
    const double lpc = g == &pair.pinion() ? pair.lowest_contact_roll_pinion()
                                           : pair.lowest_contact_roll_wheel();
    const Bump bump(25e-6, lpc, lpc + 0.35);
    const ToothStiffness worn(*g, p.youngs_modulus, p.poisson_ratio, p.face_width, no_foundation(), &bump);
    for (double f : {0.02, 0.2, 0.45, 0.7, 0.98}) {
      const double alpha1 = lpc + f * (g->tip_roll - lpc) - g->alpha2;
      const Parts mine = involute_part(worn, alpha1);
      const Parts ref = seed_involute(
          *g, p.youngs_modulus, p.poisson_ratio, p.face_width, alpha1,
          [&](double xi) { return bump.depth(xi); }, [&](double xi) { return bump.slope(xi); },
          {lpc - g->alpha2 + 0.0, lpc + 0.35 - g->alpha2 + 0.0}, 4000);
      INFO("f = " << f << ": bending " << mine.bending << " vs " << ref.bending << ", shear "
                  << mine.shear << " vs " << ref.shear);
      CHECK(mine.bending / ref.bending == Approx(1).epsilon(1e-6));
      CHECK(mine.shear / ref.shear == Approx(1).epsilon(1e-6));
      CHECK(mine.axial == Approx(ref.axial).epsilon(1e-6).margin(1e-8 * ref.shear));
    }
  }
}

TEST_CASE("worn-band edge step equals the limit of a steep ramp", "[wear][tooth]") {
  // A constant band of depth J starting at the lowest point of contact is a step 0 -> J there.
  // The independent seed-sign integral with a ramp of width eps below the edge converges to it.
  const GearPair pair = table1();
  const auto& p = pair.parameters();
  const GearGeometry& g = pair.pinion();
  const double lpc = pair.lowest_contact_roll_pinion(), J = 40e-6, eps = 2e-6;
  const WearProfile band({lpc, g.tip_roll}, {J, J});
  const ToothStiffness healthy(g, p.youngs_modulus, p.poisson_ratio, p.face_width, no_foundation());
  const ToothStiffness worn(g, p.youngs_modulus, p.poisson_ratio, p.face_width, no_foundation(), &band);
  const NoSteps hidden(band);
  const ToothStiffness stepless(g, p.youngs_modulus, p.poisson_ratio, p.face_width, no_foundation(), &hidden);
  auto ramp = [&](double xi) {
    if (xi < lpc - eps) return 0.0;
    if (xi >= lpc) return J;
    const double u = (xi - lpc + eps) / eps;
    return J * u * u * (3 - 2 * u);
  };
  auto ramp_slope = [&](double xi) {
    if (xi < lpc - eps || xi >= lpc) return 0.0;
    const double u = (xi - lpc + eps) / eps;
    return J * 6 * u * (1 - u) / eps;
  };
  const double a2s = -g.alpha2;
  for (double t : {0.1, 0.3, 0.55}) {
    const double alpha1 = lpc + t - g.alpha2;
    const Parts h0 = involute_part(healthy, alpha1), hw = involute_part(worn, alpha1);
    const Parts ref = seed_involute(g, p.youngs_modulus, p.poisson_ratio, p.face_width, alpha1, ramp,
                                    ramp_slope, {a2s + lpc - eps, a2s + lpc}, 4000);
    const Parts ref0 = seed_involute(
        g, p.youngs_modulus, p.poisson_ratio, p.face_width, alpha1, [](double) { return 0.0; },
        [](double) { return 0.0; }, {a2s + lpc - eps, a2s + lpc}, 4000);
    // Compare the wear-induced change, the quantity the step term carries.
    const double rb = (hw.bending - h0.bending) / (ref.bending - ref0.bending);
    const double rs = (hw.shear - h0.shear) / (ref.shear - ref0.shear);
    INFO("t = " << t << ": bending change " << hw.bending - h0.bending << " vs " << ref.bending - ref0.bending);
    CHECK(rb == Approx(1).epsilon(2e-3));
    CHECK(rs == Approx(1).epsilon(2e-3));
    // Without the step term the same check fails: the slice is a visible part of the change.
    const Parts hs = involute_part(stepless, alpha1);
    CHECK(std::fabs((hs.bending - h0.bending) / (ref.bending - ref0.bending) - 1) > 1e-2);
  }
}

TEST_CASE("zero wear reproduces the healthy tooth exactly", "[wear][tooth]") {
  const GearPair pair = table1();
  const auto& p = pair.parameters();
  const double lpc = pair.lowest_contact_roll_pinion();
  const WearProfile zero({lpc, lpc + 0.2, pair.pinion().tip_roll}, {0, 0, 0});
  const ToothStiffness a(pair.pinion(), p.youngs_modulus, p.poisson_ratio, p.face_width, StiffnessOptions{});
  const ToothStiffness b(pair.pinion(), p.youngs_modulus, p.poisson_ratio, p.face_width, StiffnessOptions{}, &zero);
  for (double t = 0; t <= 0.6; t += 0.05) {
    const double alpha1 = lpc + t - pair.pinion().alpha2;
    CHECK(b.compliance(alpha1).total() == a.compliance(alpha1).total());
  }
}

TEST_CASE("a uniform wear band lowers the single-pair stiffness, more for deeper wear",
          "[wear][tooth]") {
  const GearPair pair = table1();
  const double lpc1 = pair.lowest_contact_roll_pinion(), lpc2 = pair.lowest_contact_roll_wheel();
  const WearProfile none;
  const MeshStiffness healthy(pair, StiffnessOptions{});
  for (double depth : {5e-6, 20e-6}) {
    const WearProfile p1({lpc1, pair.pinion().tip_roll}, {depth, depth});
    const WearProfile p2({lpc2, pair.wheel().tip_roll}, {depth, depth});
    const WearProfile d1({lpc1, pair.pinion().tip_roll}, {2 * depth, 2 * depth});
    const WearProfile d2({lpc2, pair.wheel().tip_roll}, {2 * depth, 2 * depth});
    const MeshStiffness worn(pair, StiffnessOptions{}, &p1, &p2);
    const MeshStiffness deeper(pair, StiffnessOptions{}, &d1, &d2);
    for (double theta = 0.01; theta < 0.6; theta += 0.05) {
      const double k0 = healthy.pair(theta, 0).stiffness, k1 = worn.pair(theta, 0).stiffness,
                   k2 = deeper.pair(theta, 0).stiffness;
      CHECK(k1 < k0);
      CHECK(k2 < k1);
    }
  }
}
