// The JSON that winglbm writes (`winglbm check --json`, summary.json): values formatted one
// way, objects and arrays laid out one way. An object or array written `block` puts each
// member on a line of its own, indented two spaces per level; `inline` keeps it on one line.
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace winglbm::json {

// A string with '"', '\' and control characters escaped (\u00XX), in quotes: a JSON string
// and a TOML basic string alike (io/config.cpp's to_toml writes its strings so).
std::string quote(const std::string& v);
// A double to 17 significant digits (it reads back the same), `null` if not finite.
std::string number(double v);
template <class Int,
          std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>, int> = 0>
std::string number(Int v) {
  return std::to_string(v);
}
inline std::string boolean(bool v) { return v ? "true" : "false"; }

// [a, b, c] of values already formatted.
std::string inline_array(const std::vector<std::string>& items);
template <class Range>
std::string numbers(const Range& values) {
  std::vector<std::string> items;
  for (const auto& v : values) items.push_back(number(v));
  return inline_array(items);
}
// [ then one item a line at `depth` + 1, then ] at `depth`; [] when empty.
std::string block_array(const std::vector<std::string>& items, int depth);

// An object's members in the order they are added, values already formatted.
class Object {
 public:
  Object& add(const std::string& key, std::string value) {
    members_.emplace_back(key, std::move(value));
    return *this;
  }
  std::string inline_text() const;          // {"a": 1, "b": 2}
  std::string block_text(int depth) const;  // {, a member a line at depth + 1, } at depth

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

}  // namespace winglbm::json
