// Requirement: `gearval mesh` writes a Gmsh-readable mesh, the plot tables and a PNG, reruns are
// byte-identical, and bad input ends with exit code 2 (not a crash).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "case_text.h"

namespace fs = std::filesystem;

namespace {
int run(const std::string& args) {
  const std::string cmd = std::string(GEARVAL_BINARY) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("gearval mesh writes msh, tables and picture, and reruns are identical", "[cli]") {
  const fs::path dir = fs::temp_directory_path() / "gearval_test_cmd_mesh";
  fs::remove_all(dir);
  const std::string base = std::string("mesh ") + GEARVAL_SOURCE_DIR +
                           "/cases/chen2021.toml --theta 0.3 --level 0 --synthetic-wear-um 10 --out ";
  REQUIRE(run(base + (dir / "a").string()) == 0);
  REQUIRE(run(base + (dir / "b").string() + " --no-plot") == 0);
  for (const char* f : {"mesh.msh", "mesh_nodes.csv", "mesh_elements.csv", "mesh_surfaces.csv",
                        "mesh_contact.csv", "mesh_summary.csv"}) {
    CHECK(fs::file_size(dir / "a" / f) > 0);
    CHECK(slurp(dir / "a" / f) == slurp(dir / "b" / f));
  }
  CHECK(fs::file_size(dir / "a" / "mesh.png") > 10000);
  CHECK(slurp(dir / "a" / "mesh.msh").rfind("$MeshFormat\n2.2 0 8\n", 0) == 0);
  fs::remove_all(dir);
}

TEST_CASE("gearval mesh: bad input exits with 2", "[cli]") {
  const fs::path dir = fs::temp_directory_path() / "gearval_test_cmd_mesh_bad";
  fs::create_directories(dir);
  {
    std::ofstream c(dir / "bad.toml");
    c << gearval::test::complete_case("[gear_pair]\nbore_radius_pinion_mm = 35\n");  // beyond the pinion root circle
  }
  CHECK(run("mesh " + (dir / "bad.toml").string() + " --theta 0.1 --out " + (dir / "o").string()) == 2);
  CHECK(run(std::string("mesh ") + GEARVAL_SOURCE_DIR + "/cases/chen2021.toml --theta 0.1 --element hex20 --out " +
            (dir / "o").string()) == 2);
  CHECK(run(std::string("mesh ") + GEARVAL_SOURCE_DIR + "/cases/chen2021.toml --theta 0.1 --synthetic-wear-um 3000 --out " +
            (dir / "o").string()) == 2);
  fs::remove_all(dir);
}
