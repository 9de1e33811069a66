// io/run_lock: the output folder's lock. The reference is the behaviour run_lock.hpp promises:
// a fresh lock names this process and is removed with it; a live holder on this host (here
// the test's parent process, which exists while the test runs) is refused with its pid in the
// message; an ended holder (a child that has exited and been reaped) is taken over; another
// host's lock is taken over with a note.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "winglbm/io/config.hpp"
#include "winglbm/io/run_lock.hpp"

using namespace winglbm;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("winglbm_run_lock_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_lock(const fs::path& dir, const std::string& host, long pid) {
  std::ofstream(RunLock::path_in(dir))
      << "host=" << host << "\npid=" << pid << "\nstarted=2026-12-15T00:00:00Z\n";
}

long ended_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return long(child);
}

}  // namespace

TEST(RunLock, NamesThisProcessAndIsRemovedWithIt) {
  const fs::path dir = fresh_dir("own");
  {
    std::string note;
    RunLock lock(dir, note);
    EXPECT_TRUE(note.empty());
    RunLockHolder h;
    ASSERT_TRUE(RunLock::read(RunLock::path_in(dir), h));
    EXPECT_EQ(h.pid, long(getpid()));
    EXPECT_EQ(h.host, RunLock::this_host());
    EXPECT_FALSE(h.started.empty());
  }
  EXPECT_FALSE(fs::exists(RunLock::path_in(dir)));
  fs::remove_all(dir);
}

TEST(RunLock, RefusesALiveHolderOnThisHost) {
  const fs::path dir = fresh_dir("live");
  write_lock(dir, RunLock::this_host(), long(getppid()));
  std::string note;
  try {
    RunLock lock(dir, note);
    FAIL() << "a lock held by a live process was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by process " + std::to_string(getppid())),
              std::string::npos)
        << e.what();
  }
  // The refused run leaves the holder's lock alone.
  RunLockHolder h;
  ASSERT_TRUE(RunLock::read(RunLock::path_in(dir), h));
  EXPECT_EQ(h.pid, long(getppid()));
  fs::remove_all(dir);
}

TEST(RunLock, TakesOverAStaleOrForeignLockWithANote) {
  for (const bool foreign : {false, true}) {
    const fs::path dir = fresh_dir(foreign ? "foreign" : "stale");
    const long pid = ended_pid();
    EXPECT_FALSE(RunLock::process_alive(pid));
    write_lock(dir, foreign ? "some-other-node" : RunLock::this_host(), foreign ? 1 : pid);
    std::string note;
    {
      RunLock lock(dir, note);
      EXPECT_NE(note.find(foreign ? "cannot be checked" : "stale"), std::string::npos) << note;
      RunLockHolder h;
      ASSERT_TRUE(RunLock::read(RunLock::path_in(dir), h));
      EXPECT_EQ(h.pid, long(getpid()));
    }
    EXPECT_FALSE(fs::exists(RunLock::path_in(dir)));
    fs::remove_all(dir);
  }
}
