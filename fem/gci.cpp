#include "fem/gci.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace gearval::fem {

double effective_ratio(double n_fine, double n_coarse) {
  if (!(n_fine > 0 && n_coarse > 0)) throw InputError("effective_ratio: element counts must be > 0");
  return std::sqrt(n_fine / n_coarse);
}

GciResult grid_convergence(double f1, double f2, double f3, double r21, double r32) {
  if (!(r21 > 1 && r32 > 1))
    throw InputError(fmt::format("grid_convergence: refinement ratios must exceed 1 (r21 {}, r32 {})", r21, r32));
  GciResult g;
  g.r21 = r21;
  g.r32 = r32;
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0 && e32 == 0) {
    g.order = 0;
    g.monotone = true;
    g.extrapolated = f1;
    g.asymptotic_ratio = 1;
    return g;
  }
  g.monotone = e21 * e32 > 0;
  const double s = e32 / e21 >= 0 ? 1.0 : -1.0;
  double p = 2.0;
  if (e21 == 0) {
    p = 8.0;  // fine pair already identical: the fastest order we admit
  } else if (e32 == 0) {
    p = 0.5;
  } else {
    for (int it = 0; it < 200; ++it) {
      const double q = std::log((std::pow(r21, p) - s) / (std::pow(r32, p) - s));
      const double next = std::clamp(std::abs(std::log(std::abs(e32 / e21)) + q) / std::log(r21), 0.5, 8.0);
      if (!std::isfinite(next)) break;
      if (std::abs(next - p) < 1e-12) {
        p = next;
        break;
      }
      p = next;
    }
  }
  // Diverging: the fine change is as large as the coarse one would be for any p > 0 (the p -> 0
  // limit of e32/e21 = r21^p (r32^p - 1) / (r21^p - 1) is ln r32 / ln r21). No order is observed;
  // Celik's |ln|e32/e21|| would report a positive one and a small GCI for changes that grow.
  g.diverging = g.monotone && std::abs(e32 / e21) <= std::log(r32) / std::log(r21);
  if (g.diverging) p = 0.5;
  g.order = p;
  const double a21 = std::pow(r21, p) - 1, a32 = std::pow(r32, p) - 1;
  g.extrapolated = f1 + (f1 - f2) / a21;
  g.gci_fine = 1.25 * std::abs(e21 / f1) / a21;
  g.gci_medium = 1.25 * std::abs(e32 / f2) / a32;
  g.asymptotic_ratio = g.gci_fine > 0 ? g.gci_medium / (std::pow(r21, p) * g.gci_fine) : 0;
  return g;
}

double gci_against(double f, double extrapolated, double safety_factor) {
  if (!(std::isfinite(f) && f != 0 && std::isfinite(extrapolated)))
    throw InputError(fmt::format("gci_against: solution {} and extrapolate {} must be finite, solution != 0", f,
                                 extrapolated));
  return safety_factor * std::abs((f - extrapolated) / f);
}

bool level_certified(const std::vector<double>& gcis, std::size_t sentinels, double limit) {
  return sentinels > 0 && gcis.size() == sentinels &&
         std::all_of(gcis.begin(), gcis.end(), [&](double g) { return std::isfinite(g) && g <= limit; });
}

int coarsest_certified_level(const std::map<int, std::vector<double>>& gci_by_level, std::size_t sentinels,
                             double limit) {
  for (const auto& [level, gcis] : gci_by_level)  // std::map: ascending levels
    if (level_certified(gcis, sentinels, limit)) return level;
  return -1;
}

}  // namespace gearval::fem
