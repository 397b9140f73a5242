// gearval cache du | gc | verify DIR: a campaign directory's size, garbage and integrity.
#include <fmt/format.h>

#include <iostream>

#include "harness/cache_admin.h"
#include "harness/commands.h"

namespace gearval::cli {

namespace {
std::string mb(std::uintmax_t bytes) { return fmt::format("{:.1f}", static_cast<double>(bytes) / (1024.0 * 1024.0)); }
}  // namespace

void add_cache_commands(CLI::App& app) {
  auto* cache = app.add_subcommand("cache", "a campaign directory's disk use, garbage and integrity");
  cache->require_subcommand(1);
  static std::string dir;
  static bool dry_run = false;

  auto* du = cache->add_subcommand("du", "size of a campaign directory by case and kind of job");
  du->add_option("DIR", dir, "campaign directory (the --out of gearval campaign)")->required();
  du->callback([] {
    const auto rows = campaign::disk_usage(dir);
    std::uintmax_t total = 0;
    std::cout << fmt::format("{:<24} {:<30} {:>7} {:>7} {:>10}\n", "case", "what", "items", "files", "MB");
    for (const auto& r : rows) {
      std::cout << fmt::format("{:<24} {:<30} {:>7} {:>7} {:>10}\n", r.case_name.empty() ? "-" : r.case_name, r.what,
                               r.items, r.files, mb(r.bytes));
      total += r.bytes;
    }
    std::cout << fmt::format("{:<24} {:<30} {:>7} {:>7} {:>10}\n", "total", "", "", "", mb(total));
  });

  auto* gc = cache->add_subcommand("gc", "remove what no case's current jobs refer to (DIR/cases/<case>.jobs.json)");
  gc->add_option("DIR", dir, "campaign directory")->required();
  gc->add_flag("--dry-run", dry_run, "list what would be removed, remove nothing");
  gc->callback([] {
    const auto c = campaign::collect_garbage(dir, dry_run);
    for (const auto& p : c.removed) std::cout << (dry_run ? "would remove " : "removed ") << p << "\n";
    std::cout << fmt::format("{} {} item(s), {} MB\n", dry_run ? "would free" : "freed", c.removed.size(), mb(c.bytes));
  });

  auto* verify = cache->add_subcommand("verify", "checksum every cache entry and body image; exit 1 if any is corrupt");
  verify->add_option("DIR", dir, "campaign directory")->required();
  verify->callback([] {
    const auto v = campaign::verify_cache(dir);
    for (const auto& c : v.corrupt) std::cout << "corrupt: " << c << "\n";
    std::cout << fmt::format("verified {} cache entries and {} body images: {}\n", v.entries, v.images,
                             v.corrupt.empty() ? std::string("all intact")
                                               : fmt::format("{} corrupt (the next campaign run recomputes them)",
                                                             v.corrupt.size()));
    if (!v.corrupt.empty()) throw CommandExit{1};
  });
}

}  // namespace gearval::cli
