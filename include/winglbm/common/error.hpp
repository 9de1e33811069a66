// The error every layer throws for an input the solver cannot run (a bad key, an impossible
// rank split): its message names the key (`section.key`), the offending value and what is
// allowed, so that a user can fix the file without reading the code.
#pragma once

#include <stdexcept>

namespace winglbm {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace winglbm
