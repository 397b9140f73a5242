// FE regression: a few positions of the Table 1 pair (c* = 0.25) at the coarsest level against
// reviewed gold values (tests/fem/gold/README.md: tolerances and the approve step).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "tolerance.h"
#include "util/atomic_file.h"
#include "util/csv.h"

namespace fs = std::filesystem;

TEST_CASE("FE regression against gold values (chen2021_c025, level 0)", "[fem][regression][requires_ccx]") {
  // Requirement: later runs of the FE chain reproduce the reviewed reference within tolerance.
  const fs::path gold_file = fs::path(GEARVAL_SOURCE_DIR) / "tests/fem/gold/chen2021_c025_L0.csv";
  if (!fs::exists(gold_file))
    FAIL("MISSING GOLD FILE " << gold_file << ": run tests/fem/gold/regenerate.sh, review, --approve");
  // Per-process directory: two checkouts testing at once must not share it.
  const fs::path out = fs::temp_directory_path() / ("gearval_fem_regression_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // Same positions and level as tests/fem/gold/regenerate.sh.
  const std::string cmd = std::string(GEARVAL_BINARY) + " fem " + GEARVAL_SOURCE_DIR +
                          "/cases/chen2021_c025.toml --out " + out.string() +
                          " --theta 0,0.10805,0.21611,0.30440,0.38485 --level 0 -j 1 > " + (out.string() + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO("command: " << cmd);
  REQUIRE(rc == 0);
  const auto gold = gearval::parse_csv(gearval::read_file(gold_file), gold_file.string());
  const auto now = gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv");
  REQUIRE(now.rows.size() == gold.rows.size());
  for (std::size_t i = 0; i < gold.rows.size(); ++i) {
    INFO("CSVDIFF row " << i << " theta " << gold.rows[i][gold.column("theta_rad")]);
    CHECK(now.number(i, "theta_rad") == gearval::test::near(gold.number(i, "theta_rad"), 1e-12));
    for (const char* col : {"k_N_per_m", "k_tangent_N_per_m", "rotation_rad"}) {
      INFO(col);
      CHECK(now.number(i, col) == gearval::test::near(gold.number(i, col), 1e-3));
    }
    CHECK(now.rows[i][now.column("zone_fe")] == gold.rows[i][gold.column("zone_fe")]);
    CHECK(now.rows[i][now.column("loaded_pairs")] == gold.rows[i][gold.column("loaded_pairs")]);
    CHECK(now.rows[i][now.column("checks")] == "ok");
  }
}

TEST_CASE("Condensed contact agrees with ccx's penalty contact (chen2021_c025, level 0)",
          "[fem][regression][requires_ccx][condensed]") {
  // Requirement: the condensed solver (ccx's gear stiffness matrices, exact node-to-segment
  // contact) and ccx's own surface-to-surface penalty contact, two formulations of the same
  // meshes, give the same k within 1 % at the coarsest level (measured -0.47 ... +0.44 %; their
  // difference shrinks with refinement, fem/README.md "Condensed contact"), the same FE zones,
  // and the condensed solve's own checks pass, including ccx's re-solve at the first position.
  const fs::path gold_file = fs::path(GEARVAL_SOURCE_DIR) / "tests/fem/gold/chen2021_c025_L0.csv";
  const fs::path out = fs::temp_directory_path() / ("gearval_fem_condensed_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(GEARVAL_BINARY) + " fem " + GEARVAL_SOURCE_DIR +
                          "/cases/chen2021_c025.toml --contact-solver condensed --out " + out.string() +
                          " --theta 0,0.10805,0.21611,0.30440,0.38485 --level 0 -j 1 > " + (out.string() + ".log") +
                          " 2>&1";
  INFO("command: " << cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto gold = gearval::parse_csv(gearval::read_file(gold_file), gold_file.string());
  const auto now = gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv");
  REQUIRE(now.rows.size() == gold.rows.size());
  for (std::size_t i = 0; i < gold.rows.size(); ++i) {
    INFO("row " << i << " theta " << gold.rows[i][gold.column("theta_rad")]);
    CHECK(now.number(i, "k_N_per_m") == gearval::test::near(gold.number(i, "k_N_per_m"), 1e-2));
    CHECK(now.rows[i][now.column("zone_fe")] == gold.rows[i][gold.column("zone_fe")]);
    CHECK(now.rows[i][now.column("checks")] == "ok");
  }
  const std::string first = gearval::read_file(out / "work" / "N0_L0_p00" / "condensed.txt");
  CHECK(first.find("ccx re-solve vs condensed") != std::string::npos);
}
