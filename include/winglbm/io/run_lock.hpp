// The output folder's lock, run.lock: which process writes there (host, pid, start time), so
// that a second `winglbm run` on the same folder, by mistake, stops before it overwrites the
// first one's force history and checkpoints, and so that `jobs/sweep.py status` can tell a
// running point from an interrupted one.
//
// A lock whose process no longer exists on this host (the run crashed or was killed with
// SIGKILL) is stale and taken over, with a message. A lock from another host cannot be
// checked from here: the run says so and goes on (a requeued cluster job may start on another
// node after its first node failed; refusing would stop the resubmission loop).
#pragma once

#include <filesystem>
#include <string>

namespace winglbm {

struct RunLockHolder {
  std::string host;
  long pid = 0;
  std::string started;  // ISO 8601, UTC
};

class RunLock {
 public:
  // Takes dir/run.lock (dir must exist). Throws ConfigError naming the holder when a live
  // process of this host holds it. `note` receives what the caller should print (a stale
  // lock taken over, another host's lock), or stays empty.
  RunLock(const std::filesystem::path& dir, std::string& note);
  ~RunLock();  // removes the lock if it is still this process's
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  static std::filesystem::path path_in(const std::filesystem::path& dir) {
    return dir / "run.lock";
  }
  // The holder written in a lock file; false if it is missing or unreadable.
  static bool read(const std::filesystem::path& file, RunLockHolder& holder);
  static std::string this_host();
  // Whether process `pid` exists on this host.
  static bool process_alive(long pid);

 private:
  std::filesystem::path file_;
};

}  // namespace winglbm
