#include "sinter/coupling/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace sinter::coupling {
namespace {
std::string read_all(int fd) {
  std::string s;
  char buf[512];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
}
}  // namespace

OutputLock::OutputLock(const std::filesystem::path& dir, const std::string& command) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / ".sinter.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot create the lock file: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_all(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw DirectoryBusy(dir.string() + " is in use by another run (" + (holder.empty() ? "its lock file is empty" : holder) +
                          "): wait for it to end, or give another --out");
    throw std::runtime_error(path.string() + ": cannot lock: " + std::strerror(err));
  }
  // The file names its last holder until that holder ends normally (the destructor empties it): a holder
  // named here that no longer holds the lock was killed.
  stale_ = read_all(fd_);
  // Temporaries of a killed run (write_atomic's ".NAME.tmp.PID"): no live run writes here now, so they go.
  for (const auto& sub : {dir, dir / "snapshots", dir / "checkpoint.segments"}) {
    std::error_code ec;
    if (!std::filesystem::is_directory(sub, ec)) continue;
    for (const auto& e : std::filesystem::directory_iterator(sub, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos && e.is_regular_file(ec)) {
        std::filesystem::remove(e.path(), ec);
        if (!ec) ++removed_;
      }
    }
  }
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char when[64] = {0};
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string me = "pid " + std::to_string(::getpid()) + " on " + host + ", started " + when + ": " + command + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    throw std::runtime_error(path.string() + ": cannot write the lock file: " + std::strerror(errno));
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  const int rc = ::ftruncate(fd_, 0);  // a normal end leaves no holder named (the lock goes either way)
  (void)rc;
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace sinter::coupling
