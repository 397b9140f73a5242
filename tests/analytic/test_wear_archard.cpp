// Archard wear of one contact (Eqs. 2.2-2.9, App. A), the lubrication regimes (Eq. 2.3), the
// readings of Eq. 2.4 and the film-thickness options: closed-form ratios, identities,
// dimensional scaling and the independent magnitude estimates of the shared notes (5.2, 5.3, 6).
#include <catch2/catch.hpp>

#include <cmath>

#include "analytic/archard_wear.h"
#include "tolerance.h"
#include "util/numbers.h"

using gearval::pi;

using namespace gearval::analytic;
using gearval::test::near;

namespace {
constexpr double E = 210e9, nu = 0.3, b = 14e-3;
const double omega1 = 100 * 2 * pi / 60, omega2 = omega1 * 16 / 24;
const double rb1 = 0.5 * 4.5e-3 * 16 * std::cos(20 * pi / 180);
const double rb2 = rb1 * 24 / 16;
const double path = 0.5 * 4.5e-3 * 40 * std::sin(20 * pi / 180);

// Table 1 contact at distance y from the pitch point along the line of action (Eqs. 2.7, A.3-A.4).
ContactInput table1_contact(double y, double load) {
  ContactInput in;
  in.load = load;
  in.radius_pinion = rb1 * std::tan(20 * pi / 180) + y;
  in.radius_wheel = path - in.radius_pinion;
  in.speed_pinion = omega1 * in.radius_pinion;
  in.speed_wheel = omega2 * in.radius_wheel;
  return in;
}
}  // namespace

TEST_CASE("lubrication factor of Eq. 2.3 is continuous at both regime limits", "[wear][archard]") {
  CHECK(lubrication_factor(0.2) == 1.0);
  CHECK(lubrication_factor(0.5 - 1e-12) == near(lubrication_factor(0.5), 1e-9));
  CHECK(lubrication_factor(4 - 1e-12) == near(0.0, 0, 1e-9));
  CHECK(lubrication_factor(4.0) == 0.0);
  CHECK(lubrication_factor(2.25) == near(0.5, 1e-15));  // 2 (4 - 2.25)/7
  CHECK(regime_of(0.49) == LubricationRegime::boundary);
  CHECK(regime_of(0.5) == LubricationRegime::mixed);
  CHECK(regime_of(4.0) == LubricationRegime::ehl);
}

TEST_CASE("Hertz band: pressure integrates to the line load, p_max = 4/pi p_mean", "[wear][archard]") {
  const ArchardWear w(E, nu, b, Lubricant{}, ArchardOptions{});
  const ContactWear c = w.evaluate(table1_contact(-6e-3, 8927));
  CHECK(c.p_mean * 2 * c.half_width * b == near(8927, 1e-13));
  CHECK(c.p_max / c.p_mean == near(4 / pi, 1e-14));
  // a_H = sqrt(4 F R/(pi b E*)) with Johnson's E* = E/(2(1 - nu^2)) (Eq. A.5).
  CHECK(hertz_half_width(4 * 8927, c.reduced_radius, b, E / (2 * (1 - nu * nu))) ==
        near(2 * c.half_width, 1e-14));
}

TEST_CASE("no sliding and no wear at the pitch point", "[wear][archard]") {
  const ArchardWear w(E, nu, b, Lubricant{}, ArchardOptions{});
  const ContactWear c = w.evaluate(table1_contact(0.0, 8927));
  CHECK(c.sliding_pinion == near(0, 0, 1e-18));
  CHECK(c.wear_pinion == near(0, 0, 1e-25));
  CHECK(c.wear_wheel == near(0, 0, 1e-25));
  // A separated pair (zero load) wears nothing either.
  CHECK(w.evaluate(table1_contact(-6e-3, 0)).wear_pinion == 0);
}

TEST_CASE("magnitudes at the pinion root match the shared notes' estimates", "[wear][archard]") {
  // Notes 5.2 / 6: y = -6 mm, full load. s_P1 ~ 0.6 mm; k_w0 ~ 2.8e-17 1/Pa with
  // L_w = p_max/E', S_w = R_rms/a_H; ~ 5e-21 with Hamrock's W and R_rms/R.
  const ContactInput in = table1_contact(-6e-3, 302 / rb1);
  ArchardOptions contact_scale;
  contact_scale.load_group = LoadGroup::hertz_pressure;
  const ArchardWear def(E, nu, b, Lubricant{}, contact_scale);
  const ContactWear c = def.evaluate(in);
  CHECK(c.sliding_pinion == Approx(0.6e-3).epsilon(0.05));
  CHECK(c.k_w0 == Approx(2.8e-17).epsilon(0.5));
  CHECK(c.regime == LubricationRegime::boundary);
  ArchardOptions h;
  h.load_group = LoadGroup::line_load;
  h.roughness_group = RoughnessGroup::radius;
  const ContactWear ch = ArchardWear(E, nu, b, Lubricant{}, h).evaluate(in);
  CHECK(ch.k_w0 > 2.5e-21);
  CHECK(ch.k_w0 < 1e-20);
}

TEST_CASE("readings of Eq. 2.4 differ by their closed-form ratios", "[wear][archard]") {
  const ContactInput in = table1_contact(-4e-3, 5000);
  const ContactWear base = ArchardWear(E, nu, b, Lubricant{}, ArchardOptions{}).evaluate(in);
  SECTION("p_max vs p_mean in the increment") {
    ArchardOptions o;
    o.pressure = ContactPressure::mean;
    const ContactWear m = ArchardWear(E, nu, b, Lubricant{}, o).evaluate(in);
    CHECK(base.wear_pinion / m.wear_pinion == near(4 / pi, 1e-13));
    CHECK(m.k_w == near(base.k_w, 1e-14));
  }
  SECTION("E* instead of E' in L_w and G_w: 2^(1.219 + 7.377)") {
    ArchardOptions o;
    o.group_modulus = ContactModulus::e_star;
    const ContactWear m = ArchardWear(E, nu, b, Lubricant{}, o).evaluate(in);
    CHECK(m.k_w0 / base.k_w0 == near(std::pow(2.0, 1.219 + 7.377), 1e-12));
  }
  SECTION("E_e = E* doubles k_w0") {
    ArchardOptions o;
    o.equivalent_modulus = ContactModulus::e_star;
    CHECK(ArchardWear(E, nu, b, Lubricant{}, o).evaluate(in).k_w0 / base.k_w0 == near(2.0, 1e-13));
  }
  SECTION("line-load and radius readings") {
    ArchardOptions o;
    o.load_group = LoadGroup::hertz_pressure;
    const ContactWear l = ArchardWear(E, nu, b, Lubricant{}, o).evaluate(in);
    const double ratio = base.p_max / (in.load / b / base.reduced_radius);  // p_max / (w'/R)
    CHECK(l.k_w0 / base.k_w0 == near(std::pow(ratio, 1.219), 1e-12));
    ArchardOptions r;
    r.roughness_group = RoughnessGroup::radius;
    const ContactWear s = ArchardWear(E, nu, b, Lubricant{}, r).evaluate(in);
    CHECK(s.k_w0 / base.k_w0 == near(std::pow(base.half_width / base.reduced_radius, 1.589), 1e-12));
  }
  SECTION("constant coefficient ignores the lubrication state") {
    ArchardOptions o;
    o.coefficient_model = WearCoefficientModel::constant;
    o.constant_coefficient = 3e-17;
    Lubricant thick;
    thick.dynamic_viscosity = 50;  // deep EHL
    const ContactWear m = ArchardWear(E, nu, b, thick, o).evaluate(in);
    CHECK(m.regime == LubricationRegime::ehl);
    CHECK(m.k_w == 3e-17);
    CHECK(m.wear_pinion == near(3e-17 * m.p_max * m.sliding_pinion, 1e-15));
  }
}

TEST_CASE("default reading: k_w0 rises with the load as the seed's Fig. 9 states", "[wear][archard]") {
  // L_w = w'/(E'R) ~ F, S_w = R_rms/a_H ~ F^-1/2: k_w0 ~ F^(1.219 - 1.589/2) at a fixed point.
  const ArchardWear w(E, nu, b, Lubricant{}, ArchardOptions{});
  const double F = 302 / rb1;
  const ContactWear dtp = w.evaluate(table1_contact(-2e-3, 0.57 * F));
  const ContactWear stp = w.evaluate(table1_contact(-2e-3, F));
  CHECK(stp.k_w0 > dtp.k_w0);
  CHECK(stp.k_w0 / dtp.k_w0 == near(std::pow(1 / 0.57, 1.219 - 1.589 / 2), 1e-12));
  // The contact-scale alternative has the opposite trend: k_w0 ~ F^(1.219/2 - 1.589/2).
  ArchardOptions o;
  o.load_group = LoadGroup::hertz_pressure;
  const ArchardWear h(E, nu, b, Lubricant{}, o);
  CHECK(h.evaluate(table1_contact(-2e-3, F)).k_w0 < h.evaluate(table1_contact(-2e-3, 0.57 * F)).k_w0);
}

TEST_CASE("film thickness: lambda at the pitch point and the regime switch", "[wear][archard]") {
  // Notes 5.3: Table 1 pair at 100 rpm, eta0 = 0.1 Pa s, full load: lambda(pitch) ~ 0.33.
  for (FilmThickness f : {FilmThickness::dowson_higginson, FilmThickness::pan_hamrock}) {
    ArchardOptions o;
    o.film = f;
    const ContactWear c = ArchardWear(E, nu, b, Lubricant{}, o).evaluate(table1_contact(0, 302 / rb1));
    CHECK(c.lambda == Approx(0.33).epsilon(0.12));
    CHECK(c.regime == LubricationRegime::boundary);
    // A heavy oil reaches the mixed regime, where k_w < k_w0 (Eq. 2.3), then EHL (no wear).
    Lubricant heavy;
    heavy.dynamic_viscosity = 1.0;
    const ContactWear m = ArchardWear(E, nu, b, heavy, o).evaluate(table1_contact(-3e-3, 302 / rb1));
    CHECK(m.regime == LubricationRegime::mixed);
    CHECK(m.k_w == near(m.k_w0 * 2 * (4 - m.lambda) / 7, 1e-14));
    Lubricant ehl;
    ehl.dynamic_viscosity = 100.0;
    CHECK(ArchardWear(E, nu, b, ehl, o).evaluate(table1_contact(-3e-3, 302 / rb1)).wear_pinion == 0);
  }
  // The two formulas agree within ~15 % here (exponents differ slightly).
  const double dh = min_film_thickness(FilmThickness::dowson_higginson, 0.1, 0.12, 2.6e-8, 2.3e11, 7e-3, 6e5);
  const double ph = min_film_thickness(FilmThickness::pan_hamrock, 0.1, 0.12, 2.6e-8, 2.3e11, 7e-3, 6e5);
  CHECK(ph / dh == Approx(1).epsilon(0.3));
}

TEST_CASE("units scale: lengths x s keep the groups, wear and film scale with s", "[wear][archard]") {
  // Geometric similarity at equal stress: lengths x s, loads x s^2 (line load x s), same speeds
  // of rotation (surface speeds x s), roughness x s. Pressures and every dimensionless group are
  // unchanged, so a_H, s_P, h_min and the per-cycle wear scale with s and k_w0 is invariant.
  const double s = 3.0;
  ContactInput a = table1_contact(-5e-3, 6000), c = a;
  c.load *= s * s;
  c.radius_pinion *= s;
  c.radius_wheel *= s;
  c.speed_pinion *= s;
  c.speed_wheel *= s;
  Lubricant la, lc;
  lc.composite_roughness = s * la.composite_roughness;
  for (FilmThickness f : {FilmThickness::dowson_higginson, FilmThickness::pan_hamrock}) {
    ArchardOptions o;
    o.film = f;
    const ContactWear x = ArchardWear(E, nu, b, la, o).evaluate(a);
    const ContactWear y = ArchardWear(E, nu, s * b, lc, o).evaluate(c);
    CHECK(y.half_width == near(s * x.half_width, 1e-13));
    CHECK(y.p_max == near(x.p_max, 1e-13));
    CHECK(y.sliding_pinion == near(s * x.sliding_pinion, 1e-13));
    CHECK(y.film_thickness == near(s * x.film_thickness, 1e-12));
    CHECK(y.lambda == near(x.lambda, 1e-12));
    CHECK(y.k_w0 == near(x.k_w0, 1e-12));
    CHECK(y.wear_pinion == near(s * x.wear_pinion, 1e-12));
    CHECK(y.wear_wheel == near(s * x.wear_wheel, 1e-12));
  }
}
