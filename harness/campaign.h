// Verification campaigns: cases x wear states x positions x mesh levels, run as cached jobs.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "harness/job_cache.h"

namespace gearval::campaign {

struct CampaignOptions {
  std::vector<std::filesystem::path> cases;
  std::filesystem::path out;
  int jobs = 2;                    // concurrent jobs (local) / array throttle (slurm)
  double memory_budget_mb = 0;     // 0 = 75 % of physical memory
  bool dry_run = false;
  bool retry_failed = false;
  std::string executor = "local";  // local | slurm
  std::optional<int> level;        // FE mesh level (default: the case's)
  std::optional<int> positions;    // FE positions per period (default: the case's)
  std::optional<std::vector<double>> theta;  // explicit FE positions [rad] (override positions)
  std::optional<std::vector<double>> cycles;  // wear states (default: the case's output cycles)
  bool convergence = true;         // include the FE convergence (GCI) study of each case
  bool progress_bar = true;        // only drawn on a terminal
  // Keep the bulk intermediates (ccx decks and matrices, the condensed bodies' store images) that
  // a finished campaign otherwise deletes.
  bool keep_work = false;
  std::optional<double> free_space_mb;  // the output file system's free space (default: measured)
};

struct Plan {
  std::vector<Job> jobs;
  std::vector<std::string> case_names;
  std::map<std::string, std::filesystem::path> tolerances;  // gate file per case ("" = not gated)
};

// Tool versions that enter every cache key ("ccx 2.20; gmsh 4.8.4; gearval model X").
std::string tool_versions();
// Throws ToolError naming a missing external tool (ccx, gmsh) before a campaign starts.
void require_tools();

Plan plan_campaign(const CampaignOptions& options);

// Disk space the jobs still to run need [MB]: what they leave, plus the largest job's scratch
// times the jobs that run at once.
double disk_needed_mb(const Plan& plan, const JobCache& cache, const CampaignOptions& options);

// Runs the plan; returns the process exit code (0 ok, 1 gate failed, 3 a job failed).
int run_campaign(const CampaignOptions& options);

// Executes task `index` of a Slurm array written by the slurm executor (DIR/slurm/tasks.json).
int run_slurm_task(const std::filesystem::path& tasks_file, int index);

}  // namespace gearval::campaign
