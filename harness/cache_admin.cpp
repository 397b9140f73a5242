#include "harness/cache_admin.h"

#include <fmt/format.h>
#include <signal.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "fem/body_store.h"
#include "harness/job_cache.h"
#include "util/atomic_file.h"
#include "util/csv.h"
#include "util/error.h"
#include "util/file_lock.h"

namespace gearval::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void require_campaign_dir(const fs::path& dir) {
  if (!fs::is_directory(dir / "cache"))
    throw InputError(fmt::format("{}: not a campaign directory (no cache/ in it): pass the --out of a campaign",
                                 dir.string()));
}

std::pair<std::size_t, std::uintmax_t> tree_size(const fs::path& p) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return {1, fs::file_size(p, ec)};
  std::size_t files = 0;
  std::uintmax_t bytes = 0;
  for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) ++files, bytes += it->file_size(ec);
  return {files, bytes};
}

json read_json(const fs::path& f) {
  try {
    return json::parse(read_file(f));
  } catch (const std::exception&) {
    return json();
  }
}

// Case and kind of a cache entry, from its manifest ("" if it predates those fields).
std::pair<std::string, std::string> entry_owner(const fs::path& entry) {
  const json m = read_json(entry / "manifest.json");
  if (!m.is_object()) return {"", "unreadable entry"};
  return {m.value("case", std::string()), m.value("kind", std::string("entry"))};
}

// Store image keys -> case, from the bodies.csv of the body entries in the cache.
std::map<std::string, std::string> image_owners(const fs::path& dir) {
  std::map<std::string, std::string> owner;
  for (const auto& e : fs::directory_iterator(dir / "cache")) {
    const fs::path csv = e.path() / "bodies.csv";
    if (!e.is_directory() || !fs::exists(csv)) continue;
    try {
      const CsvData d = parse_csv(read_file(csv), csv.string());
      for (std::size_t r = 0; r < d.rows.size(); ++r) owner[d.rows[r][d.column("key")]] = entry_owner(e.path()).first;
    } catch (const std::exception&) {
    }
  }
  return owner;
}

std::vector<fs::path> sorted_children(const fs::path& d) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(d, ec)) return out;
  for (const auto& e : fs::directory_iterator(d, ec)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// A job work directory DIR/work/<key>.<pid>.<n> whose process is gone.
bool abandoned(const fs::path& work) {
  const std::string name = work.filename().string();
  const auto a = name.find('.'), b = name.find('.', a + 1);
  if (a == std::string::npos || b == std::string::npos) return true;
  try {
    const int pid = std::stoi(name.substr(a + 1, b - a - 1));
    return ::kill(pid, 0) != 0 && errno == ESRCH;
  } catch (const std::exception&) {
    return true;
  }
}

}  // namespace

std::vector<UsageRow> disk_usage(const fs::path& dir) {
  require_campaign_dir(dir);
  std::map<std::pair<std::string, std::string>, UsageRow> rows;
  auto add = [&](const std::string& c, const std::string& what, const fs::path& p) {
    UsageRow& r = rows[{c, what}];
    r.case_name = c, r.what = what;
    const auto [files, bytes] = tree_size(p);
    ++r.items, r.files += files, r.bytes += bytes;
  };
  const auto owners = image_owners(dir);
  for (const auto& p : sorted_children(dir / "cache")) {
    if (fs::is_directory(p)) {
      const auto [c, kind] = entry_owner(p);
      add(c, kind, p);
    } else {
      add("", "failure records", p);
    }
  }
  for (const auto& p : sorted_children(dir / "bodies")) {
    const std::string stem = p.stem().string();
    if (p.extension() == ".bin") add(owners.count(stem) ? owners.at(stem) : "", "body images", p);
  }
  for (const auto& p : sorted_children(dir / "bodies" / "work")) {
    std::string c;
    for (const auto& [key, owner] : owners)
      if (key.compare(0, 16, p.filename().string()) == 0) c = owner;
    add(c, "body build logs", p);
  }
  for (const auto& p : sorted_children(dir / "failed")) add("", "failed jobs' files", p);
  for (const auto& p : sorted_children(dir / "logs")) add("", "failed jobs' logs", p);
  for (const auto& p : sorted_children(dir / "work")) add("", "jobs in progress or abandoned", p);
  std::vector<UsageRow> out;
  for (auto& [k, r] : rows) out.push_back(r);
  return out;
}

Collected collect_garbage(const fs::path& dir, bool dry_run) {
  require_campaign_dir(dir);
  const FileLock lock(dir / "campaign.lock", FileLock::Mode::try_once);  // not while a campaign runs there
  if (!lock.held())
    throw InputError(fmt::format("{}: a campaign is running on this directory: run gc when it has finished",
                                 dir.string()));
  std::set<std::string> keys;
  for (const auto& p : sorted_children(dir / "cases")) {
    if (p.filename().string().size() < 10 || p.string().substr(p.string().size() - 10) != ".jobs.json") continue;
    const json j = read_json(p);
    if (!j.is_object() || !j.contains("jobs"))
      throw InputError(fmt::format("{}: unreadable job record: rerun its campaign, or delete it to forget the case",
                                   p.string()));
    for (const auto& job : j.at("jobs")) keys.insert(job.at("key").get<std::string>());
  }
  std::set<std::string> referenced_images;  // the store images of the referenced body entries
  for (const auto& k : keys) {
    const fs::path csv = dir / "cache" / k / "bodies.csv";
    if (!fs::exists(csv)) continue;
    try {
      const CsvData d = parse_csv(read_file(csv), csv.string());
      for (std::size_t r = 0; r < d.rows.size(); ++r) referenced_images.insert(d.rows[r][d.column("key")]);
    } catch (const std::exception&) {
    }
  }
  Collected out;
  auto drop = [&](const fs::path& p) {
    out.bytes += tree_size(p).second;
    out.removed.push_back(fs::relative(p, dir).generic_string());
    if (!dry_run) fs::remove_all(p);
  };
  auto key_of = [](const fs::path& p) {
    std::string n = p.filename().string();
    const auto dot = n.find('.');
    return dot == std::string::npos ? n : n.substr(0, dot);
  };
  for (const auto& p : sorted_children(dir / "cache"))
    if (!keys.count(key_of(p))) drop(p);
  for (const char* sub : {"failed", "logs"})
    for (const auto& p : sorted_children(dir / sub))
      if (!keys.count(key_of(p))) drop(p);
  for (const auto& p : sorted_children(dir / "bodies")) {
    if (!fs::is_regular_file(p) || referenced_images.count(p.stem().string())) continue;
    drop(p);
  }
  for (const auto& p : sorted_children(dir / "bodies" / "work")) {
    bool used = false;
    for (const auto& k : referenced_images) used = used || k.compare(0, 16, p.filename().string()) == 0;
    if (!used) drop(p);
  }
  for (const auto& p : sorted_children(dir / "work"))
    if (abandoned(p)) drop(p);
  std::sort(out.removed.begin(), out.removed.end());
  return out;
}

Verified verify_cache(const fs::path& dir) {
  require_campaign_dir(dir);
  Verified v;
  for (const auto& p : sorted_children(dir / "cache")) {
    if (!fs::is_directory(p)) continue;
    ++v.entries;
    const std::string why = JobCache::problem(p, p.filename().string());
    if (!why.empty()) {
      const json m = read_json(p / "manifest.json");
      const std::string label = m.is_object() ? m.value("label", std::string()) : std::string();
      v.corrupt.push_back(fmt::format("{}{}: {}", fs::relative(p, dir).generic_string(),
                                      label.empty() ? "" : " (" + label + ")", why));
    }
  }
  for (const auto& p : sorted_children(dir / "bodies")) {
    if (p.extension() != ".bin") continue;
    ++v.images;
    const std::string why = fem::body_image_problem(p);
    if (!why.empty()) v.corrupt.push_back(fmt::format("{}: {}", fs::relative(p, dir).generic_string(), why));
  }
  return v;
}

}  // namespace gearval::campaign
