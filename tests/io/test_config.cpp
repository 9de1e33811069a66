// Unit tests of the input file (include/winglbm/io/config.hpp) and of the derived lattice
// parameters (include/winglbm/app/derived.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "winglbm/app/derived.hpp"
#include "winglbm/io/config.hpp"

namespace winglbm {
namespace {

const char* kSource = "inputs/x.toml";

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << part << "\" not found in:\n" << text;
}

// The message of the ConfigError that parsing must throw.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(text, kSource, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

std::string derive_error_of(const Config& c) {
  try {
    derive(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError from derive()";
  return "";
}

// Config has no operator==; every member is compared, doubles exactly.
void expect_same(const Config& a, const Config& b) {
  EXPECT_EQ(a.case_.name, b.case_.name);
  EXPECT_EQ(a.case_.model, b.case_.model);
  EXPECT_EQ(a.flow.Re, b.flow.Re);
  EXPECT_EQ(a.flow.initial, b.flow.initial);
  EXPECT_EQ(a.flow.body_force, b.flow.body_force);
  EXPECT_EQ(a.grid.L_cells, b.grid.L_cells);
  EXPECT_EQ(a.grid.domain_L, b.grid.domain_L);
  EXPECT_EQ(a.grid.fine_L, b.grid.fine_L);
  EXPECT_EQ(a.grid.height_L, b.grid.height_L);
  EXPECT_EQ(a.time.period_steps, b.time.period_steps);
  EXPECT_EQ(a.time.periods, b.time.periods);
  EXPECT_EQ(a.revolving.alpha_deg, b.revolving.alpha_deg);
  EXPECT_EQ(a.flapping.alpha_m_deg, b.flapping.alpha_m_deg);
  EXPECT_EQ(a.flapping.theta_m_deg, b.flapping.theta_m_deg);
  EXPECT_EQ(a.flapping.gamma_deg, b.flapping.gamma_deg);
  EXPECT_EQ(a.body.free, b.body.free);
  EXPECT_EQ(a.body.Fr, b.body.Fr);
  EXPECT_EQ(a.body.release_periods, b.body.release_periods);
  EXPECT_EQ(a.body.N_M, b.body.N_M);
  EXPECT_EQ(a.body.gravity, b.body.gravity);
  EXPECT_EQ(a.sphere.diameter_cells, b.sphere.diameter_cells);
  EXPECT_EQ(a.sphere.density_ratio, b.sphere.density_ratio);
  EXPECT_EQ(a.sphere.retraction_cells, b.sphere.retraction_cells);
  EXPECT_EQ(a.sphere.galileo, b.sphere.galileo);
  EXPECT_EQ(a.sphere.gravity_lattice, b.sphere.gravity_lattice);
  EXPECT_EQ(a.sphere.box_D, b.sphere.box_D);
  EXPECT_EQ(a.sphere.start_D, b.sphere.start_D);
  EXPECT_EQ(a.ib.iterations, b.ib.iterations);
  EXPECT_EQ(a.ib.body_points, b.ib.body_points);
  EXPECT_EQ(a.ib.retraction_cells, b.ib.retraction_cells);
  EXPECT_EQ(a.output.dir, b.output.dir);
  EXPECT_EQ(a.output.forces_every_steps, b.output.forces_every_steps);
  EXPECT_EQ(a.output.fields_every_periods, b.output.fields_every_periods);
  EXPECT_EQ(a.output.fields_at, b.output.fields_at);
  EXPECT_EQ(a.output.checkpoint_every_steps, b.output.checkpoint_every_steps);
  EXPECT_EQ(a.output.keep_checkpoints, b.output.keep_checkpoints);
  EXPECT_EQ(a.output.progress_seconds, b.output.progress_seconds);
  EXPECT_EQ(a.parallel.ranks, b.parallel.ranks);
  EXPECT_EQ(a.boundary.kind, b.boundary.kind);
  EXPECT_EQ(a.lattice.precision, b.lattice.precision);
  EXPECT_TRUE(a.lattice.collision == b.lattice.collision);
}

// Every member away from its default, with doubles that need all 17 digits.
Config unusual_config() {
  Config c;
  c.case_.name = "run \"7\" with a \\, a\ttab, a\nnewline and a \x01";
  c.case_.model = Model::flapping;
  c.flow.Re = 1.0 / 3.0 * 1000.0;
  c.flow.initial = InitialFlow::taylor_green;
  c.flow.body_force = {1e-7 / 3.0, -2.5e-5, 0.1};
  c.grid.L_cells = 57;
  c.grid.domain_L = 11.999999999999998;
  c.grid.fine_L = 0.0;
  c.grid.height_L = 0.7;
  c.time.period_steps = 12345;
  c.time.periods = 0.25;
  c.revolving.alpha_deg = 90.0;
  c.flapping.alpha_m_deg = 0.0;
  c.flapping.theta_m_deg = 89.999;
  c.flapping.gamma_deg = 180.0;
  c.body.free = true;
  c.body.N_M = 1e-300;
  c.body.gravity = false;
  c.body.Fr = 1.0 / 7.0;
  c.body.release_periods = 0.3;
  c.sphere.diameter_cells = 10.5;
  c.sphere.density_ratio = 1.0 / 0.7;
  c.sphere.retraction_cells = 0.645;
  c.sphere.galileo = 28.54;
  c.sphere.gravity_lattice = 5.43e-4 / 3.0;
  c.sphere.box_D = {8, 16.0 / 3.0 * 3.0, 8};
  c.sphere.start_D = {4.0208333333333333, 14, 3.9875};
  c.ib.iterations = 0;
  c.ib.body_points = false;
  c.ib.retraction_cells = 0.35;
  c.output.dir = "runs/ü/out";
  c.output.forces_every_steps = 7;
  c.output.fields_every_periods = 0.0;
  c.output.fields_at = {0.25, 9.5};
  c.output.checkpoint_every_steps = 2000000000;
  c.output.keep_checkpoints = 1;
  c.output.progress_seconds = 0.5;
  c.parallel.ranks = {2, 0, 3};
  c.boundary.kind = {BoundaryKind::periodic, BoundaryKind::periodic, BoundaryKind::periodic};
  c.lattice.precision = Precision::float_;
  c.lattice.streaming = Streaming::two_array;
  return c;
}

// ---- defaults and round trip ----------------------------------------------------------------

TEST(ConfigDefaults, EmptyTextGivesStructDefaults) {
  expect_same(parse_config("", kSource), Config{});
  expect_same(parse_config("# only a comment\n[flow]\n", kSource), Config{});
}

TEST(ConfigDefaults, EnumWords) {
  EXPECT_STREQ(to_string(Model::revolving), "revolving");
  EXPECT_STREQ(to_string(Model::flapping), "flapping");
  EXPECT_STREQ(to_string(Model::translating), "translating");
  EXPECT_STREQ(to_string(Model::none), "none");
  EXPECT_STREQ(to_string(BoundaryKind::periodic), "periodic");
  EXPECT_STREQ(to_string(BoundaryKind::wall), "wall");
  EXPECT_STREQ(to_string(Precision::double_), "double");
  EXPECT_STREQ(to_string(Precision::float_), "float");
  EXPECT_STREQ(to_string(InitialFlow::rest), "rest");
  EXPECT_STREQ(to_string(InitialFlow::taylor_green), "taylor_green");
}

TEST(ConfigRoundTrip, DefaultsSurviveToToml) {
  expect_same(parse_config(to_toml(Config{}), "x"), Config{});
}

TEST(ConfigRoundTrip, EveryKeyChangedSurvivesToToml) {
  const Config c = unusual_config();
  const std::string text = to_toml(c);
  const Config back = parse_config(text, "x");
  expect_same(back, c);
  EXPECT_EQ(to_toml(back), text);
}

TEST(ConfigRoundTrip, ToTomlWritesEveryKey) {
  EXPECT_EQ(to_toml(Config{}), R"(# winglbm configuration, every key resolved (defaults included)

[case]
name = "winglbm"
model = "revolving"

[flow]
Re = 100.0
initial = "rest"
body_force = [0.0, 0.0, 0.0]

[grid]
L_cells = 20
domain_L = 12.0
fine_L = 3.0
height_L = 6.0
follow_body = true

[time]
period_steps = 1000
periods = 1.0

[revolving]
alpha_deg = 45.0

[flapping]
alpha_m_deg = 90.0
theta_m_deg = 45.0
gamma_deg = 90.0

[body]
free = false
N_M = 10.0
gravity = true
Fr = 0.0
release_periods = 0.0
velocity = [0.0, 0.0, 0.0]

[sphere]
diameter_cells = 12.0
density_ratio = 2.0
retraction_cells = 0.0
galileo = 30.0
gravity_lattice = 0.0001
box_D = [6.0, 12.0, 6.0]
start_D = [3.0, 9.0, 3.0]

[ib]
iterations = 5
body_points = true
retraction_cells = 0.0

[output]
dir = "output"
forces_every_steps = 1
fields_every_periods = 1.0
fields_at = []
checkpoint_every_steps = 0
keep_checkpoints = 2
progress_seconds = 5.0

[parallel]
ranks = [0, 0, 0]

[boundary]
x = "periodic"
y = "wall"
z = "wall"

[lattice]
precision = "double"
collision = "bgk"
streaming = "aa"
trt_magic = 0.1875
bulk_viscosity_ratio = 10.0
ghost_rate = 1.2
energy_flux_rate = 1.6
)");
}

TEST(ConfigFile, FullFileIsRead) {
  const Config c = parse_config(R"(
[case]
name = "flapping_re500"
model = "flapping"
[flow]
Re = 500          # an integer is accepted for a float
initial = "rest"
body_force = [0, 1e-6, 0.0]
[grid]
L_cells = 60
domain_L = 12
fine_L = 3.5
height_L = 2.0
[time]
period_steps = 6000
periods = 0.25
[revolving]
alpha_deg = 30
[flapping]
alpha_m_deg = 60.0
theta_m_deg = 45.0
gamma_deg = 120.0
[body]
free = true
N_M = 25.5
gravity = false
[ib]
iterations = 3
body_points = false
[output]
dir = "runs/a"
forces_every_steps = 2
fields_every_periods = 0.5
checkpoint_every_steps = 600
keep_checkpoints = 4
progress_seconds = 1.5
[parallel]
ranks = [2, 1, 0]
[boundary]
x = "wall"
y = "periodic"
z = "wall"
[lattice]
precision = "float"
)",
                                kSource);
  EXPECT_EQ(c.case_.name, "flapping_re500");
  EXPECT_EQ(c.case_.model, Model::flapping);
  EXPECT_EQ(c.flow.Re, 500.0);
  EXPECT_EQ(c.flow.body_force, (std::array<double, 3>{0.0, 1e-6, 0.0}));
  EXPECT_EQ(c.grid.L_cells, 60);
  EXPECT_EQ(c.grid.domain_L, 12.0);
  EXPECT_EQ(c.grid.fine_L, 3.5);
  EXPECT_EQ(c.grid.height_L, 2.0);
  EXPECT_EQ(c.time.period_steps, 6000);
  EXPECT_EQ(c.time.periods, 0.25);
  EXPECT_EQ(c.revolving.alpha_deg, 30.0);
  EXPECT_EQ(c.flapping.alpha_m_deg, 60.0);
  EXPECT_EQ(c.flapping.gamma_deg, 120.0);
  EXPECT_TRUE(c.body.free);
  EXPECT_EQ(c.body.N_M, 25.5);
  EXPECT_FALSE(c.body.gravity);
  EXPECT_EQ(c.ib.iterations, 3);
  EXPECT_FALSE(c.ib.body_points);
  EXPECT_EQ(c.output.dir, "runs/a");
  EXPECT_EQ(c.output.forces_every_steps, 2);
  EXPECT_EQ(c.output.fields_every_periods, 0.5);
  EXPECT_EQ(c.output.checkpoint_every_steps, 600);
  EXPECT_EQ(c.output.keep_checkpoints, 4);
  EXPECT_EQ(c.output.progress_seconds, 1.5);
  EXPECT_EQ(c.parallel.ranks, (std::array<int, 3>{2, 1, 0}));
  EXPECT_EQ(c.boundary.kind, (std::array<BoundaryKind, 3>{
                                 BoundaryKind::wall, BoundaryKind::periodic, BoundaryKind::wall}));
  EXPECT_EQ(c.lattice.precision, Precision::float_);
}

// ---- errors -------------------------------------------------------------------------------

TEST(ConfigErrors, SyntaxErrorCarriesToml11Message) {
  const std::string msg = error_of("[flow]\nRe = = 3\n");
  EXPECT_TRUE(Contains(msg, kSource));
  EXPECT_TRUE(Contains(msg, "Re = = 3"));  // toml11 quotes the offending line
  EXPECT_TRUE(Contains(error_of("[flow]\nRe = 1\nRe = 2\n"), "Re"));
}

TEST(ConfigErrors, MessageStartsWithSourceName) {
  EXPECT_EQ(error_of("[flow]\nRe = -3\n"), "inputs/x.toml: flow.Re = -3: must be a number > 0");
}

TEST(ConfigErrors, UnknownSection) {
  const std::string msg = error_of("[flwo]\nRe = 3\n");
  EXPECT_TRUE(Contains(msg, "flwo: unknown section"));
  EXPECT_TRUE(Contains(msg, "case, flow, grid"));
  EXPECT_TRUE(Contains(error_of("Re = 3\n"), "Re = 3: unknown key outside any section"));
}

TEST(ConfigErrors, UnknownKey) {
  EXPECT_EQ(error_of("[grid]\nL_cels = 20\n"),
            "inputs/x.toml: grid.L_cels: unknown key in section [grid] (known keys: L_cells, "
            "domain_L, fine_L, height_L, follow_body)");
  EXPECT_TRUE(Contains(error_of("[flow.extra]\na = 1\n"), "flow.extra: unknown key"));
}

TEST(ConfigErrors, WrongType) {
  EXPECT_EQ(error_of("[grid]\nL_cells = \"twenty\"\n"),
            "inputs/x.toml: grid.L_cells = \"twenty\": wrong type, expected an integer");
  EXPECT_TRUE(Contains(error_of("[grid]\nL_cells = 40.0\n"), "grid.L_cells = 40.0: wrong type"));
  EXPECT_TRUE(Contains(error_of("[flow]\nRe = \"100\"\n"), "flow.Re = \"100\": wrong type"));
  EXPECT_TRUE(Contains(error_of("[body]\nfree = 1\n"), "body.free = 1: wrong type"));
  EXPECT_TRUE(Contains(error_of("[case]\nmodel = 3\n"), "case.model = 3: wrong type"));
  EXPECT_TRUE(Contains(error_of("[output]\ndir = 5\n"), "output.dir = 5: wrong type"));
  EXPECT_TRUE(Contains(error_of("[parallel]\nranks = 4\n"), "parallel.ranks = 4: wrong type"));
  EXPECT_TRUE(Contains(error_of("[parallel]\nranks = [1, 1.5, 1]\n"),
                       "parallel.ranks = [1, 1.5, 1]: wrong type"));
  EXPECT_TRUE(Contains(error_of("[flow]\nbody_force = [0, \"a\", 0]\n"),
                       "flow.body_force = [0, \"a\", 0]: wrong type"));
  EXPECT_TRUE(Contains(error_of("flow = 3\n"), "flow = 3: wrong type, expected a table"));
}

TEST(ConfigErrors, OutOfRange) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"[flow]\nRe = 0\n", "flow.Re = 0: must be a number > 0"},
      {"[flow]\nRe = inf\n", "flow.Re = inf: must be a finite number > 0"},
      {"[flow]\nbody_force = [0, nan, 0]\n", "flow.body_force = [0, nan, 0]: must be"},
      {"[grid]\nL_cells = 3\n", "grid.L_cells = 3: must be an integer in [4, 4096]"},
      {"[grid]\nL_cells = 5000\n", "grid.L_cells = 5000: must be an integer in [4, 4096]"},
      {"[grid]\ndomain_L = 0\n", "grid.domain_L = 0: must be a number in (0, 1000]"},
      {"[grid]\ndomain_L = 1000.5\n", "grid.domain_L = 1000.5: must be a number in (0, 1000]"},
      {"[grid]\nfine_L = -1\n", "grid.fine_L = -1: must be a number >= 0"},
      {"[grid]\nfine_L = 13\n", "grid.fine_L = 13: must be a number in [0, grid.domain_L]"},
      {"[grid]\ndomain_L = 4\nfine_L = 5\nheight_L = 2\n", "grid.fine_L = 5: must be"},
      {"[grid]\nheight_L = 0\n", "grid.height_L = 0: must be a number > 0"},
      {"[grid]\nheight_L = 12\n", "grid.height_L = 12: must be a number in (0, grid.domain_L)"},
      {"[time]\nperiod_steps = 0\n", "time.period_steps = 0: must be an integer >= 1"},
      {"[time]\nperiod_steps = 3000000000\n",
       "time.period_steps = 3000000000: must be an integer in [1, 2147483647]"},
      {"[time]\nperiods = 0\n", "time.periods = 0: must be a number > 0"},
      {"[revolving]\nalpha_deg = 91\n", "revolving.alpha_deg = 91: must be a number in [0, 90]"},
      {"[flapping]\nalpha_m_deg = -1\n", "flapping.alpha_m_deg = -1: must be a number in [0, 90]"},
      {"[flapping]\ntheta_m_deg = 0\n", "flapping.theta_m_deg = 0: must be a number in (0, 90)"},
      {"[flapping]\ntheta_m_deg = 90\n", "flapping.theta_m_deg = 90: must be a number in (0, 90)"},
      {"[flapping]\ngamma_deg = 180.5\n",
       "flapping.gamma_deg = 180.5: must be a number in [0, 180]"},
      {"[body]\nN_M = -2\n", "body.N_M = -2: must be a number > 0"},
      {"[ib]\niterations = 101\n", "ib.iterations = 101: must be an integer in [0, 100]"},
      {"[ib]\niterations = -1\n", "ib.iterations = -1: must be an integer in [0, 100]"},
      {"[ib]\nretraction_cells = -0.5\n", "ib.retraction_cells = -0.5: must be a number >= 0"},
      {"[grid]\nL_cells = 12\n[ib]\nretraction_cells = 3\n",
       "ib.retraction_cells = 3: must be a number in [0, grid.L_cells / 4) = [0, 3)"},
      {"[output]\ndir = \"\"\n", "output.dir = \"\": must be a non-empty string"},
      {"[output]\nforces_every_steps = 0\n",
       "output.forces_every_steps = 0: must be an integer >= 1"},
      {"[output]\nfields_every_periods = -0.5\n",
       "output.fields_every_periods = -0.5: must be a number >= 0"},
      {"[output]\ncheckpoint_every_steps = -1\n",
       "output.checkpoint_every_steps = -1: must be an integer >= 0"},
      {"[output]\nkeep_checkpoints = 0\n", "output.keep_checkpoints = 0: must be an integer >= 1"},
      {"[output]\nprogress_seconds = 0.0\n", "output.progress_seconds = 0.0: must be a number > 0"},
      {"[parallel]\nranks = [2, -1, 1]\n",
       "parallel.ranks = [2, -1, 1]: must be an array of 3 integers >= 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string msg = error_of(c.text);
    EXPECT_TRUE(Contains(msg, std::string(kSource) + ": "));
    EXPECT_TRUE(Contains(msg, c.expected));
  }
}

TEST(ConfigErrors, BoundaryValuesAreAccepted) {
  const Config c = parse_config(R"(
[grid]
L_cells = 4
domain_L = 1000
fine_L = 1000
[revolving]
alpha_deg = 0
[flapping]
alpha_m_deg = 90
gamma_deg = 0
[ib]
iterations = 100
[output]
fields_every_periods = 0
checkpoint_every_steps = 0
)",
                                kSource);
  EXPECT_EQ(c.grid.fine_L, 1000.0);
  EXPECT_EQ(c.ib.iterations, 100);
}

TEST(ConfigErrors, BadEnumWord) {
  EXPECT_EQ(error_of("[case]\nmodel = \"bird\"\n"),
            "inputs/x.toml: case.model = \"bird\": must be one of revolving, flapping, "
            "translating, sphere, none");
  EXPECT_TRUE(Contains(error_of("[flow]\ninitial = \"still\"\n"),
                       "flow.initial = \"still\": must be one of rest, taylor_green"));
  EXPECT_TRUE(Contains(error_of("[boundary]\ny = \"Wall\"\n"),
                       "boundary.y = \"Wall\": must be one of periodic, wall"));
  EXPECT_TRUE(Contains(error_of("[lattice]\nprecision = \"half\"\n"),
                       "lattice.precision = \"half\": must be one of double, float"));
  EXPECT_TRUE(Contains(error_of("[lattice]\nstreaming = \"esoteric\"\n"),
                       "lattice.streaming = \"esoteric\": must be one of two_array, aa"));
}

TEST(ConfigErrors, WrongArrayLength) {
  EXPECT_TRUE(Contains(error_of("[flow]\nbody_force = [1e-6, 0]\n"),
                       "flow.body_force = [1e-06, 0]: must be an array of 3 numbers"));
  EXPECT_TRUE(Contains(error_of("[parallel]\nranks = [1, 1, 1, 1]\n"),
                       "parallel.ranks = [1, 1, 1, 1]: must be an array of 3 integers"));
  EXPECT_TRUE(Contains(error_of("[parallel]\nranks = []\n"), "parallel.ranks = []: must be"));
}

TEST(ConfigErrors, TaylorGreenNeedsPeriodicBoundaries) {
  const std::string msg = error_of("[flow]\ninitial = \"taylor_green\"\n");
  EXPECT_TRUE(Contains(msg, "inputs/x.toml: flow.initial = \"taylor_green\""));
  EXPECT_TRUE(Contains(msg, "boundary.y = \"wall\""));
  EXPECT_TRUE(Contains(msg, "boundary.z = \"wall\""));
  EXPECT_TRUE(Contains(msg, "boundary.x"));
  const Config c = parse_config(
      "[flow]\ninitial = \"taylor_green\"\n[boundary]\ny = \"periodic\"\nz = \"periodic\"\n",
      kSource);
  EXPECT_EQ(c.flow.initial, InitialFlow::taylor_green);
}

TEST(ConfigErrors, EveryErrorIsReported) {
  const std::string msg = error_of("[flow]\nRe = -1\n[grid]\nL_cells = 2\n[cas]\n");
  EXPECT_TRUE(Contains(msg, "flow.Re = -1"));
  EXPECT_TRUE(Contains(msg, "grid.L_cells = 2"));
  EXPECT_TRUE(Contains(msg, "cas: unknown section"));
}

// ---- overrides ----------------------------------------------------------------------------

const char* kFile = "[flow]\nRe = 100\n[case]\nmodel = \"flapping\"\n[grid]\nL_cells = 40\n";

TEST(ConfigOverrides, ReplaceFileValues) {
  const Config c =
      parse_config(kFile, kSource,
                   {"flow.Re=200", "case.model=\"none\"", "parallel.ranks=[2,1,1]",
                    " grid.L_cells = 60 ", "body.gravity=false", "flow.body_force=[0, 1e-6, 0]"});
  EXPECT_EQ(c.flow.Re, 200.0);
  EXPECT_EQ(c.case_.model, Model::none);
  EXPECT_EQ(c.parallel.ranks, (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(c.grid.L_cells, 60);
  EXPECT_FALSE(c.body.gravity);
  EXPECT_EQ(c.flow.body_force[1], 1e-6);
}

// Free flight is the flapping model's (paper section 3.2): a free revolving wing is refused
// naming both keys.
TEST(ConfigOverrides, FreeFlightNeedsTheFlappingModel) {
  const Config ok = parse_config(kFile, kSource, {"body.free=true", "body.Fr=2.5"});
  EXPECT_TRUE(ok.body.free);
  EXPECT_EQ(ok.body.Fr, 2.5);
  try {
    parse_config(kFile, kSource, {"body.free=true", "case.model=\"revolving\""});
    FAIL() << "a free revolving wing was accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "body.free")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "case.model = \"flapping\"")) << e.what();
  }
}

TEST(ConfigOverrides, BareStrings) {
  const Config c = parse_config(kFile, kSource,
                                {"case.model=none", "output.dir=runs/re200 a", "case.name=2024",
                                 "boundary.y=periodic", "lattice.precision=float"});
  EXPECT_EQ(c.case_.model, Model::none);
  EXPECT_EQ(c.output.dir, "runs/re200 a");
  EXPECT_EQ(c.case_.name, "2024");  // a string key keeps the text, not the integer
  EXPECT_EQ(c.boundary.kind[1], BoundaryKind::periodic);
  EXPECT_EQ(c.lattice.precision, Precision::float_);
}

TEST(ConfigOverrides, LaterOverrideWinsAndNewSectionIsCreated) {
  const Config c = parse_config(kFile, kSource, {"flow.Re=200", "flow.Re=300", "ib.iterations=2"});
  EXPECT_EQ(c.flow.Re, 300.0);
  EXPECT_EQ(c.ib.iterations, 2);
}

TEST(ConfigOverrides, ValidatedLikeFileValues) {
  const std::string msg = error_of(kFile, {"flow.Re=-3"});
  EXPECT_TRUE(Contains(msg, "--set flow.Re=-3"));
  EXPECT_TRUE(Contains(msg, "flow.Re = -3: must be a number > 0"));
  EXPECT_TRUE(Contains(error_of(kFile, {"grid.L_cells=twenty"}),
                       "grid.L_cells = \"twenty\": wrong type, expected an integer"));
  EXPECT_TRUE(Contains(error_of(kFile, {"case.model=bird"}),
                       "case.model = \"bird\": must be one of revolving, flapping"));
  EXPECT_TRUE(Contains(error_of(kFile, {"parallel.ranks=[1,1]"}),
                       "parallel.ranks = [1, 1]: must be an array of 3 integers"));
  EXPECT_TRUE(Contains(error_of(kFile, {"flow.initial=taylor_green"}),
                       "--set flow.initial=taylor_green): flow.initial = \"taylor_green\""));
}

TEST(ConfigOverrides, Malformed) {
  for (const char* bad : {"flowRe=200", "flow.Re", "=3", ".Re=3", "flow.=3", ""}) {
    SCOPED_TRACE(bad);
    const std::string msg = error_of(kFile, {bad});
    EXPECT_TRUE(Contains(msg, "--set " + std::string(bad) + ")"));
    EXPECT_TRUE(Contains(msg, "malformed override"));
  }
}

TEST(ConfigOverrides, UnknownKey) {
  const std::string msg = error_of(kFile, {"flow.Reynolds=200"});
  EXPECT_TRUE(Contains(msg, "--set flow.Reynolds=200"));
  EXPECT_TRUE(Contains(msg, "flow.Reynolds: unknown key in section [flow]"));
  EXPECT_TRUE(Contains(error_of(kFile, {"flwo.Re=200"}), "flwo: unknown section"));
}

// ---- load_config --------------------------------------------------------------------------

TEST(LoadConfig, ReadsFileAndAppliesOverrides) {
  const std::string path = ::testing::TempDir() + "winglbm_test_io_config.toml";
  {
    std::ofstream out(path);
    out << kFile;
  }
  const Config c = load_config(path, {"flow.Re=250"});
  EXPECT_EQ(c.flow.Re, 250.0);
  EXPECT_EQ(c.case_.model, Model::flapping);
  {
    std::ofstream out(path);
    out << "[flow]\nRe = -3\n";
  }
  try {
    load_config(path);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": flow.Re = -3: must be a number > 0");
  }
  std::remove(path.c_str());
}

TEST(LoadConfig, EmptyFileIsConfigError) {
  // Every key has a default, but a file with none (empty, blank, comments only) is a mistake.
  const std::string path = ::testing::TempDir() + "winglbm_test_io_config_empty.toml";
  for (const char* text : {"", "\n  \n", "# only a comment\n"}) {
    std::ofstream(path) << text;
    try {
      load_config(path);
      ADD_FAILURE() << "no ConfigError for '" << text << "'";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(Contains(e.what(), path + ": the configuration file is empty")) << e.what();
    }
  }
  std::remove(path.c_str());
}

// toml11 saturates integers beyond 64 bits instead of refusing them: such a value is refused.
TEST(ParseConfig, IntegerBeyondSixtyFourBitsIsRefused) {
  const std::string msg =
      error_of("[output]\nfields_every_periods = 1000000000000000000000000000000\n");
  EXPECT_TRUE(Contains(msg,
                       "output.fields_every_periods = 9223372036854775807 or more: an "
                       "integer beyond the 64 bits of a TOML integer"))
      << msg;
  EXPECT_TRUE(Contains(error_of("[flow]\nRe = -99999999999999999999\n"), "flow.Re = "));
  EXPECT_TRUE(Contains(error_of("[parallel]\nranks = [1, 1, 99999999999999999999]\n"),
                       "parallel.ranks = 9223372036854775807 or more"));
}

TEST(LoadConfig, MissingFileIsConfigError) {
  try {
    load_config("/nonexistent/winglbm.toml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "/nonexistent/winglbm.toml: cannot open"));
  }
  EXPECT_THROW(load_config(::testing::TempDir()), ConfigError);
}

// ---- derive -------------------------------------------------------------------------------

// The paper's Table 1 (Suzuki & Yoshino) is the independent reference here: the paper's
// tip speeds (3 decimals) and relaxation times (4 decimals) were computed by its authors,
// not from this code's formulas.
struct Table1Row {
  double Re;
  int L;
  int T;
  double U_tip;
  double tau;
};

TEST(Derive, RevolvingMatchesPaperTable1) {
  const Table1Row rows[] = {{50, 40, 6000, 0.042, 0.6005},  {100, 40, 6000, 0.042, 0.5503},
                            {200, 40, 6000, 0.042, 0.5251}, {300, 50, 6000, 0.052, 0.5262},
                            {500, 60, 6000, 0.063, 0.5226}, {1000, 120, 12000, 0.063, 0.5226}};
  for (const auto& row : rows) {
    SCOPED_TRACE("Re = " + std::to_string(row.Re));
    Config c;
    c.case_.model = Model::revolving;
    c.flow.Re = row.Re;
    c.grid.L_cells = row.L;
    c.time.period_steps = row.T;
    const Derived d = derive(c);
    EXPECT_NEAR(d.U_ref, row.U_tip, 0.0005);
    EXPECT_NEAR(d.tau_fine, row.tau, 0.00005);
    EXPECT_TRUE(d.warnings.empty());
  }
}

TEST(Derive, FlappingMatchesPaperTable1) {
  // Re = 300 is left out of the tau check: the paper prints 0.5139, but its own L, T and U_tip
  // give 0.5131 (half the revolving 0.0262 excess, as in every other row); a misprint.
  const Table1Row rows[] = {{50, 40, 6000, 0.021, 0.5503},  {100, 40, 6000, 0.021, 0.5251},
                            {200, 40, 6000, 0.021, 0.5126}, {300, 50, 6000, 0.026, 0.0},
                            {500, 60, 6000, 0.031, 0.5113}, {1000, 120, 12000, 0.031, 0.5113}};
  for (const auto& row : rows) {
    SCOPED_TRACE("Re = " + std::to_string(row.Re));
    Config c;
    c.case_.model = Model::flapping;
    c.flapping.theta_m_deg = 45.0;
    c.flow.Re = row.Re;
    c.grid.L_cells = row.L;
    c.time.period_steps = row.T;
    const Derived d = derive(c);
    EXPECT_NEAR(d.U_ref, row.U_tip, 0.0005);
    if (row.tau > 0.0) {
      EXPECT_NEAR(d.tau_fine, row.tau, 0.00005);
    }
  }
}

TEST(Derive, CoarseTauMachAndSteps) {
  Config c;
  c.flow.Re = 100;
  c.grid.L_cells = 40;
  c.time.period_steps = 6000;
  c.time.periods = 2.5;
  const Derived d = derive(c);
  const double pi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(d.U_ref, 2 * pi * 40 / 6000);
  EXPECT_DOUBLE_EQ(d.nu, d.U_ref * 40 / 100);
  EXPECT_DOUBLE_EQ(d.tau_coarse - 0.5, (d.tau_fine - 0.5) / 2);
  EXPECT_DOUBLE_EQ(d.mach, d.U_ref * std::sqrt(3.0));
  EXPECT_EQ(d.total_steps, 15000);
  c.case_.model = Model::translating;
  EXPECT_DOUBLE_EQ(derive(c).U_ref, 2 * pi * 40 / 6000);
  c.case_.model = Model::none;
  EXPECT_DOUBLE_EQ(derive(c).U_ref, 2 * pi * 40 / 6000);
}

// Field files are written at every output.fields_every_periods and at each output.fields_at
// time whose step (run.cpp: the first step reaching round(t/T * T)) lies within the run; t = 0
// is the initial state, which no step reaches.
TEST(Derive, WritesFieldFilesFromEitherKey) {
  Config c;
  c.time.period_steps = 6000;
  c.time.periods = 2.0;  // 12,000 steps
  c.output.fields_every_periods = 0.0;
  EXPECT_FALSE(derive(c).writes_field_files);
  c.output.fields_at = {0.0, 2.5};  // the start and after the end: none written
  EXPECT_FALSE(derive(c).writes_field_files);
  c.output.fields_at = {2.5, 2.0};  // t/T = 2 is the last step
  EXPECT_TRUE(derive(c).writes_field_files);
  c.output.fields_at.clear();
  c.output.fields_every_periods = 0.5;
  EXPECT_TRUE(derive(c).writes_field_files);
}

TEST(Derive, TauAtOneHalfIsRefused) {
  Config c;
  c.flow.Re = 1e15;
  c.grid.L_cells = 40;
  c.time.period_steps = 6000;
  const std::string msg = derive_error_of(c);
  EXPECT_TRUE(Contains(msg, "flow.Re = 1e+15"));
  EXPECT_TRUE(Contains(msg, "time.period_steps = 6000"));
  EXPECT_TRUE(Contains(msg, "tau_fine = 0.5"));
}

TEST(Derive, MachAboveLimitIsRefused) {
  Config c;
  c.grid.L_cells = 40;
  c.time.period_steps = 100;  // U_ref = 2.5, Mach 4.35
  const std::string msg = derive_error_of(c);
  EXPECT_TRUE(Contains(msg, "time.period_steps = 100"));
  EXPECT_TRUE(Contains(msg, "grid.L_cells = 40"));
  EXPECT_TRUE(Contains(msg, "Mach number 4.353"));
  EXPECT_TRUE(Contains(msg, "limit 0.3"));
  EXPECT_TRUE(Contains(msg, "increase time.period_steps to at least 1452"));
  c.time.period_steps = 1452;  // the suggested fix does pass
  EXPECT_NO_THROW(derive(c));
}

TEST(Derive, MachAboveWarningLevelWarns) {
  Config c;
  c.grid.L_cells = 40;
  c.time.period_steps = 2000;  // U_ref = 0.126, Mach 0.218
  const Derived d = derive(c);
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_TRUE(Contains(d.warnings[0], "Mach number 0.2177"));
  EXPECT_TRUE(Contains(d.warnings[0], "0.15"));
  EXPECT_TRUE(Contains(d.warnings[0], "time.period_steps"));
  c.time.period_steps = 3000;  // Mach 0.145
  EXPECT_TRUE(derive(c).warnings.empty());
}

TEST(Derive, TooFewStepsIsRefused) {
  Config c;
  c.time.period_steps = 1000;
  c.time.periods = 1e-4;
  EXPECT_TRUE(Contains(derive_error_of(c), "time.periods = 0.0001"));
  c.time.periods = 6e-4;  // 0.6 steps round to one
  EXPECT_EQ(derive(c).total_steps, 1);
}

// ---- the falling sphere ---------------------------------------------------------------------

TEST(ConfigSphere, KeysAreReadAndCheckedAgainstEachOther) {
  const Config c = parse_config(R"(
[case]
model = "sphere"
[grid]
fine_L = 0
[sphere]
diameter_cells = 8
density_ratio = 1.5
retraction_cells = 0.75
galileo = 28.5
gravity_lattice = 4e-4
box_D = [5, 8, 5.5]
start_D = [2.5, 6, 2.75]
)",
                                kSource);
  EXPECT_EQ(c.case_.model, Model::sphere);
  EXPECT_EQ(c.sphere.box_D, (std::array<double, 3>{5, 8, 5.5}));
  EXPECT_EQ(c.sphere.retraction_cells, 0.75);
  const std::string sphere = "[case]\nmodel = \"sphere\"\n[grid]\nfine_L = 0\n";
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\ndensity_ratio = 1.1\n"),
                       "sphere.density_ratio = 1.1: must be a number in [1.2, 1000000]"));
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\ndiameter_cells = 8\nretraction_cells = 2\n"),
                       "sphere.retraction_cells = 2: must be a number in [0, "
                       "sphere.diameter_cells / 4) = [0, 2)"));
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\ngalileo = 0\n"),
                       "sphere.galileo = 0: must be a number in (0, 100000]"));
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\ngravity_lattice = 0.1\n"),
                       "sphere.gravity_lattice = 0.1: must be a number in (0, 0.01]"));
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\ndiameter_cells = 8\nbox_D = [5, 8.01, 5]\n"),
                       "sphere.box_D = [5.0, 8.01, 5.0]: each component must be >= 2 and make "
                       "box_D * diameter_cells a whole number of cells"));
  EXPECT_TRUE(Contains(error_of(sphere + "[sphere]\nbox_D = [6, 12, 6]\nstart_D = [3, 11.9, 3]\n"),
                       "sphere.start_D = [3.0, 11.9, 3.0]: component y must lie in [0.75, 11.25]"));
  // A periodic axis lets the sphere start anywhere along it.
  EXPECT_NO_THROW(parse_config(
      sphere + "[sphere]\nstart_D = [0, 9, 3]\n[boundary]\nx = \"periodic\"\n", kSource));
  EXPECT_TRUE(Contains(error_of("[case]\nmodel = \"sphere\"\n"),
                       "grid.fine_L = 3: must be 0 with case.model = \"sphere\""));
}

TEST(Derive, SphereViscosityFromTheGalileoNumber) {
  Config c;
  c.case_.model = Model::sphere;
  c.grid.fine_L = 0;
  c.sphere.diameter_cells = 12;
  c.sphere.density_ratio = 1.5;
  c.sphere.galileo = 28.54;
  c.sphere.gravity_lattice = 5.43e-4;
  const Derived d = derive(c);
  const double u_g = std::sqrt(0.5 * 5.43e-4 * 12);  // U_g = sqrt((rho_p/rho_f - 1) g D)
  EXPECT_DOUBLE_EQ(d.U_ref, u_g);
  EXPECT_DOUBLE_EQ(d.nu, u_g * 12 / 28.54);
  c.sphere.gravity_lattice = 1e-2;
  c.sphere.density_ratio = 1000;
  EXPECT_TRUE(Contains(derive_error_of(c), "lower sphere.gravity_lattice"));
}

}  // namespace
}  // namespace winglbm
