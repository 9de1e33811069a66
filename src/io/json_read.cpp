#include "winglbm/io/json_read.hpp"

#include <cmath>
#include <cstdlib>

namespace winglbm::json {

namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  Value document() {
    Value v = value(0);
    space();
    if (at_ < s_.size()) fail("text after the end of the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    int line = 1, column = 1;
    for (std::size_t k = 0; k < at_ && k < s_.size(); ++k) {
      if (s_[k] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw ParseError("line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                     what);
  }
  void space() {
    while (at_ < s_.size() &&
           (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n' || s_[at_] == '\r'))
      ++at_;
  }
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void expect(char c) {
    space();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++at_;
  }
  // The comma-separated elements of an object or array, after its opening bracket (at_) up to
  // and including `close`; `element()` reads one.
  template <class Element>
  void elements(char close, Element&& element) {
    ++at_;
    space();
    if (peek() == close) {
      ++at_;
      return;
    }
    for (;;) {
      element();
      space();
      if (peek() != ',') break;
      ++at_;
    }
    expect(close);
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(at_, w.size(), w) != 0) return false;
    at_ += w.size();
    return true;
  }

  Value value(int depth) {
    if (depth > 64) fail("nested too deep");
    space();
    Value v;
    const char c = peek();
    if (c == '{') {
      v.kind = Value::Kind::object;
      elements('}', [&] {
        space();
        if (peek() != '"') fail("expected a member name in quotes");
        v.keys.push_back(string());
        expect(':');
        v.values.push_back(value(depth + 1));
      });
      return v;
    }
    if (c == '[') {
      v.kind = Value::Kind::array;
      elements(']', [&] { v.items.push_back(value(depth + 1)); });
      return v;
    }
    if (c == '"') {
      v.kind = Value::Kind::string;
      v.string = string();
      return v;
    }
    if (literal("true") || literal("false")) {
      v.kind = Value::Kind::boolean;
      v.boolean = s_[at_ - 1] == 'e' && s_.compare(at_ - 4, 4, "true") == 0;
      return v;
    }
    if (literal("null")) return v;
    if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind = Value::Kind::number;
      v.number = number();
      return v;
    }
    fail(c ? "expected a JSON value" : "unexpected end of the text");
  }

  // JSON's number grammar, checked before strtod reads it (strtod also takes hex, inf, nan).
  double number() {
    const std::size_t start = at_;
    auto digits = [&] {
      const std::size_t from = at_;
      while (peek() >= '0' && peek() <= '9') ++at_;
      return at_ > from;
    };
    if (peek() == '-') ++at_;
    if (peek() == '0')
      ++at_;
    else if (!digits())
      fail("expected a digit");
    if (peek() == '.') {
      ++at_;
      if (!digits()) fail("expected a digit after '.'");
    }
    if (peek() == 'e' || peek() == 'E') {
      ++at_;
      if (peek() == '+' || peek() == '-') ++at_;
      if (!digits()) fail("expected an exponent");
    }
    const double v = std::strtod(s_.substr(start, at_ - start).c_str(), nullptr);
    if (!std::isfinite(v)) fail("number out of range");
    return v;
  }

  std::string string() {
    ++at_;  // the opening quote
    std::string out;
    for (;;) {
      if (at_ >= s_.size()) fail("unterminated string");
      const char c = s_[at_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      const char e = peek();
      ++at_;
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u':
          out += utf8(hex4());
          break;
        default:
          --at_;
          fail("unknown escape in a string");
      }
    }
  }
  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k, ++at_) {
      const char h = peek();
      v <<= 4;
      if (h >= '0' && h <= '9')
        v |= unsigned(h - '0');
      else if (h >= 'a' && h <= 'f')
        v |= unsigned(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        v |= unsigned(h - 'A' + 10);
      else
        fail("expected four hex digits after \\u");
    }
    return v;
  }
  // One \u escape as UTF-8 (a surrogate pair's halves are kept as they are: winglbm writes
  // only \u00XX).
  static std::string utf8(unsigned c) {
    std::string out;
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xc0 | (c >> 6));
      out += char(0x80 | (c & 0x3f));
    } else {
      out += char(0xe0 | (c >> 12));
      out += char(0x80 | ((c >> 6) & 0x3f));
      out += char(0x80 | (c & 0x3f));
    }
    return out;
  }

  const std::string& s_;
  std::size_t at_ = 0;
};

}  // namespace

const Value* Value::find(const std::string& key) const {
  for (std::size_t k = 0; k < keys.size(); ++k)
    if (keys[k] == key) return &values[k];
  return nullptr;
}

Value parse(const std::string& text) { return Parser(text).document(); }

}  // namespace winglbm::json
