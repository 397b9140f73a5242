// FE regression: a few positions of the Table 1 pair (c* = 0.25) at the coarsest level against
// reviewed gold values (tests/fem/gold/README.md: tolerances and the approve step).
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "tolerance.h"
#include "util/atomic_file.h"
#include "util/csv.h"

namespace fs = std::filesystem;

namespace {

const char* const positions = "0,0.10805,0.21611,0.30440,0.38485";  // as tests/fem/gold/regenerate.sh

fs::path gold_path(const std::string& name) { return fs::path(GEARVAL_SOURCE_DIR) / "tests/fem/gold" / name; }

gearval::CsvData read_gold(const std::string& name) {
  const fs::path f = gold_path(name);
  if (!fs::exists(f)) FAIL("MISSING GOLD FILE " << f << ": run tests/fem/gold/regenerate.sh, review, --approve");
  return gearval::parse_csv(gearval::read_file(f), f.string());
}

// Solves the regression positions at level 0 with `extra` arguments (of chen2021_c025 unless another
// case file is given); returns the output directory.
fs::path solve(const std::string& tag, const std::string& extra,
               const std::string& case_file = std::string(GEARVAL_SOURCE_DIR) + "/cases/chen2021_c025.toml") {
  // Per-process directory: two checkouts testing at once must not share it.
  const fs::path out = fs::temp_directory_path() / ("gearval_fem_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(GEARVAL_BINARY) + " fem " + case_file + extra + " --out " + out.string() +
                          " --theta " + positions + " --level 0 -j 1 > " + out.string() + ".log 2>&1";
  INFO("command: " << cmd);
  REQUIRE(std::system(cmd.c_str()) == 0);
  return out;
}

// Gold tolerances: tests/fem/gold/README.md.
void check_against_gold(const gearval::CsvData& now, const gearval::CsvData& gold) {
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

// Two results of the same positions (a reviewed gold, this run's solves by another engine) agree
// in k within `tolerance` and in the FE zones.
void check_agree(const gearval::CsvData& a, const gearval::CsvData& b, double tolerance, const char* what) {
  REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t i = 0; i < b.rows.size(); ++i) {
    INFO(what << ": row " << i << " theta " << b.rows[i][b.column("theta_rad")]);
    CHECK(a.number(i, "k_N_per_m") == gearval::test::near(b.number(i, "k_N_per_m"), tolerance));
    CHECK(a.rows[i][a.column("zone_fe")] == b.rows[i][b.column("zone_fe")]);
  }
}

}  // namespace

TEST_CASE("FE regression against gold values: condensed contact, the default (chen2021_c025, level 0)",
          "[fem][regression][requires_ccx][condensed]") {
  // Requirement: later runs of the default FE chain (gear bodies meshed and condensed once and
  // placed at every position, mortar rows, finite sliding, 0.05 mm tip edge rounds) reproduce its
  // reviewed reference within tolerance; every check passes, including ccx's static solve of each
  // condensed body.
  const auto gold = read_gold("chen2021_c025_L0_condensed.csv");
  const fs::path out = solve("regression_condensed", "");
  check_against_gold(gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv"), gold);
  const std::string first = gearval::read_file(out / "work" / "N0_L0_p00" / "condensed.txt");
  CHECK(first.find("slave rows: mortar") != std::string::npos);
  // The bodies were built once, by whichever solve came first, and checked by ccx then.
  int built = 0;
  for (const auto& e : fs::recursive_directory_iterator(out / "work"))
    if (e.path().filename() == "bodies.txt") {
      ++built;
      const std::string log = gearval::read_file(e.path());
      INFO(log);
      CHECK(log.find("ccx's static check (in the same run): displacements") != std::string::npos);
    }
  CHECK(built == 1);
}

TEST_CASE("FE regression against gold values: condensed contact on a mesh per position, the cross-check "
          "(chen2021_c025, level 0)",
          "[fem][regression][requires_ccx][condensed]") {
  // Requirement: fem.mesh_per_position = true (the pair re-meshed at every position with nodes on
  // the kinematic contact points, both gears condensed for it) reproduces its reviewed reference,
  // ccx re-solves both gears under the contact forces at the first position, and the default
  // engine's gold agrees with this run within 0.5 % and the same FE zones (it differs by the flanks'
  // discretisation only: no node on the contact point, the whole flank at the contact size).
  const auto gold = read_gold("chen2021_c025_L0_condensed_per_position.csv");
  const fs::path out = solve("regression_per_position", " --mesh-per-position true");
  const auto per_position = gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv");
  check_against_gold(per_position, gold);
  const std::string first = gearval::read_file(out / "work" / "N0_L0_p00" / "condensed.txt");
  CHECK(first.find("ccx re-solve vs condensed") != std::string::npos);
  check_agree(read_gold("chen2021_c025_L0_condensed.csv"), per_position, 5e-3,
              "placed gold against the per-position solves of this run");
}

TEST_CASE("FE regression against gold values: ccx penalty contact, and the condensed default agrees with it "
          "(chen2021_c025, level 0)",
          "[fem][regression][requires_ccx]") {
  // Requirement: ccx's own surface-to-surface penalty contact (the independent formulation, the
  // cross-check) reproduces its reviewed reference on the default meshes; and the default condensed
  // gold agrees with it within 1 %, with the same FE zones (their difference shrinks with
  // refinement: fem/README.md "Condensed contact").
  const auto gold = read_gold("chen2021_c025_L0.csv");
  const fs::path out = solve("regression_ccx", " --contact-solver ccx");
  const auto ccx = gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv");
  check_against_gold(ccx, gold);
  check_agree(read_gold("chen2021_c025_L0_condensed.csv"), ccx, 1e-2, "condensed gold against this run's ccx solves");
}

TEST_CASE("Condensed contact with node-to-segment rows agrees with ccx's contact (chen2021_c025, level 0)",
          "[fem][requires_ccx][condensed]") {
  // Requirement: fem.condensed_constraints = "node_to_segment" (the alternative rows) reaches
  // the solver, and its k agrees with the independent formulation, ccx's surface-to-surface penalty
  // contact on the same meshes (the ccx gold), within the 1 % the default rows are held to, with
  // the same FE zones and all checks passing. Node-to-segment rows want the finer surface as the
  // slave: here the pinion, whose flank near its root carries the corner-size stretch where the
  // entering pair bears (with the default tip-side slave, the wheel's coarser flank, k is 1.2 % low
  // at theta = 0.10805 on level 0, 0.5 % on level 2, and within 0.05 % of the mortar rows on level 3).
  const auto ccx = read_gold("chen2021_c025_L0.csv");
  const fs::path case_file = fs::temp_directory_path() / ("gearval_fem_nts_" + std::to_string(::getpid()) + ".toml");
  gearval::write_file_atomic(case_file, gearval::read_file(fs::path(GEARVAL_SOURCE_DIR) / "cases/chen2021_c025.toml") +
                                            "\n[fem]\ncondensed_constraints = \"node_to_segment\"\nslave = \"pinion\"\n");
  const fs::path out = solve("nts", "", case_file.string());
  const auto now = gearval::parse_csv(gearval::read_file(out / "tvms_fem.csv"), "tvms_fem.csv");
  REQUIRE(now.rows.size() == ccx.rows.size());
  for (std::size_t i = 0; i < ccx.rows.size(); ++i) {
    INFO("against ccx: row " << i << " theta " << ccx.rows[i][ccx.column("theta_rad")] << ", k " << now.number(i, "k_N_per_m")
                             << " / " << ccx.number(i, "k_N_per_m"));
    CHECK(now.number(i, "k_N_per_m") == gearval::test::near(ccx.number(i, "k_N_per_m"), 1e-2));
    CHECK(now.rows[i][now.column("zone_fe")] == ccx.rows[i][ccx.column("zone_fe")]);
    CHECK(now.rows[i][now.column("checks")] == "ok");
  }
  const std::string first = gearval::read_file(out / "work" / "N0_L0_p00" / "condensed.txt");
  CHECK(first.find("slave rows: node-to-segment") != std::string::npos);
}

TEST_CASE("fem.condensed_corner_angle_deg decides whether chen2021's undercut lip is a constrained corner",
          "[fem][requires_ccx][condensed]") {
  // Requirement: the option reaches the solver, and at 7 deg (the default) the pinion's lip, which
  // turns 9.6-9.8 deg at every level, is constrained against the wheel flank; at 10 deg it is
  // not, and under finite sliding it then crosses the wheel flank. On the sharp tooth with
  // node-to-segment rows: a round's vertices turn 7-14 deg
  // each at level 0 and would be counted too, and mortar rows keep the lip off the flank anyway.
  const fs::path root = fs::temp_directory_path() / ("gearval_fem_corner_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  struct Run {
    int corners = -1;
    double penetration = 0;
  };
  auto run = [&](double angle_deg) {
    const fs::path dir = root / fmt::format("a{}", angle_deg);
    const fs::path case_file = root / fmt::format("a{}.toml", angle_deg);
    gearval::write_file_atomic(case_file, gearval::read_file(fs::path(GEARVAL_SOURCE_DIR) / "cases/chen2021.toml") +
                                              fmt::format("\n[fem]\ncontact_solver = \"condensed\"\n"
                                                          "mesh_per_position = true\n"
                                                          "condensed_constraints = \"node_to_segment\"\n"
                                                          "condensed_corner_angle_deg = {}\n"
                                                          "[mesh]\ntip_edge_radius_mm = 0\n",
                                                          angle_deg));
    const std::string cmd = std::string(GEARVAL_BINARY) + " fem " + case_file.string() +
                            " --theta 0.0078539816339744835 --level 0 -j 1 --out " + dir.string() + " > " +
                            dir.string() + ".log 2>&1";
    INFO("command: " << cmd);
    REQUIRE(std::system(cmd.c_str()) == 0);
    const std::string log = gearval::read_file(dir / "work" / "N0_L0_p00" / "condensed.txt");
    Run r;
    REQUIRE(std::sscanf(log.substr(log.find("(of them master-side corners")).c_str(),
                        "(of them master-side corners %d", &r.corners) == 1);
    const auto at = log.find("smallest gap to the slave surface");
    REQUIRE(at != std::string::npos);
    REQUIRE(std::sscanf(log.c_str() + at, "smallest gap to the slave surface %lf", &r.penetration) == 1);
    return r;
  };
  const Run lip = run(7), no_lip = run(10);
  INFO("corners " << lip.corners << " / " << no_lip.corners << ", smallest master gap " << lip.penetration << " / "
                  << no_lip.penetration << " m");
  CHECK(lip.corners == no_lip.corners + 1);
  CHECK(lip.penetration > no_lip.penetration);
}
