// What of a solver's work directory is worth keeping once the job has succeeded.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gearval {

// Bulk intermediates: ccx's matrices (.sti, .mas, .dof), result fields (.frd), scratch (.12d,
// .eig, spooles.out), and with `decks` also its input decks (.inp). Kept: logs, .sta/.cvg/.dat,
// results, resolved inputs.
bool bulk_intermediate(const std::filesystem::path& file, bool decks);

struct Removed {
  std::vector<std::string> files;  // relative to the directory, sorted
  std::uintmax_t bytes = 0;
};

// Deletes the bulk intermediates under `dir` (recursively).
Removed remove_bulk_intermediates(const std::filesystem::path& dir, bool decks);

}  // namespace gearval
