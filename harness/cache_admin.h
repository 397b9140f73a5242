// The campaign directory's housekeeping: what it holds, what no case refers to any more, and
// whether what it holds is intact (gearval cache du | gc | verify).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gearval::campaign {

struct UsageRow {
  std::string case_name;  // "" for what belongs to no case (in-progress jobs, unreferenced images)
  std::string what;       // job kind of cache entries, or "body images", "body build logs", "failed jobs", ...
  std::size_t items = 0, files = 0;
  std::uintmax_t bytes = 0;
};

// Size of everything under a campaign directory, by case and kind, in a fixed order.
std::vector<UsageRow> disk_usage(const std::filesystem::path& dir);

struct Collected {
  std::vector<std::string> removed;  // paths relative to the campaign directory, sorted
  std::uintmax_t bytes = 0;
};

// Removes the cache entries, failure records, kept files, logs and body images that no case's
// current jobs (DIR/cases/<case>.jobs.json, written by each campaign run) refer to, and the work
// directories of job processes that no longer run. With dry_run: only lists them. Refuses
// (InputError) while a campaign holds the directory's lock.
Collected collect_garbage(const std::filesystem::path& dir, bool dry_run);

struct Verified {
  std::size_t entries = 0, images = 0;
  std::vector<std::string> corrupt;  // "path: what is wrong"
};

// Checksums every cache entry against its manifest and every body image against its trailer.
// Reads only: the next campaign recomputes what is corrupt.
Verified verify_cache(const std::filesystem::path& dir);

}  // namespace gearval::campaign
