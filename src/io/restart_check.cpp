#include "winglbm/io/restart_check.hpp"

#include <map>
#include <sstream>

namespace winglbm {

namespace {

// "section.key" -> value text, from to_toml's one-key-per-line output.
std::map<std::string, std::string> flatten(const Config& c) {
  std::map<std::string, std::string> keys;
  std::istringstream in(to_toml(c));
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) keys[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return keys;
}

bool may_change(const std::string& key) {
  return key.rfind("output.", 0) == 0 || key.rfind("parallel.", 0) == 0 || key == "time.periods" ||
         key == "case.name" || key == "lattice.streaming";
}

}  // namespace

void check_restart_compatible(const Config& checkpoint, const Config& now) {
  const auto before = flatten(checkpoint), after = flatten(now);
  for (const auto& [key, value] : before) {
    if (may_change(key)) continue;
    const auto it = after.find(key);
    if (it != after.end() && it->second == value) continue;
    throw ConfigError(key + " = " + (it == after.end() ? "(missing)" : it->second) +
                      " differs from the checkpoint's " + value +
                      ": a restart may change only output.*, time.periods, parallel.ranks "
                      "case.name and lattice.streaming; start a new run for other physics");
  }
}

}  // namespace winglbm
