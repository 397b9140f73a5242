// Requirement: a campaign never loses finished work and says exactly what failed: results are
// published atomically with checksums, corrupted entries are detected, failures keep their log.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "harness/job_cache.h"
#include "util/atomic_file.h"

using namespace gearval::campaign;
namespace fs = std::filesystem;

namespace {
// Stands in for the gearval binary: `fake MODE --out DIR` writes DIR/result.csv, or crashes,
// or exits 0 without output, or hangs.
fs::path fake_gearval(const fs::path& dir) {
  const fs::path p = dir / "fake_gearval.sh";
  std::ofstream(p) << "#!/bin/sh\n"
                      "mode=$1; out=$3\n"
                      "echo \"fake job $mode\"\n"
                      "case $mode in\n"
                      "  ok) echo 'x_m' > $out/result.csv; echo 1 >> $out/result.csv ;;\n"
                      "  crash) echo 'about to crash'; kill -SEGV $$ ;;\n"
                      "  silent) exit 0 ;;\n"
                      "  checkfail) echo 'x_m' > $out/result.csv; exit 1 ;;\n"
                      "  hang) sleep 30 ;;\n"
                      "  bulk|bulkfail) mkdir -p $out/ccx; echo 'x_m' > $out/result.csv; echo deck > $out/ccx/job.inp\n"
                      "    head -c 4096 /dev/zero > $out/ccx/job.sti; echo 1 > $out/ccx/job.dof; : > $out/ccx/job.12d\n"
                      "    if [ $mode = bulkfail ]; then exit 3; fi ;;\n"
                      "esac\n";
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

Job job(const std::string& mode) {
  Job j;
  j.key = "key_" + mode;
  j.kind = "test";
  j.label = "test " + mode;
  j.args = {mode, "--out", "{out}"};
  j.outputs = {"result.csv"};
  j.timeout_s = 2;
  return j;
}
}  // namespace

TEST_CASE("A finished job is published whole and validated by checksum", "[campaign]") {
  const fs::path root = fs::temp_directory_path() / "gearval_cache_ok";
  fs::remove_all(root);
  const JobCache cache(root);
  const auto fake = fake_gearval(root);
  const Job j = job("ok");
  CHECK_FALSE(cache.valid(j));
  const JobOutcome o = cache.execute(j, fake);
  CHECK(o.status == JobStatus::done);
  CHECK(cache.valid(j));
  CHECK(gearval::read_file(cache.entry(j) / "result.csv") == "x_m\n1\n");
  CHECK(fs::is_empty(root / "work"));  // nothing half-written left behind

  // Corrupt the result: detected, the entry is removed so the job reruns.
  std::ofstream(cache.entry(j) / "result.csv") << "x_m\n2\n";
  std::string why;
  CHECK_FALSE(cache.valid(j, &why));
  CHECK(why.find("result.csv checksum mismatch") != std::string::npos);
  CHECK_FALSE(fs::exists(cache.entry(j)));
  CHECK(cache.execute(j, fake).status == JobStatus::done);
  CHECK(cache.valid(j));
  fs::remove_all(root);
}

TEST_CASE("Failures are recorded with reason and log, success clears the record", "[campaign]") {
  const fs::path root = fs::temp_directory_path() / "gearval_cache_fail";
  fs::remove_all(root);
  const JobCache cache(root);
  const auto fake = fake_gearval(root);

  const JobOutcome crash = cache.execute(job("crash"), fake);
  CHECK(crash.status == JobStatus::failed);
  CHECK(crash.reason.find("signal 11") != std::string::npos);
  CHECK(crash.reason.find("about to crash") != std::string::npos);
  REQUIRE(fs::exists(crash.log));
  CHECK(gearval::read_file(crash.log).find("fake job crash") != std::string::npos);
  auto recorded = cache.failure(job("crash"));
  REQUIRE(recorded);
  CHECK(recorded->reason == crash.reason);

  const JobOutcome silent = cache.execute(job("silent"), fake);
  CHECK(silent.status == JobStatus::failed);
  CHECK(silent.reason.find("result.csv is missing") != std::string::npos);

  const JobOutcome hang = cache.execute(job("hang"), fake);
  CHECK(hang.status == JobStatus::failed);
  CHECK(hang.reason.find("timed out") != std::string::npos);
  CHECK_FALSE(cache.valid(job("hang")));

  // A job that failed and later succeeds loses its failure record.
  Job flaky = job("ok");
  flaky.key = "key_crash";
  CHECK(cache.execute(flaky, fake).status == JobStatus::done);
  CHECK_FALSE(cache.failure(flaky));
  fs::remove_all(root);
}

TEST_CASE("A job may declare exit codes that still carry a result", "[campaign]") {
  const fs::path root = fs::temp_directory_path() / "gearval_cache_codes";
  fs::remove_all(root);
  const JobCache cache(root);
  const auto fake = fake_gearval(root);
  Job strict = job("checkfail");
  CHECK(cache.execute(strict, fake).status == JobStatus::failed);  // exit 1 is a failure by default
  Job lenient = job("checkfail");
  lenient.key = "key_checkfail_lenient";
  lenient.result_exit_codes = {0, 1};
  CHECK(cache.execute(lenient, fake).status == JobStatus::done);
  CHECK(cache.valid(lenient));
  Job crash = job("crash");
  crash.result_exit_codes = {0, 1};
  CHECK(cache.execute(crash, fake).status == JobStatus::failed);  // a signal never counts
  fs::remove_all(root);
}

TEST_CASE("A finished entry keeps results, logs and decks, not the bulk intermediates, and a failure keeps everything",
          "[campaign]") {
  const fs::path root = fs::temp_directory_path() / "gearval_cache_bulk";
  fs::remove_all(root);
  fs::create_directories(root);
  const auto fake = fake_gearval(root);
  {
    const JobCache cache(root);
    const Job j = job("bulk");
    REQUIRE(cache.execute(j, fake).status == JobStatus::done);
    const fs::path e = cache.entry(j);
    CHECK(fs::exists(e / "result.csv"));
    CHECK(fs::exists(e / "job.log"));
    CHECK(fs::exists(e / "ccx" / "job.inp"));
    for (const char* f : {"ccx/job.sti", "ccx/job.dof", "ccx/job.12d"}) CHECK_FALSE(fs::exists(e / f));
    const std::string manifest = gearval::read_file(e / "manifest.json");
    CHECK(manifest.find("\"ccx/job.sti\"") != std::string::npos);  // the manifest says what went
    CHECK(manifest.find("\"removed_bytes\": 4098") != std::string::npos);
    CHECK(cache.valid(j));

    // A failed job keeps its whole directory, and its record names it.
    const JobOutcome f = cache.execute(job("bulkfail"), fake);
    REQUIRE(f.status == JobStatus::failed);
    CHECK(f.kept == cache.failed_files(job("bulkfail")));
    CHECK(fs::exists(f.kept / "ccx" / "job.sti"));
    const auto recorded = cache.failure(job("bulkfail"));
    REQUIRE(recorded);
    CHECK(recorded->kept == f.kept);
    CHECK(gearval::read_file(root / "cache" / "key_bulkfail.failed.json").find("\"kept\": \"failed/key_bulkfail\"") !=
          std::string::npos);
  }
  {
    const JobCache keeping(root / "keep", true);  // --keep-work
    const Job j = job("bulk");
    REQUIRE(keeping.execute(j, fake).status == JobStatus::done);
    CHECK(fs::exists(keeping.entry(j) / "ccx" / "job.sti"));
  }
  fs::remove_all(root);
}
