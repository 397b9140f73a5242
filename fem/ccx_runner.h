// Runs one CalculiX job in its own work directory and decides whether it succeeded.
//
// ccx's exit code alone is unreliable (fem.md §4): a missing input exits 0 with "*ERROR", deck
// errors exit 201, degenerate decks segfault, a singular system exits 255 with the reason only in
// spooles.out. Success therefore means: exit code 0, no "*ERROR" line in stdout, and every
// expected .dat block present with its expected row count.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "fem/ccx_output.h"

namespace gearval::fem {

struct ExpectedBlock {
  std::string kind;  // e.g. "displacements", "total force"
  std::string set;
  double time = 0;    // total time [-]
  int min_rows = 1;
  int values = 3;  // numbers per row after the id (vx,vy,vz / fx,fy,fz / press,tang1,tang2)
  // false: the block belongs to a step the caller can do without (the gear solve's 1.1 T step,
  // there only for the tangent stiffness). A job with such blocks may end early, see run_ccx.
  bool required = true;
};

struct CcxJob {
  std::string name;               // shown in errors
  std::filesystem::path dir;      // created; old job files in it are removed first
  std::string deck;               // written as dir/job.inp
  int threads = 1;                // OMP_NUM_THREADS and CCX_NPROC_* for this job
  double timeout_s = 900;         // wall-clock limit [s]; the job's process group is killed after it
  // Tell glibc to keep freed memory in ccx's heap (MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_)
  // instead of unmapping its large arrays and faulting them in again every Newton iteration;
  // MALLOC_* variables already in the environment win. Same results, less time, more memory
  // (fem/README.md, "Solve time").
  bool keep_heap = true;
  std::vector<ExpectedBlock> expected;
};

struct CcxRun {
  // Empty: the job succeeded. Otherwise why ccx did not finish, for a job that failed after
  // writing every required block (only possible when some expected blocks are not required).
  std::string failure;
  DatFile dat;
  std::filesystem::path dir;
  double wall_s = 0;       // [s]
  long max_rss_kb = 0;     // peak resident memory of ccx [KiB] (getrusage of the child)
};

// The ccx executable: $GEARVAL_CCX if set, else "ccx" on PATH. Throws ToolError if not found.
std::string ccx_executable();
// The line of `ccx -v` naming its version ("unavailable" without a ccx); computed once.
std::string ccx_version();

// Runs the job; stdout.txt / stderr.txt and ccx's job.sta, job.cvg, job.dat, job.12d stay in
// job.dir. Throws ToolError("ccx job 'NAME' failed: REASON (log: PATH)") on any failure, except
// that a job whose ccx fails (error, crash, timeout, missing block) after job.dat holds every
// required block complete returns normally, with the reason in CcxRun::failure.
CcxRun run_ccx(const CcxJob& job, const std::string& executable = ccx_executable());

}  // namespace gearval::fem
