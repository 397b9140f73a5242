#include "analytic/archard_wear.h"

#include <fmt/format.h>

#include <cmath>

#include "util/error.h"
#include "util/numbers.h"

namespace gearval::analytic {

namespace {
}

const char* to_string(LubricationRegime r) {
  switch (r) {
    case LubricationRegime::boundary: return "boundary";
    case LubricationRegime::mixed: return "mixed";
    case LubricationRegime::ehl: return "ehl";
    case LubricationRegime::unloaded: return "unloaded";
  }
  return "?";
}
const char* to_string(ContactPressure v) { return v == ContactPressure::max ? "max" : "mean"; }
const char* to_string(FilmThickness v) {
  return v == FilmThickness::dowson_higginson ? "dowson_higginson" : "pan_hamrock";
}
const char* to_string(WearCoefficientModel v) {
  return v == WearCoefficientModel::lubrication ? "lubrication" : "constant";
}
const char* to_string(LoadGroup v) {
  return v == LoadGroup::hertz_pressure ? "hertz_pressure" : "line_load";
}
const char* to_string(RoughnessGroup v) {
  return v == RoughnessGroup::half_width ? "half_width" : "radius";
}
const char* to_string(ContactModulus v) { return v == ContactModulus::e_prime ? "E_prime" : "E_star"; }

double hertz_half_width(double load, double reduced_radius, double face_width, double e_star) {
  return std::sqrt(4.0 * load * reduced_radius / (pi * face_width * e_star));
}

double lubrication_factor(double lambda) {
  if (lambda < 0.5) return 1.0;
  if (lambda < 4.0) return 2.0 * (4.0 - lambda) / 7.0;  // continuous: 1 at 0.5, 0 at 4
  return 0.0;
}

LubricationRegime regime_of(double lambda) {
  return lambda < 0.5 ? LubricationRegime::boundary
         : lambda < 4 ? LubricationRegime::mixed
                      : LubricationRegime::ehl;
}

double min_film_thickness(FilmThickness formula, double eta0, double u_e, double alpha,
                          double e_prime, double reduced_radius, double line_load) {
  const double u = eta0 * u_e / (e_prime * reduced_radius);  // speed parameter
  const double g = alpha * e_prime;                           // materials parameter
  const double w = line_load / (e_prime * reduced_radius);    // load parameter
  if (formula == FilmThickness::dowson_higginson)
    return reduced_radius * 2.65 * std::pow(u, 0.70) * std::pow(g, 0.54) * std::pow(w, -0.13);
  return reduced_radius * 1.714 * std::pow(u, 0.694) * std::pow(g, 0.568) * std::pow(w, -0.128);
}

double boundary_wear_coefficient(double load_group, double viscosity_group, double roughness_group,
                                 double equivalent_modulus) {
  return 3.981e29 * std::pow(load_group, 1.219) * std::pow(viscosity_group, -7.377) *
         std::pow(roughness_group, 1.589) / equivalent_modulus;
}

ArchardWear::ArchardWear(double youngs_modulus, double poisson_ratio, double face_width,
                         const Lubricant& lubricant, const ArchardOptions& options)
    : e_prime_(youngs_modulus / (1.0 - poisson_ratio * poisson_ratio)), b_(face_width),
      lubricant_(lubricant), options_(options) {
  if (!(youngs_modulus > 0) || !(face_width > 0))
    throw InputError(fmt::format("Archard wear needs E > 0 and b > 0, got {} Pa, {} m",
                                 youngs_modulus, face_width));
  if (options.coefficient_model == WearCoefficientModel::lubrication) {
    if (!(lubricant.composite_roughness > 0) || !(lubricant.pressure_viscosity > 0) ||
        !(lubricant.dynamic_viscosity > 0))
      throw InputError(fmt::format(
          "the lubrication wear-coefficient model needs R_rms, alpha and eta0 > 0, got {} m, "
          "{} 1/Pa, {} Pa s (or set wear.coefficient_model = \"constant\")",
          lubricant.composite_roughness, lubricant.pressure_viscosity,
          lubricant.dynamic_viscosity));
    if (!(options.coefficient_scale >= 0))
      throw InputError(fmt::format("wear coefficient scale must be >= 0, got {}",
                                   options.coefficient_scale));
  } else if (!(options.constant_coefficient >= 0)) {
    throw InputError(fmt::format("constant wear coefficient must be >= 0, got {} 1/Pa",
                                 options.constant_coefficient));
  }
}

ContactWear ArchardWear::evaluate(const ContactInput& in) const {
  ContactWear r;
  if (!(in.radius_pinion > 0) || !(in.radius_wheel > 0))
    throw std::invalid_argument(fmt::format("contact curvature radii must be > 0, got {} / {} m",
                                            in.radius_pinion, in.radius_wheel));
  r.reduced_radius = in.radius_pinion * in.radius_wheel / (in.radius_pinion + in.radius_wheel);
  r.entrainment_speed = 0.5 * (in.speed_pinion + in.speed_wheel);
  if (!(in.load > 0)) return r;  // separated pair: no contact, no wear

  const double e_star = 0.5 * e_prime_;
  r.half_width = hertz_half_width(in.load, r.reduced_radius, b_, e_star);
  r.p_max = 2.0 * in.load / (pi * b_ * r.half_width);
  r.p_mean = in.load / (2.0 * b_ * r.half_width);
  r.pressure = options_.pressure == ContactPressure::max ? r.p_max : r.p_mean;
  // Eqs. 2.5-2.6: a point of flank i crosses the band 2 a_H at its own rolling speed U_i while
  // the mate slides past at |U1 - U2|.
  const double slip = std::fabs(in.speed_pinion - in.speed_wheel);
  r.sliding_pinion = in.speed_pinion > 0 ? 2.0 * r.half_width * slip / in.speed_pinion : 0.0;
  r.sliding_wheel = in.speed_wheel > 0 ? 2.0 * r.half_width * slip / in.speed_wheel : 0.0;

  const double line_load = in.load / b_;
  if (r.entrainment_speed > 0 && lubricant_.dynamic_viscosity > 0 &&
      lubricant_.pressure_viscosity > 0)
    r.film_thickness = min_film_thickness(options_.film, lubricant_.dynamic_viscosity,
                                          r.entrainment_speed, lubricant_.pressure_viscosity,
                                          e_prime_, r.reduced_radius, line_load);
  r.lambda = lubricant_.composite_roughness > 0 ? r.film_thickness / lubricant_.composite_roughness
                                                : 0.0;
  r.regime = regime_of(r.lambda);

  if (options_.coefficient_model == WearCoefficientModel::constant) {
    r.k_w = options_.constant_coefficient;
  } else {
    const double em = modulus(options_.group_modulus);
    const double lw = options_.load_group == LoadGroup::hertz_pressure
                          ? r.p_max / em
                          : line_load / (em * r.reduced_radius);
    const double sw = options_.roughness_group == RoughnessGroup::half_width
                          ? lubricant_.composite_roughness / r.half_width
                          : lubricant_.composite_roughness / r.reduced_radius;
    const double gw = lubricant_.pressure_viscosity * em;
    r.k_w0 = options_.coefficient_scale *
             boundary_wear_coefficient(lw, gw, sw, modulus(options_.equivalent_modulus));
    r.k_w = r.k_w0 * lubrication_factor(r.lambda);  // Eq. 2.3
  }
  r.wear_pinion = r.k_w * r.pressure * r.sliding_pinion;  // Eq. 2.2
  r.wear_wheel = r.k_w * r.pressure * r.sliding_wheel;
  return r;
}

}  // namespace gearval::analytic
