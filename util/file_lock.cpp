#include "util/file_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "util/error.h"

namespace gearval {

FileLock::FileLock(const std::filesystem::path& path, Mode mode)
    : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
  if (fd_ < 0) throw ToolError(fmt::format("cannot open the lock file {}: {}", path.string(), std::strerror(errno)));
  const int op = mode == Mode::wait ? LOCK_EX : LOCK_EX | LOCK_NB;
  while (::flock(fd_, op) != 0) {
    if (errno == EINTR) continue;
    if (errno == EWOULDBLOCK && mode == Mode::try_once) return;
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw ToolError(fmt::format("cannot lock {}: {}", path.string(), std::strerror(e)));
  }
  held_ = true;
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  if (held_) ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace gearval
