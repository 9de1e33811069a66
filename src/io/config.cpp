// Reading, checking and writing the input file (DESIGN.md section 5). One table, the schema,
// lists every section and key with how it is read and how it is written, so the reader, the
// "known keys" of the messages and to_toml cannot drift apart.
#include "winglbm/io/config.hpp"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <toml.hpp>
#include <utility>
#include <vector>

#include "winglbm/io/json.hpp"

namespace winglbm {
namespace {

// std::map tables: keys come out sorted, so messages are the same on every rank and every run.
using Value = toml::basic_value<toml::discard_comments, std::map, std::vector>;
using Table = Value::table_type;

// ---- enum words ---------------------------------------------------------------------------

template <class E>
struct Word {
  const char* word;
  E value;
};

constexpr Word<Model> kModels[] = {{"revolving", Model::revolving},
                                   {"flapping", Model::flapping},
                                   {"translating", Model::translating},
                                   {"sphere", Model::sphere},
                                   {"none", Model::none}};
constexpr Word<BoundaryKind> kBoundaries[] = {{"periodic", BoundaryKind::periodic},
                                              {"wall", BoundaryKind::wall}};
constexpr Word<Precision> kPrecisions[] = {{"double", Precision::double_},
                                           {"float", Precision::float_}};
constexpr Word<CollisionKind> kCollisions[] = {{"bgk", CollisionKind::bgk},
                                               {"trt", CollisionKind::trt},
                                               {"mrt", CollisionKind::mrt},
                                               {"bgk_bulk", CollisionKind::bgk_bulk}};
constexpr Word<Streaming> kStreamings[] = {{"two_array", Streaming::two_array},
                                           {"aa", Streaming::aa}};
constexpr Word<InitialFlow> kInitialFlows[] = {{"rest", InitialFlow::rest},
                                               {"taylor_green", InitialFlow::taylor_green}};

template <class E, std::size_t N>
const char* word_of(const Word<E> (&words)[N], E value) {
  for (const auto& w : words) {
    if (w.value == value) return w.word;
  }
  return "?";
}

template <class E, std::size_t N>
std::string word_list(const Word<E> (&words)[N]) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + std::string(w.word);
  return out;
}

// ---- formatting ---------------------------------------------------------------------------

// The shortest decimal that reads back to the same double; toml_float adds ".0" where TOML
// would otherwise read an integer. The classic locale keeps '.' whatever the user's locale.
std::string format_double(double x, bool toml_float) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  const auto print = [x](int digits) {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out.precision(digits);
    out << x;
    return out.str();
  };
  std::string s;
  for (int digits = 1; digits <= std::numeric_limits<double>::max_digits10; ++digits) {
    s = print(digits);
    std::istringstream in(s);
    in.imbue(std::locale::classic());
    double back = 0.0;
    if ((in >> back) && back == x) break;
  }
  // Few digits push %g into exponent form ("1e+02"); write 100 as 100 up to 1e16.
  const auto e = s.find('e');
  if (e != std::string::npos) {
    const int exponent = std::stoi(s.substr(e + 1));
    if (exponent >= 0 && exponent < 16) s = print(exponent + 1);
  }
  if (toml_float && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

using json::quote;

// A value as the user wrote it, for messages.
std::string show(const Value& v) {
  if (v.is_integer()) return std::to_string(v.as_integer());
  if (v.is_floating()) return format_double(v.as_floating(), true);
  if (v.is_string()) return quote(v.as_string().str);
  if (v.is_boolean()) return v.as_boolean() ? "true" : "false";
  if (v.is_array()) {
    std::string out = "[";
    for (const auto& e : v.as_array()) out += (out.size() > 1 ? ", " : "") + show(e);
    return out + "]";
  }
  if (v.is_table()) {
    std::string out = "{";
    for (const auto& kv : v.as_table()) {
      out += (out.size() > 1 ? ", " : " ") + kv.first + " = " + show(kv.second);
    }
    return out + " }";
  }
  return toml::format(v);  // dates and times
}

template <class T>
std::string join(const T& items, const char* sep) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : sep) + std::string(item);
  return out;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// ---- checking one value -------------------------------------------------------------------

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo, hi;
  bool lo_open, hi_open;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string describe() const {
    const std::string lo_s = format_double(lo, false), hi_s = format_double(hi, false);
    if (hi == kInf) return (lo_open ? "> " : ">= ") + lo_s;
    return std::string("in ") + (lo_open ? "(" : "[") + lo_s + ", " + hi_s + (hi_open ? ")" : "]");
  }
};

constexpr Range above(double lo) { return {lo, kInf, true, false}; }
constexpr Range at_least(double lo) { return {lo, kInf, false, false}; }
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range open(double lo, double hi) { return {lo, hi, true, true}; }
constexpr Range left_open(double lo, double hi) { return {lo, hi, true, false}; }

std::string integer_range(long long lo, long long hi) {
  if (hi == INT_MAX) return ">= " + std::to_string(lo);
  return "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// Collects every error of a file (so `winglbm check` can list them all) and remembers which
// keys failed, so that cross-key checks do not pile a second message onto a bad value.
class Checker {
 public:
  explicit Checker(std::string source) : source_(std::move(source)) {}

  // A --set override replaced section.key; its messages then name the override too.
  void set_by(const std::string& dotted, const std::string& override_text) {
    set_by_[dotted] = override_text;
  }

  // Prefix for messages about one key: the file, and the override that set it if one did.
  std::string origin(const std::string& dotted) const {
    const auto it = set_by_.find(dotted);
    if (it == set_by_.end()) return source_;
    return source_ + " (--set " + it->second + ")";
  }

  // The key and value that the checks below report on.
  void at(std::string dotted, const Value& value) {
    key_ = std::move(dotted);
    value_ = &value;
  }

  const std::string& source() const { return source_; }
  void error(const std::string& message) { errors_.push_back(message); }
  // "origin: section.key = value: what"
  void fail_value(const std::string& dotted, const std::string& shown, const std::string& what) {
    failed_.insert(dotted);
    error(origin(dotted) + ": " + dotted + " = " + shown + ": " + what);
  }
  void fail(const std::string& what) { fail_value(key_, show(*value_), what); }
  void fail_key(const std::string& dotted, const std::string& what) {
    failed_.insert(dotted);
    error(origin(dotted) + ": " + dotted + ": " + what);
  }
  bool ok(const std::string& dotted) const { return failed_.count(dotted) == 0; }
  const std::vector<std::string>& errors() const { return errors_; }

  // TOML integers are accepted where a float is expected: `Re = 100` means 100.0.
  void number(const Range& range, double& out) {
    if (!value_->is_floating() && !value_->is_integer()) {
      return fail("wrong type, expected a number");
    }
    const double x =
        value_->is_floating() ? value_->as_floating() : static_cast<double>(value_->as_integer());
    if (!std::isfinite(x) || !range.contains(x)) {
      return fail(std::string("must be a ") + (std::isfinite(x) ? "" : "finite ") + "number " +
                  range.describe());
    }
    out = x;
  }

  void integer(long long lo, long long hi, int& out) {
    if (!value_->is_integer()) return fail("wrong type, expected an integer");
    const long long x = value_->as_integer();
    if (x < lo || x > hi) {
      // Above INT_MAX the plain ">= lo" would read as nonsense.
      return fail("must be an integer " +
                  (x > hi ? "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"
                          : integer_range(lo, hi)));
    }
    out = static_cast<int>(x);
  }

  void boolean(bool& out) {
    if (!value_->is_boolean()) return fail("wrong type, expected a boolean (true or false)");
    out = value_->as_boolean();
  }

  void text(bool non_empty, std::string& out) {
    if (!value_->is_string()) return fail("wrong type, expected a string");
    if (non_empty && value_->as_string().str.empty()) return fail("must be a non-empty string");
    out = value_->as_string().str;
  }

  template <class E, std::size_t N>
  void word(const Word<E> (&words)[N], E& out) {
    if (!value_->is_string()) {
      return fail("wrong type, expected a string, one of " + word_list(words));
    }
    for (const auto& w : words) {
      if (value_->as_string().str == w.word) {
        out = w.value;
        return;
      }
    }
    fail("must be one of " + word_list(words));
  }

  void numbers3(std::array<double, 3>& out) {
    const char* expected = "an array of 3 numbers (x, y, z)";
    if (!value_->is_array()) return fail(std::string("wrong type, expected ") + expected);
    const auto& a = value_->as_array();
    if (a.size() != 3) return fail(std::string("must be ") + expected);
    std::array<double, 3> x{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!a[i].is_floating() && !a[i].is_integer()) {
        return fail(std::string("wrong type, expected ") + expected);
      }
      x[i] = a[i].is_floating() ? a[i].as_floating() : static_cast<double>(a[i].as_integer());
      if (!std::isfinite(x[i])) return fail("must be an array of 3 finite numbers (x, y, z)");
    }
    out = x;
  }

  void number_list(double lo, std::vector<double>& out) {
    const std::string expected = "an array of numbers >= " + format_double(lo, false);
    if (!value_->is_array()) return fail("wrong type, expected " + expected);
    std::vector<double> x;
    for (const auto& v : value_->as_array()) {
      if (!v.is_floating() && !v.is_integer()) return fail("wrong type, expected " + expected);
      x.push_back(v.is_floating() ? v.as_floating() : static_cast<double>(v.as_integer()));
      if (!std::isfinite(x.back()) || x.back() < lo) return fail("must be " + expected);
    }
    out = x;
  }

  void integers3(long long lo, const char* note, std::array<int, 3>& out) {
    const std::string expected = "an array of 3 integers " + integer_range(lo, INT_MAX) + note;
    if (!value_->is_array()) return fail("wrong type, expected " + expected);
    const auto& a = value_->as_array();
    if (a.size() != 3) return fail("must be " + expected);
    std::array<int, 3> x{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!a[i].is_integer()) return fail("wrong type, expected " + expected);
      const long long xi = a[i].as_integer();
      if (xi < lo || xi > INT_MAX) return fail("must be " + expected);
      x[i] = static_cast<int>(xi);
    }
    out = x;
  }

 private:
  std::string source_;
  std::map<std::string, std::string> set_by_;
  std::vector<std::string> errors_;
  std::set<std::string> failed_;
  std::string key_;
  const Value* value_ = nullptr;
};

// ---- writing one value --------------------------------------------------------------------

std::string toml_number(double x) { return format_double(x, true); }
std::string toml_integer(int x) { return std::to_string(x); }
std::string toml_bool(bool x) { return x ? "true" : "false"; }
std::string toml_numbers3(const std::array<double, 3>& x) {
  return "[" + toml_number(x[0]) + ", " + toml_number(x[1]) + ", " + toml_number(x[2]) + "]";
}
std::string toml_number_list(const std::vector<double>& x) {
  std::string s = "[";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + toml_number(x[i]);
  return s + "]";
}
std::string toml_integers3(const std::array<int, 3>& x) {
  return "[" + toml_integer(x[0]) + ", " + toml_integer(x[1]) + ", " + toml_integer(x[2]) + "]";
}

// ---- the schema ---------------------------------------------------------------------------

struct KeySpec {
  const char* name;
  bool takes_string;  // a --set value for it may be a bare word, even `2024` or `true`
  std::function<void(Checker&, Config&)> read;
  std::function<std::string(const Config&)> write;
};

// One key per kind of value: `at(config)` names the member it reads into and writes from, so
// reading and writing a key cannot disagree. `at` is a generic lambda
// `MEMBER(section.member)`, called on Config& and const Config&.
template <class At>
KeySpec number_key(const char* name, Range range, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.number(range, at(c)); },
          [=](const Config& c) { return toml_number(at(c)); }};
}
template <class At>
KeySpec integer_key(const char* name, long long lo, long long hi, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.integer(lo, hi, at(c)); },
          [=](const Config& c) { return toml_integer(at(c)); }};
}
template <class At>
KeySpec boolean_key(const char* name, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.boolean(at(c)); },
          [=](const Config& c) { return toml_bool(at(c)); }};
}
template <class At>
KeySpec numbers3_key(const char* name, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.numbers3(at(c)); },
          [=](const Config& c) { return toml_numbers3(at(c)); }};
}
template <class At>
KeySpec number_list_key(const char* name, double lo, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.number_list(lo, at(c)); },
          [=](const Config& c) { return toml_number_list(at(c)); }};
}
template <class At>
KeySpec integers3_key(const char* name, long long lo, const char* note, At at) {
  return {name, false, [=](Checker& k, Config& c) { k.integers3(lo, note, at(c)); },
          [=](const Config& c) { return toml_integers3(at(c)); }};
}
template <class At>
KeySpec text_key(const char* name, bool non_empty, At at) {
  return {name, true, [=](Checker& k, Config& c) { k.text(non_empty, at(c)); },
          [=](const Config& c) { return quote(at(c)); }};
}
template <class E, std::size_t N, class At>
KeySpec word_key(const char* name, const Word<E> (&words)[N], At at) {
  return {name, true, [=, &words](Checker& k, Config& c) { k.word(words, at(c)); },
          [=](const Config& c) { return quote(to_string(at(c))); }};
}

struct SectionSpec {
  const char* name;
  std::vector<KeySpec> keys;
};

// The member of Config that a key reads into and writes from.
#define MEMBER(path) \
  [](auto& c) -> auto& { return c.path; }

const std::vector<SectionSpec>& schema() {
  static const std::vector<SectionSpec> sections = {
      {"case",
       {text_key("name", false, MEMBER(case_.name)),
        word_key("model", kModels, MEMBER(case_.model))}},
      {"flow",
       {number_key("Re", above(0), MEMBER(flow.Re)),
        word_key("initial", kInitialFlows, MEMBER(flow.initial)),
        numbers3_key("body_force", MEMBER(flow.body_force))}},
      {"grid",
       {integer_key("L_cells", 4, 4096, MEMBER(grid.L_cells)),
        number_key("domain_L", left_open(0, 1000), MEMBER(grid.domain_L)),
        // The bounds against domain_L are checked once domain_L is known (check_cross_keys).
        number_key("fine_L", at_least(0), MEMBER(grid.fine_L)),
        number_key("height_L", above(0), MEMBER(grid.height_L)),
        boolean_key("follow_body", MEMBER(grid.follow_body))}},
      {"time",
       {integer_key("period_steps", 1, INT_MAX, MEMBER(time.period_steps)),
        number_key("periods", above(0), MEMBER(time.periods))}},
      {"revolving", {number_key("alpha_deg", closed(0, 90), MEMBER(revolving.alpha_deg))}},
      {"flapping",
       {number_key("alpha_m_deg", closed(0, 90), MEMBER(flapping.alpha_m_deg)),
        // theta_m = 0 would make U_ref = 4 theta_m L / T vanish.
        number_key("theta_m_deg", open(0, 90), MEMBER(flapping.theta_m_deg)),
        number_key("gamma_deg", closed(0, 180), MEMBER(flapping.gamma_deg))}},
      {"body",
       {boolean_key("free", MEMBER(body.free)), number_key("N_M", above(0), MEMBER(body.N_M)),
        boolean_key("gravity", MEMBER(body.gravity)),
        number_key("Fr", at_least(0), MEMBER(body.Fr)),
        number_key("release_periods", at_least(0), MEMBER(body.release_periods)),
        numbers3_key("velocity", MEMBER(body.velocity))}},
      {"sphere",
       {number_key("diameter_cells", closed(4, 1024), MEMBER(sphere.diameter_cells)),
        // The rigid-body approximation of the internal fluid (body/free_body.hpp) is stable
        // only above about 1.2 (Uhlmann 2005).
        number_key("density_ratio", closed(1.2, 1e6), MEMBER(sphere.density_ratio)),
        // Checked against diameter_cells in check_cross_keys.
        number_key("retraction_cells", at_least(0), MEMBER(sphere.retraction_cells)),
        number_key("galileo", left_open(0, 1e5), MEMBER(sphere.galileo)),
        number_key("gravity_lattice", left_open(0, 0.01), MEMBER(sphere.gravity_lattice)),
        numbers3_key("box_D", MEMBER(sphere.box_D)),
        numbers3_key("start_D", MEMBER(sphere.start_D))}},
      {"ib",
       {integer_key("iterations", 0, 100, MEMBER(ib.iterations)),
        boolean_key("body_points", MEMBER(ib.body_points)),
        number_key("retraction_cells", at_least(0), MEMBER(ib.retraction_cells))}},
      {"output",
       {text_key("dir", true, MEMBER(output.dir)),
        integer_key("forces_every_steps", 1, INT_MAX, MEMBER(output.forces_every_steps)),
        number_key("fields_every_periods", at_least(0), MEMBER(output.fields_every_periods)),
        number_list_key("fields_at", 0, MEMBER(output.fields_at)),
        integer_key("checkpoint_every_steps", 0, INT_MAX, MEMBER(output.checkpoint_every_steps)),
        integer_key("keep_checkpoints", 1, INT_MAX, MEMBER(output.keep_checkpoints)),
        number_key("progress_seconds", above(0), MEMBER(output.progress_seconds))}},
      {"parallel", {integers3_key("ranks", 0, " (0: automatic)", MEMBER(parallel.ranks))}},
      {"boundary",
       {word_key("x", kBoundaries, MEMBER(boundary.kind[0])),
        word_key("y", kBoundaries, MEMBER(boundary.kind[1])),
        word_key("z", kBoundaries, MEMBER(boundary.kind[2]))}},
      {"lattice",
       {word_key("precision", kPrecisions, MEMBER(lattice.precision)),
        word_key("collision", kCollisions, MEMBER(lattice.collision.kind)),
        // Two population arrays, or one streamed in place (the AA pattern); same results.
        word_key("streaming", kStreamings, MEMBER(lattice.streaming)),
        // TRT: Lambda = (tau+ - 1/2)(tau- - 1/2) of the odd moments.
        number_key("trt_magic", above(0), MEMBER(lattice.collision.trt_magic)),
        // MRT and BGK_BULK: zeta / zeta_BGK = (tau_e - 1/2) / (tau - 1/2).
        number_key("bulk_viscosity_ratio", above(0),
                   MEMBER(lattice.collision.bulk_viscosity_ratio)),
        // MRT: the rates of the ghost moments (epsilon, m_xyz) and of the energy fluxes (q);
        // a rate of 2 or more is unstable.
        number_key("ghost_rate", open(0, 2), MEMBER(lattice.collision.ghost_rate)),
        number_key("energy_flux_rate", open(0, 2), MEMBER(lattice.collision.energy_flux_rate))}},
  };
  return sections;
}

#undef MEMBER

const SectionSpec* find_section(const std::string& name) {
  for (const auto& s : schema()) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

const KeySpec* find_key(const SectionSpec& section, const std::string& name) {
  for (const auto& k : section.keys) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string known_sections() {
  std::vector<const char*> names;
  for (const auto& s : schema()) names.push_back(s.name);
  return "(known sections: " + join(names, ", ") + ")";
}

std::string unknown_key_message(const SectionSpec& section) {
  std::vector<const char*> names;
  for (const auto& k : section.keys) names.push_back(k.name);
  return "unknown key in section [" + std::string(section.name) +
         "] (known keys: " + join(names, ", ") + ")";
}

// ---- overrides ----------------------------------------------------------------------------

// The value of a --set: TOML if it parses, otherwise the text itself as a string, so that
// `case.model=none` works. For a key that takes a string, a scalar such as `case.name=2024`
// is also kept as the text: that is what anyone typing it means.
Value override_value(const std::string& text, bool takes_string) {
  try {
    std::istringstream in("v = " + text + "\n");
    const Value doc = toml::parse<toml::discard_comments, std::map, std::vector>(in, "--set");
    const Table& table = doc.as_table();
    if (table.size() == 1 && table.count("v") == 1) {
      const Value& v = table.at("v");
      if (!takes_string || v.is_string() || v.is_array() || v.is_table()) return v;
    }
  } catch (const std::exception&) {
    // Not TOML: a bare string.
  }
  return Value(text);
}

void apply_override(const std::string& text, Value& root, Checker& checker) {
  const std::string where = checker.source() + " (--set " + text + ")";
  const auto eq = text.find('=');
  const std::string lhs = trim(text.substr(0, eq));
  const auto dot = lhs.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == lhs.size()) {
    return checker.error(where +
                         ": malformed override, expected section.key=value "
                         "(for example flow.Re=200)");
  }
  const std::string section = lhs.substr(0, dot), key = lhs.substr(dot + 1);
  const SectionSpec* section_spec = find_section(section);
  if (section_spec == nullptr) {
    return checker.error(where + ": " + section + ": unknown section " + known_sections());
  }
  const KeySpec* key_spec = find_key(*section_spec, key);
  if (key_spec == nullptr) {
    return checker.error(where + ": " + lhs + ": " + unknown_key_message(*section_spec));
  }
  Table& top = root.as_table();
  if (top.count(section) == 0) top.emplace(section, Value(Table{}));
  Value& table = top.at(section);
  if (!table.is_table()) return;  // reported as a wrong type by check_tree
  table.as_table()[key] = override_value(trim(text.substr(eq + 1)), key_spec->takes_string);
  checker.set_by(lhs, text);
}

// ---- the whole tree -----------------------------------------------------------------------

// toml11 saturates an integer literal beyond 64 bits to the nearest limit instead of refusing
// it as TOML requires, so a value at a limit is taken for one that was out of range.
void check_integer_range(const Value& v, const std::string& dotted, Checker& checker) {
  if (v.is_integer() && (v.as_integer() == std::numeric_limits<std::int64_t>::max() ||
                         v.as_integer() == std::numeric_limits<std::int64_t>::min())) {
    checker.fail_value(
        dotted, v.as_integer() > 0 ? "9223372036854775807 or more" : "-9223372036854775808 or less",
        "an integer beyond the 64 bits of a TOML integer, [-9223372036854775808, "
        "9223372036854775807]");
  } else if (v.is_array()) {
    for (const auto& x : v.as_array()) check_integer_range(x, dotted, checker);
  } else if (v.is_table()) {
    for (const auto& kv : v.as_table())
      check_integer_range(kv.second, dotted + "." + kv.first, checker);
  }
}

void check_tree(const Value& root, Checker& checker, Config& config) {
  for (const auto& kv : root.as_table()) check_integer_range(kv.second, kv.first, checker);
  // Unknown sections first (sorted), then the known ones in the order of the documentation.
  for (const auto& kv : root.as_table()) {
    if (find_section(kv.first) != nullptr) continue;
    if (kv.second.is_table()) {
      checker.fail_key(kv.first, "unknown section [" + kv.first + "] " + known_sections());
    } else {
      checker.at(kv.first, kv.second);
      checker.fail("unknown key outside any section " + known_sections());
    }
  }
  for (const auto& section : schema()) {
    const auto it = root.as_table().find(section.name);
    if (it == root.as_table().end()) continue;
    if (!it->second.is_table()) {
      checker.at(section.name, it->second);
      checker.fail("wrong type, expected a table (a [" + std::string(section.name) + "] section)");
      continue;
    }
    const Table& table = it->second.as_table();
    for (const auto& kv : table) {
      if (find_key(section, kv.first) == nullptr) {
        checker.fail_key(std::string(section.name) + "." + kv.first, unknown_key_message(section));
      }
    }
    for (const auto& key : section.keys) {
      const auto kit = table.find(key.name);
      if (kit == table.end()) continue;
      checker.at(std::string(section.name) + "." + key.name, kit->second);
      key.read(checker, config);
    }
  }
}

// The wing's retracted points still cover half of it.
void check_ib(const Config& c, Checker& checker) {
  if (checker.ok("ib.retraction_cells") && checker.ok("grid.L_cells") &&
      !(c.ib.retraction_cells < c.grid.L_cells / 4.0))
    checker.fail_value("ib.retraction_cells", format_double(c.ib.retraction_cells, false),
                       "must be a number in [0, grid.L_cells / 4) = [0, " +
                           format_double(c.grid.L_cells / 4.0, false) + ")");
}

// The falling sphere: its points inside it, its box at least 2 D wide, and its start inside
// the box with the delta support (2 cells) clear of a wall.
void check_sphere(const Config& c, Checker& checker) {
  const SphereSection& s = c.sphere;
  const std::string d = format_double(s.diameter_cells, false);
  if (checker.ok("sphere.retraction_cells") && checker.ok("sphere.diameter_cells") &&
      !(s.retraction_cells < s.diameter_cells / 4))
    checker.fail_value("sphere.retraction_cells", format_double(s.retraction_cells, false),
                       "must be a number in [0, sphere.diameter_cells / 4) = [0, " +
                           format_double(s.diameter_cells / 4, false) + ")");
  if (c.case_.model != Model::sphere) return;
  if (checker.ok("grid.fine_L") && c.grid.fine_L != 0)
    checker.fail_value("grid.fine_L", format_double(c.grid.fine_L, false),
                       "must be 0 with case.model = \"sphere\" (the falling sphere runs on one "
                       "uniform level)");
  if (!checker.ok("sphere.box_D") || !checker.ok("sphere.diameter_cells")) return;
  const char* axis = "xyz";
  for (int a = 0; a < 3; ++a) {
    const double cells = s.box_D[a] * s.diameter_cells;
    if (!(s.box_D[a] >= 2) || !(cells <= 4096) || std::abs(cells - std::round(cells)) > 1e-9) {
      checker.fail_value("sphere.box_D", toml_numbers3(s.box_D),
                         std::string("each component must be >= 2 and make box_D * "
                                     "diameter_cells a whole number of cells (at most 4096); ") +
                             axis[a] + " gives " + format_double(cells, false) +
                             " cells with sphere.diameter_cells = " + d);
      return;
    }
  }
  if (!checker.ok("sphere.start_D")) return;
  for (int a = 0; a < 3; ++a) {
    // On a walled axis the delta support (2 cells beyond the points) must stay inside.
    const double margin = c.boundary.kind[a] == BoundaryKind::wall ? 0.5 + 3 / s.diameter_cells : 0;
    if (!(s.start_D[a] >= margin && s.start_D[a] <= s.box_D[a] - margin)) {
      checker.fail_value("sphere.start_D", toml_numbers3(s.start_D),
                         std::string("component ") + axis[a] + " must lie in [" +
                             format_double(margin, false) + ", " +
                             format_double(s.box_D[a] - margin, false) +
                             "] (units of D: the sphere and its delta support inside the box "
                             "sphere.box_D = " +
                             toml_numbers3(s.box_D) + ")");
      return;
    }
  }
}

void check_cross_keys(const Config& c, Checker& checker) {
  const std::string domain = format_double(c.grid.domain_L, false);
  if (checker.ok("grid.domain_L") && checker.ok("grid.fine_L") && c.grid.fine_L > c.grid.domain_L) {
    checker.fail_value(
        "grid.fine_L", format_double(c.grid.fine_L, false),
        "must be a number in [0, grid.domain_L] = [0, " + domain + "] (0: no fine block)");
  }
  if (checker.ok("grid.domain_L") && checker.ok("grid.height_L") &&
      c.grid.height_L >= c.grid.domain_L) {
    checker.fail_value("grid.height_L", format_double(c.grid.height_L, false),
                       "must be a number in (0, grid.domain_L) = (0, " + domain +
                           "): the body must lie inside the domain");
  }
  const auto& v = c.body.velocity;
  if (checker.ok("body.velocity") && (v[0] != 0 || v[1] != 0 || v[2] != 0)) {
    if (c.body.free && checker.ok("body.free"))
      checker.fail_value("body.velocity", toml_numbers3(v),
                         "must be [0, 0, 0] with body.free = true (a free body's velocity is "
                         "integrated, not prescribed)");
    else if (!(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) <= 2))
      checker.fail_value("body.velocity", toml_numbers3(v),
                         "must have a magnitude of at most 2 (units of U_ref)");
  }
  if (c.body.free && checker.ok("body.free") && checker.ok("case.model") &&
      c.case_.model != Model::flapping) {
    checker.fail_value("body.free", "true",
                       "needs case.model = \"flapping\" (the paper's free-flying model); the "
                       "revolving wing hovers with its body fixed");
  }
  check_sphere(c, checker);
  check_ib(c, checker);
  // Taylor-Green vortices are periodic in every direction; walls would contradict them.
  const char* axes[] = {"boundary.x", "boundary.y", "boundary.z"};
  if (c.flow.initial == InitialFlow::taylor_green && checker.ok("flow.initial")) {
    std::vector<std::string> walls;
    for (int i = 0; i < 3; ++i) {
      if (c.boundary.kind[i] != BoundaryKind::periodic && checker.ok(axes[i])) {
        walls.push_back(std::string(axes[i]) + " = " + quote(to_string(c.boundary.kind[i])));
      }
    }
    if (!walls.empty()) {
      checker.error(checker.origin("flow.initial") +
                    ": flow.initial = \"taylor_green\" needs periodic boundaries on every axis, "
                    "but " +
                    join(walls, ", ") +
                    ": set boundary.x, boundary.y and boundary.z to \"periodic\"");
    }
  }
}

}  // namespace

Config parse_config(const std::string& toml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides) {
  Value root;
  try {
    std::istringstream in(toml_text);
    root = toml::parse<toml::discard_comments, std::map, std::vector>(in, source_name);
  } catch (const std::exception& e) {
    throw ConfigError(source_name + ": TOML syntax error: " + e.what());
  }
  Checker checker(source_name);
  for (const auto& text : overrides) apply_override(text, root, checker);
  Config config;
  check_tree(root, checker, config);
  check_cross_keys(config, checker);
  if (!checker.errors().empty()) throw ConfigError(join(checker.errors(), "\n"));
  return config;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": cannot read the configuration file: it is a directory");
  }
  errno = 0;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    const std::string why = errno != 0 ? std::strerror(errno) : "cannot be opened";
    throw ConfigError(path + ": cannot open the configuration file (" + why + ")");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ConfigError(path + ": error while reading the configuration file");
  // Every key has a default, but a file without any is a mistake (a wrong or truncated file).
  std::istringstream lines(text.str());
  bool has_content = false;
  for (std::string line; !has_content && std::getline(lines, line);) {
    const std::string t = trim(line);
    has_content = !t.empty() && t[0] != '#';
  }
  if (!has_content) {
    throw ConfigError(path +
                      ": the configuration file is empty (no section, no key): an input says at "
                      "least what the run is, [case] model; see inputs/*.toml");
  }
  return parse_config(text.str(), path, overrides);
}

std::string to_toml(const Config& config) {
  std::string out = "# winglbm configuration, every key resolved (defaults included)\n";
  for (const auto& section : schema()) {
    out += "\n[" + std::string(section.name) + "]\n";
    for (const auto& key : section.keys) out += key.name + (" = " + key.write(config)) + "\n";
  }
  return out;
}

const char* to_string(Model m) { return word_of(kModels, m); }
const char* to_string(BoundaryKind b) { return word_of(kBoundaries, b); }
const char* to_string(Precision p) { return word_of(kPrecisions, p); }
const char* to_string(InitialFlow f) { return word_of(kInitialFlows, f); }
const char* to_string(CollisionKind k) { return word_of(kCollisions, k); }
const char* to_string(Streaming s) { return word_of(kStreamings, s); }

}  // namespace winglbm
