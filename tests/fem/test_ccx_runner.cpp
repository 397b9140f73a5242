// Runner failure detection with fake `ccx` scripts that imitate each way ccx fails.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fem/ccx_runner.h"
#include "util/atomic_file.h"
#include "util/error.h"

using namespace gearval::fem;
namespace fs = std::filesystem;

namespace {
const fs::path root = fs::temp_directory_path() / ("gearval_fem_runner_test_" + std::to_string(::getpid()));

const char* good_dat =
    "\\n displacements (vx,vy,vz) for set HUB_ROT and time  0.1000000E+01\\n\\n"
    "       9  0.000000E+00  0.000000E+00  3.976952E-05\\n";

// A fake ccx: a shell script run as `ccx -i job` in the job directory.
std::string fake(const std::string& name, const std::string& body) {
  fs::create_directories(root);
  const fs::path p = root / ("fake_" + name + ".sh");
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  ::chmod(p.c_str(), 0755);
  return p.string();
}

CcxJob job(const std::string& name, double timeout = 20) {
  CcxJob j;
  j.name = name;
  j.dir = root / name;
  j.deck = "*HEADING\n";
  j.timeout_s = timeout;
  j.threads = 3;
  j.expected = {{"displacements", "HUB_ROT", 1.0, 1, 3}};
  return j;
}
}  // namespace

TEST_CASE("Runner accepts a clean job, passes threads and keeps the logs", "[fem][runner]") {
  const auto exe = fake("good", std::string("test -f job.inp || exit 3\necho \"$OMP_NUM_THREADS $CCX_NPROC_EQUATION_SOLVER\" > env.txt\n"
                                           "printf '") + good_dat + "' > job.dat\necho done\necho 'warn' >&2");
  const auto run = run_ccx(job("good"), exe);
  REQUIRE(run.dat.find("displacements", "HUB_ROT", 1.0));
  CHECK(gearval::read_file(root / "good" / "env.txt") == "3 3\n");
  CHECK(gearval::read_file(root / "good" / "stdout.txt") == "done\n");
  CHECK(gearval::read_file(root / "good" / "stderr.txt") == "warn\n");
}

TEST_CASE("Runner keeps ccx's freed memory in its heap unless told not to or the user set MALLOC_*",
          "[fem][runner]") {
  const auto exe = fake("heap", std::string("echo \"${MALLOC_MMAP_THRESHOLD_-unset} ${MALLOC_TRIM_THRESHOLD_-unset}\" > env.txt\n"
                                           "printf '") + good_dat + "' > job.dat");
  ::unsetenv("MALLOC_MMAP_THRESHOLD_");
  ::unsetenv("MALLOC_TRIM_THRESHOLD_");
  ::unsetenv("MALLOC_ARENA_MAX");
  CcxJob on = job("heap_on");
  run_ccx(on, exe);
  CHECK(gearval::read_file(root / "heap_on" / "env.txt") == "4294967296 4294967296\n");
  CcxJob off = job("heap_off");
  off.keep_heap = false;
  run_ccx(off, exe);
  CHECK(gearval::read_file(root / "heap_off" / "env.txt") == "unset unset\n");
  // Any MALLOC_* of the user's: theirs alone reach ccx.
  ::setenv("MALLOC_ARENA_MAX", "1", 1);
  run_ccx(job("heap_user"), exe);
  ::unsetenv("MALLOC_ARENA_MAX");
  CHECK(gearval::read_file(root / "heap_user" / "env.txt") == "unset unset\n");
}

TEST_CASE("Runner detects each failure mode and names job, reason and log", "[fem][runner]") {
  const std::string write_dat = std::string("printf '") + good_dat + "' > job.dat\n";
  SECTION("exit 0 with *ERROR in stdout") {
    const auto exe = fake("err0", write_dat + "echo ' *ERROR in readinput: cannot open file job.inp'\nexit 0");
    CHECK_THROWS_WITH(run_ccx(job("err0"), exe),
                      Catch::Contains("ccx job 'err0' failed") && Catch::Contains("*ERROR in readinput") &&
                          Catch::Contains((root / "err0" / "stdout.txt").string()));
  }
  SECTION("deck error, exit 201") {
    const auto exe = fake("err201", "echo ' *ERROR reading *NODE. Card image:'\nexit 201");
    CHECK_THROWS_WITH(run_ccx(job("err201"), exe), Catch::Contains("exit code 201") && Catch::Contains("*ERROR reading"));
  }
  SECTION("segmentation fault") {
    const auto exe = fake("segv", "kill -SEGV $$");
    CHECK_THROWS_WITH(run_ccx(job("segv"), exe), Catch::Contains("signal 11") && Catch::Contains("segmentation"));
  }
  SECTION("singular system: rc 255, message only in spooles.out") {
    const auto exe = fake("sing", "echo ' fatal error in spooles: matrix is singular' > spooles.out\nexit 255");
    CHECK_THROWS_WITH(run_ccx(job("sing"), exe), Catch::Contains("exit code 255") && Catch::Contains("spooles.out"));
  }
  SECTION("hang past the timeout is killed") {
    const auto exe = fake("hang", "sleep 30");
    CHECK_THROWS_WITH(run_ccx(job("hang", 1.0), exe), Catch::Contains("timed out"));
  }
  SECTION("no .dat") {
    const auto exe = fake("nodat", "exit 0");
    CHECK_THROWS_WITH(run_ccx(job("nodat"), exe), Catch::Contains("no job.dat"));
  }
  SECTION("incomplete .dat: missing block, short row") {
    const auto exe = fake("short", "printf ' displacements (vx,vy,vz) for set HUB_ROT and time  0.1000000E+01\\n\\n  9  0.0E+00' > job.dat");
    CHECK_THROWS_WITH(run_ccx(job("short"), exe), Catch::Contains("incomplete"));
    auto j = job("late");
    j.expected.push_back({"displacements", "HUB_ROT", 2.0, 1, 3});
    CHECK_THROWS_WITH(run_ccx(j, fake("late", write_dat)), Catch::Contains("lacks") && Catch::Contains("at time 2"));
  }
}

TEST_CASE("A job that fails after its required blocks returns them with the reason, otherwise it throws",
          "[fem][runner]") {
  // Step 1's block written, then ccx gives up in step 2 (as in a tangent step that cuts back).
  const std::string body = std::string("printf '") + good_dat +
                           "' > job.dat\necho ' *ERROR: increment size smaller than minimum'\nexit 201";
  auto j = job("partial");
  j.expected.push_back({"displacements", "HUB_ROT", 2.0, 1, 3, false});
  const auto run = run_ccx(j, fake("partial", body));
  CHECK_THAT(run.failure, Catch::Contains("did not finish") && Catch::Contains("increment size smaller than minimum") &&
                              Catch::Contains("partial/stdout.txt"));
  CHECK(run.dat.find("displacements", "HUB_ROT", 1.0));
  CHECK_FALSE(run.dat.find("displacements", "HUB_ROT", 2.0));
  SECTION("every block required: the same job fails") {
    auto all = job("partial_all");
    all.expected.push_back({"displacements", "HUB_ROT", 2.0, 1, 3});
    CHECK_THROWS_WITH(run_ccx(all, fake("partial_all", body)), Catch::Contains("increment size smaller"));
  }
  SECTION("a required block missing: it fails") {
    auto early = job("partial_early");
    early.expected.front().time = 2.0;  // the required block is the one never written
    early.expected.push_back({"displacements", "HUB_ROT", 3.0, 1, 3, false});
    CHECK_THROWS_WITH(run_ccx(early, fake("partial_early", body)), Catch::Contains("increment size smaller"));
  }
  SECTION("a crash after the required blocks") {
    auto crash = job("partial_segv");
    crash.expected.push_back({"displacements", "HUB_ROT", 2.0, 1, 3, false});
    const auto r = run_ccx(crash, fake("partial_segv", std::string("printf '") + good_dat + "' > job.dat\nkill -SEGV $$"));
    CHECK_THAT(r.failure, Catch::Contains("segmentation fault"));
  }
  SECTION("all blocks there: success, no failure") {
    auto ok = job("partial_ok");
    ok.expected.push_back({"displacements", "HUB_ROT", 1.0, 1, 3, false});
    CHECK(run_ccx(ok, fake("partial_ok", std::string("printf '") + good_dat + "' > job.dat")).failure.empty());
  }
}

TEST_CASE("A missing ccx is a clear error", "[fem][runner]") {
  ::setenv("GEARVAL_CCX", "/nonexistent/ccx", 1);
  CHECK_THROWS_AS(ccx_executable(), gearval::ToolError);
  ::unsetenv("GEARVAL_CCX");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  CHECK_THROWS_WITH(ccx_executable(), Catch::Contains("calculix-ccx"));
  ::setenv("PATH", path.c_str(), 1);
  CHECK_THROWS_WITH(run_ccx(job("noexe"), "/nonexistent/ccx"), Catch::Contains("could not execute"));
}
