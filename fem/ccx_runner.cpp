#include "fem/ccx_runner.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/subprocess.h"

extern char** environ;

namespace gearval::fem {

namespace fs = std::filesystem;

std::string ccx_executable() {
  if (const char* env = std::getenv("GEARVAL_CCX"); env && *env) {
    if (::access(env, X_OK) != 0)
      throw ToolError(fmt::format("GEARVAL_CCX={} is not an executable file", env));
    return env;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / "ccx";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  throw ToolError(
      "CalculiX 'ccx' not found on PATH: install it (apt-get install calculix-ccx) or set "
      "GEARVAL_CCX to the executable");
}

namespace {

std::string slurp(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return "";
  return read_file(p);
}

std::string first_line_with(const std::string& text, const std::string& needle, int extra = 2) {
  const auto pos = text.find(needle);
  if (pos == std::string::npos) return "";
  std::size_t end = pos;
  for (int i = 0; i <= extra && end != std::string::npos; ++i) end = text.find('\n', end + 1);
  std::string s = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  for (auto& c : s)
    if (c == '\n') c = ' ';
  // Collapse runs of blanks: ccx pads its messages.
  std::string out;
  for (char c : s)
    if (!(c == ' ' && !out.empty() && out.back() == ' ')) out += c;
  return out;
}

// The first expected block (only the required ones if required_only) that job.dat lacks or
// holds incomplete; empty if none.
std::string block_problem(const DatFile& dat, const std::vector<ExpectedBlock>& expected, bool required_only) {
  for (const auto& e : expected) {
    if (required_only && !e.required) continue;
    const DatBlock* b = dat.find(e.kind, e.set, e.time);
    if (!b) return fmt::format("job.dat lacks the '{}' block for set '{}' at time {}", e.kind, e.set, e.time);
    if (static_cast<int>(b->ids.size()) < e.min_rows)
      return fmt::format("job.dat block '{}' for set '{}' at time {} is incomplete ({} of {} rows)", e.kind, e.set,
                         e.time, b->ids.size(), e.min_rows);
    for (std::size_t r = 0; r < b->values.size(); ++r)
      if (static_cast<int>(b->values[r].size()) != e.values)
        return fmt::format("job.dat block '{}' for set '{}' at time {} is incomplete (row {} has {} of {} values)",
                           e.kind, e.set, e.time, r + 1, b->values[r].size(), e.values);
  }
  return {};
}

}  // namespace

std::string ccx_version() {
  static const std::string version = [] {
    std::string exe;
    try {
      exe = ccx_executable();
    } catch (const ToolError&) {
      return std::string("unavailable");
    }
    return first_output_line({exe, "-v"}, "Version");
  }();
  return version;
}

CcxRun run_ccx(const CcxJob& job_in, const std::string& executable) {
  CcxJob job = job_in;
  job.dir = fs::absolute(job.dir);  // the child chdir()s there before opening its logs
  fs::create_directories(job.dir);
  for (const char* f : {"job.inp", "job.dat", "job.frd", "job.sta", "job.cvg", "job.12d",
                        "spooles.out", "stdout.txt", "stderr.txt"})
    fs::remove(job.dir / f);
  write_file_atomic(job.dir / "job.inp", job.deck);
  const fs::path log = job.dir / "stdout.txt";
  auto fail = [&](const std::string& reason) {
    return ToolError(fmt::format("ccx job '{}' failed: {} (log: {})", job.name, reason, log.string()));
  };

  // Everything the child needs is prepared before fork(): only async-signal-safe calls after it.
  std::vector<std::string> env_store;
  bool user_malloc = false;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const auto key = kv.substr(0, kv.find('='));
    if (key == "OMP_NUM_THREADS" || key.rfind("CCX_NPROC_", 0) == 0) continue;
    user_malloc = user_malloc || key.rfind("MALLOC_", 0) == 0;
    env_store.push_back(kv);
  }
  const std::string n = std::to_string(std::max(1, job.threads));
  for (const char* k : {"OMP_NUM_THREADS", "CCX_NPROC_EQUATION_SOLVER", "CCX_NPROC_STIFFNESS",
                        "CCX_NPROC_RESULTS"})
    env_store.push_back(std::string(k) + "=" + n);
  if (job.keep_heap && !user_malloc) {
    // Thresholds above any array ccx allocates: every block comes from (and goes back to) the heap.
    env_store.push_back("MALLOC_MMAP_THRESHOLD_=4294967296");
    env_store.push_back("MALLOC_TRIM_THRESHOLD_=4294967296");
  }
  std::vector<char*> envp;
  for (auto& s : env_store) envp.push_back(s.data());
  envp.push_back(nullptr);
  const std::string dir = job.dir.string(), out = log.string(), err = (job.dir / "stderr.txt").string();
  std::string exe = executable;
  char arg0[] = "ccx", arg1[] = "-i", arg2[] = "job";
  char* argv[] = {arg0, arg1, arg2, nullptr};

  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw fail(fmt::format("fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    ::setpgid(0, 0);  // own process group, so a timeout kills ccx and anything it started
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // and ccx dies with us if gearval is killed
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0) ::_exit(126);
    ::dup2(fo, 1);
    ::dup2(fe, 2);
    const int fi = ::open("/dev/null", O_RDONLY);
    if (fi >= 0) ::dup2(fi, 0);
    ::execve(exe.c_str(), argv, envp.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so the group exists before any kill below

  int status = 0;
  struct rusage ru {};
  bool timed_out = false;
  for (;;) {
    const pid_t r = ::wait4(pid, &status, WNOHANG, &ru);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw fail(fmt::format("wait failed: {}", std::strerror(errno)));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > job.timeout_s) {
      ::kill(-pid, SIGKILL);
      ::wait4(pid, &status, 0, &ru);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  CcxRun run;
  run.dir = job.dir;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.max_rss_kb = ru.ru_maxrss;
  const fs::path dat = job.dir / "job.dat";
  // A failure after every required block was written loses only optional steps: the run stands,
  // with the reason beside it. Otherwise (or when nothing is optional) the job failed.
  const bool some_optional =
      std::any_of(job.expected.begin(), job.expected.end(), [](const ExpectedBlock& e) { return !e.required; });
  // Returns only if the run stands (run.failure set); throws otherwise.
  auto keep_partial_or_throw = [&](const std::string& reason) {
    if (some_optional && fs::exists(dat)) {
      DatFile d = parse_dat(read_file(dat));
      if (block_problem(d, job.expected, true).empty()) {
        run.dat = std::move(d);
        run.failure = fmt::format("ccx job '{}' did not finish: {} (log: {})", job.name, reason, log.string());
        return;
      }
    }
    throw fail(reason);
  };

  if (timed_out) {
    keep_partial_or_throw(fmt::format("timed out after {:.0f} s (killed)", job.timeout_s));
    return run;
  }
  const std::string stdout_text = slurp(log);
  const std::string error_line = first_line_with(stdout_text, "*ERROR");
  const std::string spooles = first_line_with(slurp(job.dir / "spooles.out"), "error", 1);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    keep_partial_or_throw(fmt::format("killed by signal {} ({}){}", sig,
                                      sig == SIGSEGV ? "segmentation fault" : strsignal(sig),
                                      error_line.empty() ? "" : "; " + error_line));
    return run;
  }
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (rc == 127) throw fail(fmt::format("could not execute '{}'", exe));
  if (rc != 0) {
    std::string why = fmt::format("exit code {}", rc);
    if (!error_line.empty()) why += "; " + error_line;
    if (!spooles.empty()) why += "; spooles.out: " + spooles;
    if (rc == 255 && error_line.empty() && spooles.empty()) why += " (singular system?)";
    keep_partial_or_throw(why);
    return run;
  }
  if (!error_line.empty()) {
    keep_partial_or_throw("exit code 0 but stdout has " + error_line);
    return run;
  }
  if (!fs::exists(dat)) throw fail("no job.dat written");
  run.dat = parse_dat(read_file(dat));
  if (const std::string problem = block_problem(run.dat, job.expected, false); !problem.empty()) keep_partial_or_throw(problem);
  return run;
}

}  // namespace gearval::fem
