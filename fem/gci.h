// Grid convergence index (Roache 1994; procedure of Celik et al., J. Fluids Eng. 130 (2008)
// 078001; fem.md §7) from three systematically refined solutions f1 (fine), f2, f3 (coarse).
#pragma once
#include <cstddef>
#include <map>
#include <vector>

namespace gearval::fem {

struct GciResult {
  double r21 = 0, r32 = 0;      // effective refinement ratios h_coarse / h_fine
  double order = 0;             // observed order p
  bool monotone = false;        // (f3 - f2) and (f2 - f1) have the same sign
  bool diverging = false;       // monotone, but the changes do not shrink: order forced to 0.5
  double extrapolated = 0;      // Richardson f_ext = (r21^p f1 - f2) / (r21^p - 1)
  double gci_fine = 0;          // Fs |(f2 - f1)/f1| / (r21^p - 1)   (relative, 0.01 = 1 %)
  double gci_medium = 0;        // Fs |(f3 - f2)/f2| / (r32^p - 1)
  double asymptotic_ratio = 0;  // gci_medium / (r21^p gci_fine): ~1 in the asymptotic range
};

// Effective ratio in 2-D from element counts: (N_fine / N_coarse)^(1/2).
double effective_ratio(double n_fine, double n_coarse);

// Fs = 1.25 (three grids). The order is found by fixed-point iteration of
// p = |ln|e32/e21| + ln((r21^p - s)/(r32^p - s))| / ln r21, s = sign(e32/e21), clipped to
// [0.5, 8] so oscillatory or degenerate data still give a finite, conservative GCI; a diverging
// sequence (changes that do not shrink) gets 0.5. If f1 == f2 == f3 the GCI is 0.
GciResult grid_convergence(double f1, double f2, double f3, double r21, double r32);

// Roache's GCI of a solution f judged against an extrapolate f_ext of the exact answer:
// Fs |f - f_ext| / |f|. For the fine grid of the triplet that gave f_ext it equals gci_fine.
double gci_against(double f, double extrapolated, double safety_factor = 1.25);

// Whether one level's GCIs certify it: one per sentinel (`sentinels` of them), each finite and <= limit.
bool level_certified(const std::vector<double>& gcis, std::size_t sentinels, double limit);

// The coarsest level whose GCI is <= limit at every one of `sentinels` positions (a level missing
// a sentinel, or with a non-finite GCI there, does not count); -1 if there is none.
int coarsest_certified_level(const std::map<int, std::vector<double>>& gci_by_level, std::size_t sentinels,
                             double limit);

}  // namespace gearval::fem
