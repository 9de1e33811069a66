// Restart compatibility: the keys a restart may change, and a clear error naming the key for
// one it may not.
#include <gtest/gtest.h>

#include "winglbm/io/restart_check.hpp"

using namespace winglbm;

TEST(RestartCheck, CadencePeriodsAndRanksMayChange) {
  Config a, b;
  b.time.periods = 20;
  b.output.dir = "elsewhere";
  b.output.checkpoint_every_steps = 777;
  b.parallel.ranks = {2, 1, 1};
  EXPECT_NO_THROW(check_restart_compatible(a, b));
}

TEST(RestartCheck, PhysicsMayNotChange) {
  Config a;
  Config b = a;
  b.flow.Re = 200;
  try {
    check_restart_compatible(a, b);
    FAIL() << "a change of Re must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("flow.Re"), std::string::npos) << e.what();
  }
  Config c = a;
  c.revolving.alpha_deg = 30;
  EXPECT_THROW(check_restart_compatible(a, c), ConfigError);
  Config d = a;
  d.grid.L_cells = 24;
  EXPECT_THROW(check_restart_compatible(a, d), ConfigError);
}
