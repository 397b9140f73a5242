// The seed's qualitative case-study results (Chen et al. 2021, section 4) on the Table 1 pair,
// for both tip-clearance readings (cases/chen2021.toml: c* = 0.5, chen2021_c025.toml: 0.25),
// and byte-identical reruns of `gearval wear`.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "analytic/wear_evolution.h"
#include "case_model/case_file.h"
#include "case_model/wear_case.h"
#include "util/atomic_file.h"

using namespace gearval;
using namespace gearval::analytic;

namespace {
const char* const cases[] = {GEARVAL_SOURCE_DIR "/cases/chen2021.toml",
                             GEARVAL_SOURCE_DIR "/cases/chen2021_c025.toml"};

struct Fit { double slope = 0, r2 = 0; };
Fit linear_fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  Fit f;
  f.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double icpt = (sy - f.slope * sx) / n, mean = sy / n;
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ss_res += std::pow(y[i] - (f.slope * x[i] + icpt), 2);
    ss_tot += std::pow(y[i] - mean, 2);
  }
  f.r2 = 1 - ss_res / ss_tot;
  return f;
}
}  // namespace

TEST_CASE("Fig. 10: wear is largest at the pinion root, none at the pitch point", "[wear][validation]") {
  for (const char* file : cases) {
    INFO(file);
    const Case c = load_case(file);
    const GearPair pair = make_gear_pair(c);
    const WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
    const double pitch = std::tan(pair.parameters().pressure_angle);
    for (const auto& s : ev.run()) {
      if (s.state.cycles == 0) continue;
      const auto& roll = s.state.pinion.roll();
      const auto& depth = s.state.pinion.depths();
      const std::size_t imax = std::max_element(depth.begin(), depth.end()) - depth.begin();
      CHECK(roll[imax] < pitch);                                   // in the dedendum
      CHECK(depth[imax] > s.state.wheel.max_depth());              // pinion wears more
      CHECK(depth.front() > depth.back());                         // root > tip
      CHECK(s.state.pinion.depth(pitch) < 1e-6 * depth[imax]);     // no sliding at the pitch
    }
  }
}

TEST_CASE("Fig. 9: the wear coefficient rises where STP starts (full load)", "[wear][validation]") {
  for (const char* file : cases) {
    INFO(file);
    const Case c = load_case(file);
    const GearPair pair = make_gear_pair(c);
    const WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
    for (const auto& s : ev.run()) {
      const auto& path = s.path;
      // A tooth's path enters the STP once and leaves it once: both switches must be seen.
      int into_stp = 0, out_of_stp = 0;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        if (path[i].tooth.zone == MeshZone::dtp && path[i + 1].tooth.zone == MeshZone::stp) {
          ++into_stp;
          CHECK(path[i + 1].wear.k_w > path[i].wear.k_w);
        }
        if (path[i].tooth.zone == MeshZone::stp && path[i + 1].tooth.zone == MeshZone::dtp) {
          ++out_of_stp;
          CHECK(path[i].wear.k_w > path[i + 1].wear.k_w);
        }
      }
      CHECK(into_stp == 1);
      CHECK(out_of_stp == 1);
    }
  }
}

TEST_CASE("Fig. 13: the DTP stiffness drops more than the STP stiffness", "[wear][validation]") {
  for (const char* file : cases) {
    INFO(file);
    const Case c = load_case(file);
    const GearPair pair = make_gear_pair(c);
    const WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
    const auto snaps = ev.run();
    const WearSummary k0 = ev.summarize(snaps.front().state, 360);
    REQUIRE(snaps.front().state.cycles == 0);
    for (std::size_t i = 1; i < snaps.size(); ++i) {
      const WearSummary k = ev.summarize(snaps[i].state, 360);
      const double dtp = k0.mean_stiffness_dtp - k.mean_stiffness_dtp;
      const double stp = k0.mean_stiffness_stp - k.mean_stiffness_stp;
      CHECK(dtp > 0);
      CHECK(dtp > 10 * std::fabs(stp));
      CHECK(k.mean_stiffness < k0.mean_stiffness);
    }
  }
}

TEST_CASE("Fig. 14: mean stiffness reduction grows with the maximum pinion-root wear",
          "[wear][validation]") {
  for (const char* file : cases) {
    INFO(file);
    Case c = load_case(file);
    c.wear.output_cycles.clear();
    for (int i = 0; i <= 20; ++i) c.wear.output_cycles.push_back(i * 2.5e4);  // N <= 5e5
    for (const LoadGroup reading : {LoadGroup::line_load, LoadGroup::hertz_pressure}) {
      INFO("L_w reading " << to_string(reading));
      c.wear.archard.load_group = reading;
      const GearPair pair = make_gear_pair(c);
      const WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
      const auto snaps = ev.run();
      const double k0 = ev.summarize(snaps.front().state, 180).mean_stiffness;
      std::vector<double> h, dk;
      for (const auto& s : snaps) {
        const WearSummary w = ev.summarize(s.state, 180);
        if (!h.empty()) {
          CHECK(w.max_pinion_root > h.back());
          CHECK(k0 - w.mean_stiffness > dk.back());
        }
        h.push_back(w.max_pinion_root);
        dk.push_back(k0 - w.mean_stiffness);
      }
      const Fit f = linear_fit(h, dk);
      // Proportional while the root wear is small against the DTP deflection (default reading:
      // <= 10 um at 5e5). The p_max/E' reading wears ~60 um, drives pair 1 towards separation at
      // the pinion's lowest contact point and the root wear saturates (R^2 ~ 0.9, reported).
      if (reading == LoadGroup::line_load) CHECK(f.r2 > 0.999);
      else CHECK(f.r2 > 0.8);
    }
  }
}

TEST_CASE("gearval wear output is byte-identical on rerun", "[wear][validation]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gearval_test_wear_rerun";
  fs::remove_all(dir);
  const std::string cmd = std::string(GEARVAL_BINARY) + " wear " + cases[0] + " --out ";
  REQUIRE(std::system((cmd + (dir / "a").string() + " > /dev/null").c_str()) == 0);
  REQUIRE(std::system((cmd + (dir / "b").string() + " > /dev/null").c_str()) == 0);
  for (const char* f : {"wear_profile.csv", "tvms_analytic.csv", "wear_coefficient.csv",
                        "wear_summary.csv", "wear_convergence.csv"}) {
    INFO(f);
    CHECK(read_file(dir / "a" / f) == read_file(dir / "b" / f));
  }
  fs::remove_all(dir);
}
