#pragma once
// One run per output directory: a lock on DIR/.sinter.lock (flock), held for the run's life and released by the
// operating system however the process ends, so a lock left by a killed run is never in the way. The file
// holds the holder's process id, host and command, for the message a second run gets.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace sinter::coupling {

// Another process holds the directory's lock (the application's exit status 2).
class DirectoryBusy : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

class OutputLock {
public:
  // Creates DIR if needed, takes its lock (recording `command`) and removes the temporaries a killed run left.
  // Throws DirectoryBusy naming the holder,
  // std::runtime_error when the lock file cannot be made.
  OutputLock(const std::filesystem::path& dir, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  // What the lock file said when it was taken over from a process that no longer held it (a killed run);
  // empty when the file was new or had been released normally.
  const std::string& stale_holder() const { return stale_; }
  // Temporaries a killed run left (".NAME.tmp.PID" in DIR and DIR/snapshots), removed once the lock was taken.
  int removed_temporaries() const { return removed_; }

private:
  int fd_ = -1;
  std::string stale_;
  int removed_ = 0;
};

}  // namespace sinter::coupling
