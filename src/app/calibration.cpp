#include "winglbm/app/calibration.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "winglbm/app/plan.hpp"
#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/json.hpp"
#include "winglbm/io/json_read.hpp"

namespace winglbm {

namespace fs = std::filesystem;

namespace {

constexpr const char* format_name = "winglbm calibration";

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

[[noreturn]] void bad_file(const std::string& path, const std::string& what) {
  throw CalibrationError("calibration file " + path + ": " + what +
                         " (rewrite it with `winglbm bench --calibrate`, or delete it)");
}

// One entry's member: the value of `key`, of `kind`, or an error naming the entry and key.
const json::Value& member(const std::string& path, std::size_t entry, const json::Value& e,
                          const char* key, json::Value::Kind kind) {
  const json::Value* v = e.find(key);
  const char* type = kind == json::Value::Kind::string ? "a string" : "a number";
  if (!v || v->kind != kind)
    bad_file(path, "entries[" + std::to_string(entry) + "]." + key +
                       (v ? " is not " : " missing, ") + type);
  return *v;
}

double positive(const std::string& path, std::size_t entry, const json::Value& e, const char* key) {
  const double v = member(path, entry, e, key, json::Value::Kind::number).number;
  if (!(v > 0))
    bad_file(path, "entries[" + std::to_string(entry) + "]." + key + " = " + json::number(v) +
                       " must be > 0");
  return v;
}

CalibrationEntry entry_of(const std::string& path, std::size_t k, const json::Value& e) {
  using K = json::Value::Kind;
  if (e.kind != K::object) bad_file(path, "entries[" + std::to_string(k) + "] is not an object");
  CalibrationEntry c;
  c.precision = member(path, k, e, "precision", K::string).string;
  if (c.precision != "double" && c.precision != "float")
    bad_file(path, "entries[" + std::to_string(k) + "].precision = \"" + c.precision +
                       "\" must be \"double\" or \"float\"");
  const double ranks = positive(path, k, e, "ranks");
  if (ranks != std::floor(ranks) || ranks > 1e9)
    bad_file(path, "entries[" + std::to_string(k) + "].ranks must be a whole number");
  c.ranks = int(ranks);
  c.kernel_mlups_per_rank = positive(path, k, e, "kernel_mlups_per_rank");
  c.two_level_mlups_per_rank = positive(path, k, e, "two_level_mlups_per_rank");
  c.date = member(path, k, e, "date", K::string).string;
  c.host = member(path, k, e, "host", K::string).string;
  c.code_version = member(path, k, e, "code_version", K::string).string;
  // What was timed: informative, not required.
  auto number = [&](const char* key, double fallback) {
    const json::Value* v = e.find(key);
    return v && v->kind == K::number ? v->number : fallback;
  };
  c.kernel_cells = int(number("kernel_cells", 0));
  c.two_level_cells = int(number("two_level_cells", 0));
  c.fine_fraction = number("fine_fraction", 0);
  c.steps = int(number("steps", 0));
  c.repeats = int(number("repeats", 0));
  c.load_average = number("load_average", -1);
  c.ib_seconds_fixed = number("ib_seconds_fixed", -1);
  c.ib_seconds_per_point = number("ib_seconds_per_point", -1);
  c.two_level_paired_mlups_per_rank = std::max(0.0, number("two_level_paired_mlups_per_rank", 0));
  return c;
}

std::string entry_json(const CalibrationEntry& c) {
  using json::number, json::quote;
  return json::Object()
      .add("precision", quote(c.precision))
      .add("ranks", number(c.ranks))
      .add("kernel_mlups_per_rank", number(c.kernel_mlups_per_rank))
      .add("two_level_mlups_per_rank", number(c.two_level_mlups_per_rank))
      .add("two_level_paired_mlups_per_rank", number(c.two_level_paired_mlups_per_rank))
      .add("date", quote(c.date))
      .add("host", quote(c.host))
      .add("code_version", quote(c.code_version))
      .add("kernel_cells", number(c.kernel_cells))
      .add("two_level_cells", number(c.two_level_cells))
      .add("fine_fraction", number(c.fine_fraction))
      .add("steps", number(c.steps))
      .add("repeats", number(c.repeats))
      .add("load_average", number(c.load_average))
      .add("ib_seconds_fixed", number(c.ib_seconds_fixed))
      .add("ib_seconds_per_point", number(c.ib_seconds_per_point))
      .block_text(2);
}

}  // namespace

std::string calibration_path() {
  if (const std::string p = env("WINGLBM_CALIBRATION"); !p.empty()) return p;
  if (const std::string x = env("XDG_CONFIG_HOME"); !x.empty())
    return (fs::path(x) / "winglbm" / "calibration.json").string();
  if (const std::string h = env("HOME"); !h.empty())
    return (fs::path(h) / ".config" / "winglbm" / "calibration.json").string();
  return "";
}

std::vector<CalibrationEntry> read_calibration(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) return {};
  std::ifstream in(path);
  if (!in) bad_file(path, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  json::Value doc;
  try {
    doc = json::parse(text.str());
  } catch (const json::ParseError& e) {
    bad_file(path, std::string("not JSON: ") + e.what());
  }
  using K = json::Value::Kind;
  const json::Value* format = doc.find("format");
  if (doc.kind != K::object || !format || format->kind != K::string ||
      format->string != format_name)
    bad_file(path, std::string("not an object with \"format\": \"") + format_name + "\"");
  const json::Value* entries = doc.find("entries");
  if (!entries || entries->kind != K::array) bad_file(path, "no \"entries\" array");
  std::vector<CalibrationEntry> out;
  for (std::size_t k = 0; k < entries->items.size(); ++k)
    out.push_back(entry_of(path, k, entries->items[k]));
  return out;
}

void write_calibration(const std::string& path, const CalibrationEntry& entry) {
  if (path.empty())
    throw CalibrationError(
        "no place for the calibration file: set WINGLBM_CALIBRATION, XDG_CONFIG_HOME or HOME");
  std::vector<CalibrationEntry> entries = read_calibration(path);
  std::vector<std::string> items;
  for (const CalibrationEntry& e : entries)
    if (e.precision != entry.precision || e.ranks != entry.ranks) items.push_back(entry_json(e));
  items.push_back(entry_json(entry));
  const std::string text = json::Object()
                               .add("format", json::quote(format_name))
                               .add("entries", json::block_array(items, 1))
                               .block_text(0) +
                           "\n";
  std::error_code ec;
  const fs::path file(path);
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush())
      throw CalibrationError("calibration file " + path + ": cannot be written (" + tmp.string() +
                             ")");
  }
  fs::rename(tmp, file, ec);
  if (ec)
    throw CalibrationError("calibration file " + path + ": cannot be written: " + ec.message());
}

EstimateRate estimate_rate(const RunPlan& plan, std::string path) {
  if (path.empty()) path = calibration_path();
  const std::string precision = to_string(plan.config.lattice.precision);
  const bool two_level = plan.two_level.has_value();
  const char* kind = two_level ? "two-level step" : "one-level kernel";
  EstimateRate r;
  const std::vector<CalibrationEntry> entries = read_calibration(path);
  const CalibrationEntry* best = nullptr;
  auto distance = [&](const CalibrationEntry& e) {
    return std::abs(std::log(double(e.ranks) / plan.ranks));
  };
  for (const CalibrationEntry& e : entries) {
    if (e.precision != precision) continue;
    if (!best || distance(e) < distance(*best) - 1e-12 ||
        (std::abs(distance(e) - distance(*best)) <= 1e-12 && e.ranks > best->ranks))
      best = &e;
  }
  std::ostringstream s;
  s.precision(4);
  if (!best) {
    s << "assumed (no calibration "
      << (path.empty()      ? std::string("file: no WINGLBM_CALIBRATION, XDG_CONFIG_HOME or HOME")
          : entries.empty() ? "file " + path
                            : "of " + precision + " in " + path)
      << "; `winglbm bench --calibrate` measures this machine)";
    r.source = s.str();
    if (plan.ib_points > 0) r.ib_source = "not counted (no calibration)";
    return r;
  }
  double mlups = two_level ? best->two_level_mlups_per_rank : best->kernel_mlups_per_rank;
  std::string pairing;
  if (two_level && why_no_coarse_pairs(plan).empty()) {
    if (block_follows_body(plan))
      pairing = " (unpaired: the block follows the body)";
    else if (best->two_level_paired_mlups_per_rank > mlups)  // run --pair auto: the faster
      mlups = best->two_level_paired_mlups_per_rank, pairing = " with its coarse steps paired";
    else if (best->two_level_paired_mlups_per_rank > 0)
      pairing = " (one at a time: faster than paired in the entry, as run --pair auto finds)";
    else
      pairing = " (unpaired: the entry has none paired; bench --calibrate times it)";
  }
  r.updates_per_rank_second = mlups * 1e6;
  r.calibrated = true;
  s << "calibrated " << kind << pairing << ", " << best->ranks << " rank"
    << (best->ranks > 1 ? "s" : "") << ", " << precision << ", on " << best->host << " at "
    << best->date << " (" << path << ")";
  // Timed by another build, the rate may be out of date (the sweeps' prefetch of 2026-12-24
  // made the paper-grid run 1.6x faster): said, not refused.
  if (best->code_version != code_version())
    s << "; timed by build " << best->code_version << ", this is " << code_version()
      << ": `winglbm bench --calibrate` again for its rate";
  r.source = s.str();
  if (plan.ib_points > 0) {
    std::ostringstream ib;
    ib.precision(4);
    if (best->ib_seconds_fixed >= 0 && best->ib_seconds_per_point >= 0) {
      const double passes = (plan.config.ib.iterations + 1) / 6.0;
      r.ib_seconds_per_fine_step =
          passes * (best->ib_seconds_fixed + best->ib_seconds_per_point * double(plan.ib_points));
      ib << plan.ib_points << " points, " << plan.config.ib.iterations
         << " iterations: " << 1e3 * r.ib_seconds_per_fine_step
         << " ms per fine step (calibrated with the rate)";
    } else {
      ib << "not counted (the calibration entry did not time it)";
    }
    r.ib_source = ib.str();
  }
  return r;
}

EstimateRate estimate_rate_or_assumed(const RunPlan& plan) {
  try {
    return estimate_rate(plan);
  } catch (const CalibrationError& e) {
    EstimateRate r;
    r.source = std::string("assumed (") + e.what() + ")";
    return r;
  }
}

}  // namespace winglbm
