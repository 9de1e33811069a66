#include "winglbm/io/json.hpp"

#include <cmath>
#include <sstream>

namespace winglbm::json {

namespace {

std::string indent(int depth) { return std::string(2 * std::size_t(depth), ' '); }

}  // namespace

std::string quote(const std::string& v) {
  std::string out = "\"";
  for (const char ch : v) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {  // TOML basic strings forbid raw control characters
      const char* hex = "0123456789ABCDEF";
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string inline_array(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? ", " : "") + items[k];
  return out + "]";
}

std::string block_array(const std::vector<std::string>& items, int depth) {
  if (items.empty()) return "[]";
  std::string out = "[";
  for (std::size_t k = 0; k < items.size(); ++k)
    out += (k ? ",\n" : "\n") + indent(depth + 1) + items[k];
  return out + "\n" + indent(depth) + "]";
}

std::string Object::inline_text() const {
  std::string out = "{";
  for (std::size_t k = 0; k < members_.size(); ++k)
    out += (k ? ", " : "") + quote(members_[k].first) + ": " + members_[k].second;
  return out + "}";
}

std::string Object::block_text(int depth) const {
  std::string out = "{";
  for (std::size_t k = 0; k < members_.size(); ++k)
    out += (k ? ",\n" : "\n") + indent(depth + 1) + quote(members_[k].first) + ": " +
           members_[k].second;
  return out + "\n" + indent(depth) + "}";
}

}  // namespace winglbm::json
