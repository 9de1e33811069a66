#include "winglbm/io/run_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "winglbm/io/config.hpp"

namespace winglbm {

namespace fs = std::filesystem;

namespace {

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

// Creates the file only if it does not exist (O_EXCL: two runs starting together cannot both
// succeed).
bool create_exclusive(const fs::path& file, const std::string& text) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return false;
  const ssize_t written = ::write(fd, text.data(), text.size());
  ::close(fd);
  return written == ssize_t(text.size());
}

std::string describe(const RunLockHolder& h) {
  return "process " + std::to_string(h.pid) + " on host " + h.host + " (started " + h.started + ")";
}

}  // namespace

std::string RunLock::this_host() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

bool RunLock::process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

bool RunLock::read(const fs::path& file, RunLockHolder& holder) {
  std::ifstream in(file);
  if (!in) return false;
  std::string line;
  bool have_pid = false;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "host") holder.host = value;
    if (key == "started") holder.started = value;
    if (key == "pid") {
      try {
        holder.pid = std::stol(value);
        have_pid = true;
      } catch (const std::exception&) {
        return false;
      }
    }
  }
  return have_pid && !holder.host.empty();
}

RunLock::RunLock(const fs::path& dir, std::string& note) : file_(path_in(dir)) {
  note.clear();
  std::ostringstream text;
  text << "host=" << this_host() << "\npid=" << ::getpid() << "\nstarted=" << now_iso() << "\n";
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (create_exclusive(file_, text.str())) return;
    RunLockHolder h;
    if (!read(file_, h)) {
      note = "replaced an unreadable " + file_.string();
    } else if (h.host == this_host() && process_alive(h.pid)) {
      file_.clear();  // not ours: the destructor must leave it
      throw ConfigError("output.dir " + dir.string() + " is in use by " + describe(h) +
                        "; choose another output.dir (or --out), or stop that run first");
    } else if (h.host == this_host()) {
      note = "took over the stale " + file_.string() + " of " + describe(h) +
             ", which no longer runs (crashed or killed?)";
    } else {
      note = file_.string() + " names " + describe(h) +
             ", which cannot be checked from here; going on as if it had ended";
    }
    std::error_code ec;
    fs::remove(file_, ec);
  }
  file_.clear();
  throw ConfigError("cannot create " + path_in(dir).string() + ": " + std::strerror(errno));
}

RunLock::~RunLock() {
  if (file_.empty()) return;
  RunLockHolder h;
  if (read(file_, h) && h.pid == long(::getpid()) && h.host == this_host()) {
    std::error_code ec;
    fs::remove(file_, ec);
  }
}

}  // namespace winglbm
