// Level::step's PlaneWork (lbm/level.hpp): work that the in-place sweep does on its planes in
// passing, which the two-level grid uses to write the fine block's interface layer while its
// lines are in the cache. The promise is checked against its definition, on every rank grid of
// 1 to 4 ranks, with walls, periodic faces, with and without a body force, even and odd steps:
//  * before(z) comes while plane z still holds the state at the start of the step (every
//    population of its nodes, read where that state lies, equal to a copy taken before the
//    step), and done(z_lo, z_hi, at) once its nodes hold the state at the end (read at `at`,
//    equal to what they hold after the step); each plane once in each;
//  * so writing a plane's nodes in before() is the same as writing them before the step, and
//    writing them in done() the same as after it: a level whose hooks change some nodes ends
//    bitwise where a level changed the same way before and after a plain step() ends;
//  * done() comes behind the sweep (before the step's last before()) where the level says it
//    can: no body force, no rank, wall or period along x or y.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/gather.hpp"
#include "support/level_cases.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/lbm/level.hpp"

using namespace winglbm;

namespace {

using Case = test::LevelCase;

template <class T>
T& value(Level<T>& level, const PopulationSlots& at, int i, int x, int y, int z) {
  return level.populations().component(0)[at.at[i] + level.populations().index(x, y, z)];
}

// The nodes some hook changes: those on global planes x, y or z = 1 (a layer like the fine
// block's interface layer, one node in from the walls so that it is fluid everywhere).
bool changed(const Decomposition& d, int x, int y, int z) {
  return d.box.lo[0] + x == 1 || d.box.lo[1] + y == 1 || d.box.lo[2] + z == 1;
}

// The change: a blend towards a population of the node's own (any function of the node's
// values would do; this one keeps them near equilibrium).
template <class T>
void change_node(Level<T>& level, const PopulationSlots& at, int x, int y, int z, double by) {
  const T f0 = value(level, at, 0, x, y, z);
  for (int i = 0; i < d3q15::Q; ++i) {
    T& f = value(level, at, i, x, y, z);
    f = T(f * (1 - by) + by * d3q15::E[i] / d3q15::E[0] * f0);
  }
}

template <class T>
void change_planes(Level<T>& level, const PopulationSlots& at, int z_lo, int z_hi, double by) {
  const Index3 n = level.populations().interior();
  for (int z = z_lo; z < z_hi; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x)
        if (changed(level.decomposition(), x, y, z)) change_node(level, at, x, y, z, by);
}

template <class T>
void check_case(const Case& c, bool body_force) {
  const int rank = test::world_rank();
  for (const Index3& grid : test::rank_grids(test::world_size())) {
    const std::string where = c.name + (body_force ? ", body force" : "") + ", rank grid " +
                              std::to_string(grid[0]) + "x" + std::to_string(grid[1]) + "x" +
                              std::to_string(grid[2]);
    LevelSpec spec = test::level_case_spec(c, grid, Streaming::aa);
    if (!body_force) spec.body_force = {0, 0, 0};
    if (c.name == "no x or y walls")  // the faces of a fine block: interfaces
      spec.interface_face[0] = spec.interface_face[1] = {true, true};
    Level<T> level(MPI_COMM_WORLD, spec), reference(MPI_COMM_WORLD, spec);
    test::set_wavy_state(level);
    test::set_wavy_state(reference);
    const Index3 n = level.populations().interior();
    const std::size_t plane = std::size_t(n[0]) * n[1] * d3q15::Q;
    // Behind the sweep where planes_done_behind_sweep allows it (level.hpp's PlaneWork), seen
    // as a done() before the last before() where a rank has six planes or more (with four, a
    // rank between two others sweeps its two halo planes first and the other two after).
    const bool behind_expected =
        !body_force && grid[0] == 1 && grid[1] == 1 && c.name == "no x or y walls" && n[2] >= 6;
    for (int step = 1; step <= 4; ++step) {
      const PopulationSlots at_start = level.slots();
      std::vector<T> start(plane * n[2]), end_seen(plane * n[2]);
      auto copy_plane = [&](Level<T>& from, std::vector<T>& to, const PopulationSlots& at, int z) {
        std::size_t k = plane * z;
        for (int y = 0; y < n[1]; ++y)
          for (int x = 0; x < n[0]; ++x)
            for (int i = 0; i < d3q15::Q; ++i) to[k++] = value(from, at, i, x, y, z);
      };
      for (int z = 0; z < n[2]; ++z) copy_plane(level, start, at_start, z);
      std::vector<int> befores(n[2], 0), dones(n[2], 0);
      std::size_t start_differing = 0;
      int done_before_last = 0, befores_left = n[2];
      PlaneWork work;
      work.before = [&](int z) {
        ++befores[z];
        --befores_left;
        std::vector<T> now(plane * n[2]);
        copy_plane(level, now, at_start, z);
        start_differing += std::memcmp(&now[plane * z], &start[plane * z], plane * sizeof(T)) != 0;
        change_planes(level, at_start, z, z + 1, 0.25);
      };
      work.done = [&](int z_lo, int z_hi, const PopulationSlots& at) {
        for (int z = z_lo; z < z_hi; ++z) {
          ++dones[z];
          if (befores_left > 0) ++done_before_last;
          copy_plane(level, end_seen, at, z);
        }
        change_planes(level, at, z_lo, z_hi, 0.5);
      };
      level.step({}, nullptr, &work);
      for (int z = 0; z < n[2]; ++z) {
        EXPECT_EQ(befores[z], 1) << where << ", step " << step << ", plane " << z;
        EXPECT_EQ(dones[z], 1) << where << ", step " << step << ", plane " << z;
      }
      EXPECT_EQ(start_differing, 0u) << where << ", step " << step << ": before() too late";
      // The reference: the same changes before and after a plain step. Between them its state
      // at the end of the step is what done() must have seen.
      change_planes(reference, reference.slots(), 0, n[2], 0.25);
      reference.step();
      std::vector<T> end(plane * n[2]);
      for (int z = 0; z < n[2]; ++z) copy_plane(reference, end, reference.slots(), z);
      EXPECT_EQ(std::memcmp(end.data(), end_seen.data(), end.size() * sizeof(T)), 0)
          << where << ", step " << step << ": done() too early";
      change_planes(reference, reference.slots(), 0, n[2], 0.5);
      const auto a = test::gather_populations(level), b = test::gather_populations(reference);
      if (rank == 0) {
        EXPECT_EQ(test::bitwise_differing(a, b), 0u)
            << where << ", step " << step << ": the hooks' changes are not before / after";
      }
      if (behind_expected) {
        EXPECT_GT(done_before_last, 0) << where << ", step " << step << ": nothing behind";
      }
    }
  }
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all{
      // a fine block: walls or interfaces (here walls) on x and y, which keep it all at the end
      {"walls everywhere", {9, 10, 12}, {false, false, false}, CollisionKind::bgk},
      // no walls on x or y: done() behind the sweep on 1 and 2 or 4 ranks along z
      {"no x or y walls", {9, 8, 16}, {false, false, false}, CollisionKind::trt},
      {"z periodic", {10, 9, 16}, {false, false, true}, CollisionKind::mrt},
      {"periodic", {12, 10, 9}, {true, true, true}, CollisionKind::bgk},
      {"y split", {10, 17, 9}, {true, false, false}, CollisionKind::trt},
  };
  return all;
}

}  // namespace

TEST(LevelPlaneWork, BeforeAndDoneKeepTheirPromiseDouble) {
  for (const Case& c : cases())
    for (bool g : {false, true}) check_case<double>(c, g);
}

TEST(LevelPlaneWork, BeforeAndDoneKeepTheirPromiseFloat) {
  for (const Case& c : cases()) check_case<float>(c, false);
}

TEST(LevelPlaneWork, RefusedWithTwoArrays) {
  LevelSpec spec =
      test::level_case_spec(cases()[0], {1, 1, test::world_size()}, Streaming::two_array);
  Level<double> level(MPI_COMM_WORLD, spec);
  PlaneWork work;
  EXPECT_THROW(level.step({}, nullptr, &work), std::logic_error);
}
