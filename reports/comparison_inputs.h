// The inputs of a comparison, read from the files the other commands write: the FE sweep
// (tvms_fem.csv), the wear profiles (wear_profile.csv), the convergence studies (convergence.csv,
// convergence_levels.csv) and which of their sentinels bound a wear state's figures; and the
// paper's own Table 2, for the paper's gear pair only.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analytic/gear_geometry.h"
#include "analytic/wear_state.h"
#include "reports/comparison.h"

namespace gearval::reports {

// Chen et al. (2021), Table 2 [%], for their Table 1 pair.
struct PaperRow {
  double cycles, max_stp, max_dtp, mean;
};
const std::vector<PaperRow>& paper_table2();
// Whether `gear` at `torque` [N m] is the paper's Table 1 pair (16/24 teeth, m = 4.5 mm, b = 14 mm,
// 20 deg, 302 N m; any tip clearance): only then do its Table 2 figures stand beside a comparison.
bool paper_pair(const analytic::GearPairParameters& gear, double torque);
// The paper's row at `cycles`, if the pair is the paper's and it reports that wear state.
const PaperRow* paper_row(double cycles, bool is_paper_pair);

bool same_cycles(double a, double b);  // equal up to 1e-9 relative
std::optional<double> parse_real(const std::string& s);  // the whole of s as a number, else nothing

// The file's contents; InputError "PATH: not found (hint)" if it does not exist.
std::string need_file(const std::filesystem::path& p, const std::string& hint);

struct FeRow {
  double cycles = 0, theta = 0, k = 0;
  Zone zone_theory = Zone::stp, zone_fe = Zone::stp;
  long long level = 0;
  std::string checks = "ok";  // FE sanity checks of the solve ("ok" or the failures)
};

// tvms_fem.csv by wear state; where a position was solved at several mesh levels the finest is
// used. k_column: which FE stiffness definition is compared (secant k_N_per_m or tangent).
std::map<double, std::vector<FeRow>> read_fem(const std::filesystem::path& file, const std::string& k_column);

// wear_profile.csv: cycles, gear (pinion|wheel), roll_angle_rad, depth_m -> one WearState per N
// (none if the file does not exist).
std::map<double, analytic::WearState> read_wear_profiles(const std::filesystem::path& file);

struct Sentinel {
  std::optional<double> cycles;  // absent: the study applies to every wear state
  double theta = 0;
  Zone zone = Zone::stp;
  bool both_zones = false;  // a zone-change sentinel bounds the error on either side of it
  std::optional<long long> level_fine, level_medium;
  double gci_fine = 0, gci_medium = not_a_number;  // fractions of k
};

// convergence.csv of `gearval fem --convergence`: one row per sentinel and level triplet, with
// gci_fine (the error band of the fine level) and gci_medium (of the medium level), fractions.
// Also accepted: gci_fine_pct / gci_pct (percent); optional cycles, zone_theory columns.
std::vector<Sentinel> read_convergence(const std::filesystem::path& file, const analytic::GearPair& pair);

// convergence_levels.csv: one row per sentinel and level, with the level's GCI as
// fem.gci_reference attributed it (column gci, a fraction). Preferred over convergence.csv.
std::vector<Sentinel> read_convergence_levels(const std::filesystem::path& file);

// Sentinels of one wear state solved at mesh level `level`. A study of that N gives its own
// sentinels; the healthy study covers the positions that study lacks. `used`: the N of the study
// used; `n_own`: how many of the sentinels, first in the result, are the state's own.
std::vector<GciSentinel> sentinels_for(const std::vector<Sentinel>& all, double cycles, long long level,
                                       double period, double& used, std::size_t& n_own);

}  // namespace gearval::reports
