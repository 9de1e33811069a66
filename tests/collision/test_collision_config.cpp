// The [lattice] collision keys of the input file (io/config.hpp): their defaults (BGK, the
// paper's; Lambda 3/16), the round trip through to_toml, and errors that name the key and
// what is allowed.
#include <gtest/gtest.h>

#include <string>

#include "winglbm/io/config.hpp"

using namespace winglbm;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CollisionConfig, DefaultsAreThePapersBgk) {
  const Config c = parse_config("", "test.toml");
  EXPECT_EQ(c.lattice.collision.kind, CollisionKind::bgk);
  EXPECT_EQ(c.lattice.collision.trt_magic, 3.0 / 16);
  EXPECT_EQ(c.lattice.collision.bulk_viscosity_ratio, 10.0);
  EXPECT_EQ(c.lattice.collision.ghost_rate, 1.2);
  EXPECT_EQ(c.lattice.collision.energy_flux_rate, 1.6);
}

TEST(CollisionConfig, ReadAndWrittenBack) {
  const Config c = parse_config(
      "[lattice]\ncollision = \"mrt\"\ntrt_magic = 0.25\nbulk_viscosity_ratio = 30\n"
      "ghost_rate = 1.1\nenergy_flux_rate = 1.5\n",
      "test.toml");
  EXPECT_EQ(c.lattice.collision.kind, CollisionKind::mrt);
  EXPECT_EQ(c.lattice.collision.trt_magic, 0.25);
  EXPECT_EQ(c.lattice.collision.bulk_viscosity_ratio, 30.0);
  EXPECT_EQ(c.lattice.collision.ghost_rate, 1.1);
  EXPECT_EQ(c.lattice.collision.energy_flux_rate, 1.5);
  const Config back = parse_config(to_toml(c), "back.toml");
  EXPECT_TRUE(back.lattice.collision == c.lattice.collision);
  const Config t = parse_config("", "test.toml", {"lattice.collision=trt"});
  EXPECT_EQ(t.lattice.collision.kind, CollisionKind::trt);
  EXPECT_EQ(parse_config(to_toml(t), "back.toml").lattice.collision.kind, CollisionKind::trt);
}

TEST(CollisionConfig, ErrorsNameTheKeyAndTheAllowedValues) {
  EXPECT_NE(error_of("[lattice]\ncollision = \"lbgk\"\n")
                .find("lattice.collision = \"lbgk\": must be one of bgk, trt, mrt"),
            std::string::npos);
  EXPECT_NE(error_of("[lattice]\ncollision = 3\n").find("lattice.collision = 3: wrong type"),
            std::string::npos);
  EXPECT_NE(
      error_of("[lattice]\ntrt_magic = 0\n").find("lattice.trt_magic = 0: must be a number > 0"),
      std::string::npos);
  EXPECT_NE(error_of("[lattice]\nbulk_viscosity_ratio = -1\n")
                .find("lattice.bulk_viscosity_ratio = -1: must be a number > 0"),
            std::string::npos);
  EXPECT_NE(error_of("[lattice]\nghost_rate = 2.0\n")
                .find("lattice.ghost_rate = 2.0: must be a number in (0, 2)"),
            std::string::npos);
  EXPECT_NE(error_of("[lattice]\nenergy_flux_rate = 0\n")
                .find("lattice.energy_flux_rate = 0: must be a number in (0, 2)"),
            std::string::npos);
}
