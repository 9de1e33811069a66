// The run's choice of pairing its coarse steps (app/pair_choice.hpp), against a clock that the
// test advances by hand: each unit of two advances costs what the test says its mode costs, so
// the faster mode is known beforehand. always and never never measure; auto alternates the
// modes through a trial (4 units each here), then keeps the faster for the run (5 units here),
// then tries again; a discarded unit is not counted; and on several ranks the choice follows
// the slowest rank's means and is the same on every rank, whatever each rank measured.
#include <gtest/gtest.h>
#include <mpi.h>

#include <string>
#include <vector>

#include "winglbm/app/pair_choice.hpp"

using namespace winglbm;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// `units` units in a row, each costing `paired` or `single` seconds on this rank's clock;
// the modes chosen, in order ("P" or "S").
std::string drive(PairChoice& choice, double& clock, int units, double paired, double single) {
  std::string modes;
  for (int u = 0; u < units; ++u) {
    const bool pair = choice.begin(clock);
    modes += pair ? "P" : "S";
    clock += pair ? paired : single;
    choice.end(clock);
  }
  return modes;
}

}  // namespace

TEST(PairChoice, AlwaysAndNeverDoNotMeasure) {
  for (PairMode mode : {PairMode::always, PairMode::never}) {
    PairChoice choice(MPI_COMM_WORLD, mode, 4, 5);
    double clock = 0;
    const std::string modes = drive(choice, clock, 30, 1.0, 2.0);
    EXPECT_EQ(modes, std::string(30, mode == PairMode::always ? 'P' : 'S'));
    EXPECT_EQ(choice.trials(), 0);
  }
}

TEST(PairChoice, KeepsTheFasterModeBetweenTrials) {
  PairChoice choice(MPI_COMM_WORLD, PairMode::automatic, 4, 5);
  double clock = 0;
  // Paired faster: a trial of 8 units in turn, then 5 paired, then the next trial.
  EXPECT_EQ(drive(choice, clock, 8 + 5 + 8, 1.0, 1.5),
            "PSPSPSPS"
            "PPPPP"
            "PSPSPSPS");
  EXPECT_EQ(choice.trials(), 1);  // the second is judged at the next begin
  EXPECT_DOUBLE_EQ(choice.last_paired_seconds(), 1.0);
  EXPECT_DOUBLE_EQ(choice.last_single_seconds(), 1.5);
  // One at a time faster now: the second trial's verdict.
  EXPECT_EQ(drive(choice, clock, 5, 2.0, 1.5), "PPPPP");  // (its own trial measured 1.0)
  EXPECT_EQ(choice.trials(), 2);
  EXPECT_EQ(drive(choice, clock, 8 + 5, 2.0, 1.5),
            "PSPSPSPS"
            "SSSSS");
  EXPECT_EQ(choice.trials(), 3);
  EXPECT_DOUBLE_EQ(choice.last_paired_seconds(), 2.0);
  EXPECT_EQ(choice.chosen_paired_units(), 10);
  EXPECT_EQ(choice.chosen_single_units(), 5);
}

TEST(PairChoice, ADiscardedUnitIsNotCounted) {
  PairChoice choice(MPI_COMM_WORLD, PairMode::automatic, 2, 3);
  double clock = 0;
  // P (discarded, and very slow), then the trial P S P S.
  EXPECT_TRUE(choice.begin(clock));
  clock += 100;
  choice.discard();
  EXPECT_FALSE(choice.unit_open());
  EXPECT_EQ(drive(choice, clock, 4 + 3, 1.0, 1.5),
            "SPSP"
            "PPP");
  EXPECT_DOUBLE_EQ(choice.last_paired_seconds(), 1.0);
}

TEST(PairChoice, TheSlowestRankDecidesForAll) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  PairChoice choice(MPI_COMM_WORLD, PairMode::automatic, 4, 5);
  double clock = 0;
  // Rank 0 finds the pair faster (1.0 against 1.5); the last rank, if another, slower (2.0).
  const bool last = world_rank() == size - 1 && size > 1;
  const std::string modes = drive(choice, clock, 8 + 5, last ? 2.0 : 1.0, 1.5);
  const std::string expected = size > 1 ? "PSPSPSPS"
                                          "SSSSS"
                                        : "PSPSPSPS"
                                          "PPPPP";
  EXPECT_EQ(modes, expected) << "rank " << world_rank();
  EXPECT_DOUBLE_EQ(choice.last_paired_seconds(), size > 1 ? 2.0 : 1.0);
}
