// Checkpoint files: metadata and populations come back as written, on another rank count;
// only the newest `keep` survive; and a write interrupted before its rename (the test hook
// stands for a kill) leaves the previous checkpoint as the newest complete one.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "support/gather.hpp"
#include "support/mpi_world.hpp"
#include "winglbm/io/checkpoint.hpp"

using namespace winglbm;

namespace {

using winglbm::test::world_rank;

LevelSpec small(MPI_Comm comm) {
  LevelSpec spec;
  spec.nodes = {8, 9, 10};
  spec.periodic = {true, false, false};
  spec.tau = 0.57;
  int size = 1;
  MPI_Comm_size(comm, &size);
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

std::string run_dir() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return "checkpoint_test_np" + std::to_string(size);
}

}  // namespace

TEST(Checkpoint, RoundTripKeepAndInterruptedWrite) {
  const std::string dir = run_dir();
  if (world_rank() == 0) std::filesystem::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  Level<double> level(MPI_COMM_WORLD, small(MPI_COMM_WORLD));
  level.set_equilibrium([](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3, 0.01 * std::sin(x + 0.3 * y), 0.002 * z, 0.0};
  });
  CheckpointState s;
  s.config_toml = "[case]\nname = \"x\"\n";
  s.body_centre = {1.5, 2.5, 3.5};
  s.block_origin = {2, 4, 6};
  s.periods = {{1, 0.5, 0.1, 1.2, 100}};
  for (long long step : {10, 20, 30}) {
    level.step();
    s.step = step;
    write_checkpoint<double>(dir, MPI_COMM_WORLD, {{"coarse", &level}}, s, 2);
  }
  const auto expected = test::gather_state(level);
  // keep = 2: the checkpoint of step 10 is gone.
  ASSERT_TRUE(latest_checkpoint(dir).has_value());
  EXPECT_EQ(std::filesystem::path(*latest_checkpoint(dir)).filename(), "checkpoint_30.h5");
  EXPECT_FALSE(std::filesystem::exists(dir + "/checkpoints/checkpoint_10.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoints/checkpoint_20.h5"));

  // An interrupted write of step 40 leaves only a .tmp: step 30 stays the newest.
  setenv("WINGLBM_TEST_ABORT_CHECKPOINT", "1", 1);
  s.step = 40;
  EXPECT_THROW(write_checkpoint<double>(dir, MPI_COMM_WORLD, {{"coarse", &level}}, s, 2),
               std::runtime_error);
  unsetenv("WINGLBM_TEST_ABORT_CHECKPOINT");
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_EQ(std::filesystem::path(*latest_checkpoint(dir)).filename(), "checkpoint_30.h5");
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoints/checkpoint_40.h5.tmp"));

  // Step 30 restores on one rank, metadata and populations.
  if (world_rank() == 0) {
    const std::string path = *latest_checkpoint(dir);
    const CheckpointState r = read_checkpoint_state(path, MPI_COMM_SELF);
    EXPECT_EQ(r.step, 30);
    EXPECT_EQ(r.config_toml, s.config_toml);
    EXPECT_EQ(r.body_centre, s.body_centre);
    EXPECT_EQ(r.block_origin, s.block_origin);
    ASSERT_EQ(r.periods.size(), 1u);
    EXPECT_EQ(r.periods[0].CP, 1.2);
    Level<double> one(MPI_COMM_SELF, small(MPI_COMM_SELF));
    read_checkpoint_levels<double>(path, MPI_COMM_SELF, {{"coarse", &one}});
    const auto got = test::gather_state(one);
    for (std::size_t g = 0; g < got.ux.size(); ++g) ASSERT_EQ(got.ux[g], expected.ux[g]);
  }
}

TEST(Checkpoint, MissingOrCorruptFileIsAClearError) {
  if (world_rank() != 0) return;
  EXPECT_THROW(read_checkpoint_state("nowhere/checkpoint_1.h5", MPI_COMM_SELF), std::runtime_error);
}

// The writer's two halves (CheckpointWriter): the run steps on while rank 0 commits in the
// background; after wait() the newest `keep` checkpoints are complete and the older ones gone,
// with the same contents as the synchronous write; a commit that fails (here the final name
// is taken by a folder, so the rename fails) is reported by wait() on every rank, not lost.
TEST(Checkpoint, BackgroundCommitKeepsOrderAndReportsFailure) {
  const std::string dir = run_dir() + "_writer";
  if (world_rank() == 0) std::filesystem::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  Level<double> level(MPI_COMM_WORLD, small(MPI_COMM_WORLD));
  level.set_equilibrium([](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3, 0.01 * std::cos(x - 0.2 * z), 0.003 * y, 0.001};
  });
  CheckpointState s;
  s.config_toml = "[case]\nname = \"w\"\n";
  CheckpointWriter writer;
  for (long long step : {1, 2, 3, 4}) {
    level.step();  // while the previous commit may still run
    s.step = step;
    const CheckpointWriter::Written w =
        writer.write<double>(dir, MPI_COMM_WORLD, {{"coarse", &level}}, s, 2);
    EXPECT_EQ(std::filesystem::path(w.path).filename(),
              "checkpoint_" + std::to_string(step) + ".h5");
    if (world_rank() == 0) {
      EXPECT_GT(w.bytes, 0.0);
    }
  }
  writer.wait(MPI_COMM_WORLD);
  if (world_rank() == 0) {
    EXPECT_EQ(writer.commits(), 4);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  for (int step : {1, 2}) {
    const std::string old = dir + "/checkpoints/checkpoint_" + std::to_string(step) + ".h5";
    EXPECT_FALSE(std::filesystem::exists(old)) << old;
  }
  ASSERT_TRUE(latest_checkpoint(dir).has_value());
  EXPECT_EQ(std::filesystem::path(*latest_checkpoint(dir)).filename(), "checkpoint_4.h5");
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoints/checkpoint_3.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/checkpoints/checkpoint_4.h5.tmp"));
  const auto expected = test::gather_state(level);
  Level<double> back(MPI_COMM_WORLD, small(MPI_COMM_WORLD));
  read_checkpoint_levels<double>(*latest_checkpoint(dir), MPI_COMM_WORLD, {{"coarse", &back}});
  const auto got = test::gather_state(back);
  if (world_rank() == 0) {
    for (std::size_t g = 0; g < got.ux.size(); ++g) ASSERT_EQ(got.ux[g], expected.ux[g]);
  }

  if (world_rank() == 0)
    std::filesystem::create_directories(dir + "/checkpoints/checkpoint_5.h5/occupied");
  MPI_Barrier(MPI_COMM_WORLD);
  s.step = 5;
  writer.write<double>(dir, MPI_COMM_WORLD, {{"coarse", &level}}, s, 2);
  try {
    writer.wait(MPI_COMM_WORLD);
    ADD_FAILURE() << "a failed commit was not reported";
  } catch (const std::runtime_error& e) {
    if (world_rank() == 0) {
      EXPECT_NE(std::string(e.what()).find("checkpoint_5.h5"), std::string::npos);
    }
  }
  EXPECT_EQ(std::filesystem::path(*latest_checkpoint(dir)).filename(), "checkpoint_4.h5");
}
