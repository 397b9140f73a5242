#include "util/work_files.h"

#include <algorithm>
#include <array>

namespace gearval {

namespace fs = std::filesystem;

bool bulk_intermediate(const fs::path& file, bool decks) {
  static const std::array<const char*, 6> bulk = {".sti", ".mas", ".dof", ".frd", ".12d", ".eig"};
  const std::string ext = file.extension().string();
  if (std::find(bulk.begin(), bulk.end(), ext) != bulk.end()) return true;
  if (file.filename() == "spooles.out") return true;
  return decks && ext == ".inp";
}

Removed remove_bulk_intermediates(const fs::path& dir, bool decks) {
  Removed r;
  std::vector<fs::path> doomed;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file() && bulk_intermediate(it->path(), decks)) doomed.push_back(it->path());
  for (const auto& f : doomed) {
    r.bytes += fs::file_size(f, ec);
    if (fs::remove(f, ec)) r.files.push_back(fs::relative(f, dir).generic_string());
  }
  std::sort(r.files.begin(), r.files.end());
  return r;
}

}  // namespace gearval
