// Reading JSON (RFC 8259): the small files winglbm reads back, such as `winglbm bench
// --calibrate`'s rates. Strict: anything that is not JSON is refused with its line and column.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace winglbm::json {

class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Value {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Value> items;       // an array's
  std::vector<std::string> keys;  // an object's, in file order, beside their values
  std::vector<Value> values;

  // An object's member, nullptr when absent (or not an object).
  const Value* find(const std::string& key) const;
};

// Throws ParseError ("line L, column C: what was expected") for text that is not one JSON value.
Value parse(const std::string& text);

}  // namespace winglbm::json
