// An advisory lock on a file (flock), held for the object's lifetime: one builder per body-store
// entry, one campaign per output directory.
#pragma once
#include <filesystem>

namespace gearval {

class FileLock {
 public:
  enum class Mode { wait, try_once };
  // Creates the lock file if needed. Mode::wait blocks until the lock is free; Mode::try_once
  // returns at once, and held() says whether it was taken. ToolError on an I/O failure.
  explicit FileLock(const std::filesystem::path& path, Mode mode = Mode::wait);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace gearval
