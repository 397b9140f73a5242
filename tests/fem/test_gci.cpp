// Roache GCI on manufactured sequences f(h) = f_ext + C h^p, whose order and limit are known.
#include <catch2/catch.hpp>
#include <cmath>

#include "fem/gci.h"
#include "tolerance.h"

using namespace gearval::fem;
using gearval::test::near;

TEST_CASE("GCI recovers order and Richardson limit of f = f_ext + C h^p", "[fem][gci]") {
  for (double p : {1.0, 1.5, 2.0}) {
    for (auto [r21, r32] : {std::pair{std::sqrt(2.0), std::sqrt(2.0)}, std::pair{1.3, 1.6}}) {
      const double fext = 3.0e8, C = -2.0e7, h1 = 0.1, h2 = h1 * r21, h3 = h2 * r32;
      const double f1 = fext + C * std::pow(h1, p), f2 = fext + C * std::pow(h2, p), f3 = fext + C * std::pow(h3, p);
      const auto g = grid_convergence(f1, f2, f3, r21, r32);
      INFO("p " << p << " r21 " << r21 << " r32 " << r32);
      CHECK(g.monotone);
      CHECK(g.order == near(p, 1e-8));
      CHECK(g.extrapolated == near(fext, 1e-10));
      CHECK(g.gci_fine == near(1.25 * std::abs((f2 - f1) / f1) / (std::pow(r21, p) - 1), 1e-8));
      // In the asymptotic range GCI_medium = r21^p GCI_fine up to the f1/f2 normalisation.
      CHECK(g.asymptotic_ratio == near(f1 / f2, 1e-6));
    }
  }
}

TEST_CASE("GCI edge cases: identical solutions, oscillation, bad ratios", "[fem][gci]") {
  const auto same = grid_convergence(1.0, 1.0, 1.0, 1.5, 1.5);
  CHECK(same.gci_fine == 0);
  CHECK(same.extrapolated == 1.0);
  const auto osc = grid_convergence(1.00, 1.01, 0.99, 1.5, 1.5);
  CHECK_FALSE(osc.monotone);
  CHECK(std::isfinite(osc.gci_fine));
  CHECK(osc.order >= 0.5);
  CHECK(osc.order <= 8.0);
  CHECK_THROWS(grid_convergence(1, 2, 3, 1.0, 1.5));
  CHECK(effective_ratio(4000, 1000) == near(2.0));
}

TEST_CASE("GCI of coarser levels against the finest triplet's extrapolate", "[fem][gci]") {
  // f(h) = f_ext + C h^2 on five levels h_L = h0 / sqrt(2)^L: the finest triplet recovers f_ext
  // exactly, so every level's GCI is Fs |C| h_L^2 / f_L, known in closed form.
  const double fext = 2.4e8, C = 3.0e9, h0 = 0.4, r = std::sqrt(2.0);
  std::vector<double> f;
  for (int L = 0; L < 5; ++L) f.push_back(fext + C * std::pow(h0 / std::pow(r, L), 2));
  const auto g = grid_convergence(f[4], f[3], f[2], r, r);
  REQUIRE(g.extrapolated == near(fext, 1e-10));
  for (int L = 0; L < 5; ++L) {
    const double h = h0 / std::pow(r, L);
    CHECK(gci_against(f[L], g.extrapolated) == near(1.25 * C * h * h / f[L], 1e-8));
  }
  CHECK(gci_against(f[4], g.extrapolated) == near(g.gci_fine, 1e-8));  // the finest level: GCI_fine
  CHECK(gci_against(-2.0, -1.0, 3.0) == near(1.5));                     // Fs |f - f_ext| / |f|
  CHECK_THROWS(gci_against(0.0, 1.0));
  CHECK_THROWS(gci_against(1.0, std::nan("")));
}

TEST_CASE("Coarsest level certified at every sentinel", "[fem][gci]") {
  const double nan = std::nan("");
  // Level 1 misses the limit at one sentinel, level 2 meets it at all four, level 3 too.
  std::map<int, std::vector<double>> gci = {{1, {0.004, 0.012, 0.003, 0.002}},
                                            {2, {0.004, 0.009, 0.003, 0.002}},
                                            {3, {0.001, 0.002, 0.001, 0.001}}};
  CHECK(coarsest_certified_level(gci, 4, 0.01) == 2);
  CHECK(coarsest_certified_level(gci, 4, 0.0005) == -1);
  CHECK(coarsest_certified_level(gci, 4, 0.012) == 1);  // the limit is inclusive
  gci[2] = {0.004, 0.009, 0.003};                       // a sentinel missing: level 2 does not count
  CHECK(coarsest_certified_level(gci, 4, 0.01) == 3);
  gci[3] = {0.001, nan, 0.001, 0.001};                  // NaN is not a pass
  CHECK(coarsest_certified_level(gci, 4, 0.01) == -1);
  CHECK(coarsest_certified_level({}, 4, 0.01) == -1);
}

TEST_CASE("A sequence whose changes grow under refinement is diverging, not converged", "[fem][gci]") {
  // chen2021 at theta = 0, levels 4/3/2 (fem/README.md): k rises by 0.15 % and then by 0.34 %.
  // Celik's |ln|e32/e21|| alone gives p = 2.35 and GCI 0.35 %; the changes do not shrink.
  const double r21 = 1.3976, r32 = 1.3857;
  const auto g = grid_convergence(2.31836e8, 2.31041e8, 2.30688e8, r21, r32);
  CHECK(g.monotone);
  CHECK(g.diverging);
  CHECK(g.order == 0.5);
  const double a21 = std::pow(r21, 0.5) - 1;
  CHECK(g.gci_fine == near(1.25 * (2.31836e8 - 2.31041e8) / 2.31836e8 / a21, 1e-12));
  CHECK(g.gci_fine > 0.02);
  // Equal ratios: the boundary is |e32| = |e21|; just inside it the sequence converges.
  CHECK(grid_convergence(1.0, 1.1, 1.2, 1.5, 1.5).diverging);
  CHECK_FALSE(grid_convergence(1.0, 1.1, 1.2001, 1.5, 1.5).diverging);
  CHECK(grid_convergence(1.0, 1.1, 1.15, 1.5, 1.5).diverging);  // the coarse change is half the fine one
  CHECK_FALSE(grid_convergence(1.0, 1.1, 1.0, 1.5, 1.5).diverging);  // oscillatory, flagged as such
}
