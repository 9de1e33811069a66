// The point-to-point plans of the grid interface (parallel/index_exchange.hpp) and the
// transfers that carry values along them (parallel/population_transfer.hpp), on 1, 2 and 4
// ranks. References: for exchange_wanted, the lists each rank builds from a formula of
// (asker, owner), which the owner evaluates independently; for plan_wanted and
// PopulationTransfer, populations that are a known function of the global node and the
// direction, so that every received value can be checked against the function at the node
// the receiver asked for (repeats, a self message and nodes of every rank included).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <stdexcept>

#include "support/mpi_world.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/parallel/index_exchange.hpp"
#include "winglbm/parallel/population_transfer.hpp"

using namespace winglbm;
using test::world_rank;
using test::world_size;

namespace {

// What rank `asker` wants from rank `owner`: (asker + owner) % 3 + asker items, so that some
// lists are empty and the lengths differ in both directions.
std::vector<std::int64_t> list_from(int asker, int owner) {
  std::vector<std::int64_t> l;
  for (int k = 0; k < (asker + owner) % 3 + asker; ++k) l.push_back(1000 * asker + 10 * owner + k);
  return l;
}

double value(std::int64_t node, int i) { return 0.5 + i + 15.0 * double(node); }

struct Grid {
  Index3 global{10, 9, 8};
  Decomposition dec;
  Field<double> f;
  Grid()
      : dec(MPI_COMM_WORLD, global, {true, false, false},
            choose_rank_grid(world_size(), global, {0, 0, 0})),
        f(d3q15::Q, {dec.box.size(0), dec.box.size(1), dec.box.size(2)}) {
    for (int i = 0; i < d3q15::Q; ++i)
      for_each_node(Box{{0, 0, 0}, f.interior()}, [&](int x, int y, int z) {
        f(i, x, y, z) = value(flat(local_to_global({x, y, z})), i);
      });
  }
  Index3 local_to_global(const Index3& l) const {
    return {dec.box.lo[0] + l[0], dec.box.lo[1] + l[1], dec.box.lo[2] + l[2]};
  }
  std::int64_t flat(const Index3& g) const {
    return (std::int64_t(g[2]) * global[1] + g[1]) * global[0] + g[0];
  }
  Index3 node(std::int64_t item) const {
    return {int(item % global[0]), int(item / global[0] % global[1]),
            int(item / (std::int64_t(global[0]) * global[1]))};
  }
  int owner(std::int64_t item) const { return dec.owner_of(node(item)); }
  std::int64_t offset(std::int64_t item) const {
    const Index3 g = node(item);
    if (!dec.box.contains(g)) throw std::logic_error("asked for a node this rank does not own");
    return f.index(g[0] - dec.box.lo[0], g[1] - dec.box.lo[1], g[2] - dec.box.lo[2]);
  }
  // The nodes this rank asks for: a sparse pattern over the whole domain that differs per
  // rank, each item listed twice (plan_wanted keeps one).
  std::vector<std::int64_t> items() const {
    std::vector<std::int64_t> v;
    const std::int64_t n = std::int64_t(global[0]) * global[1] * global[2];
    for (std::int64_t g = n - 1; g >= 0; --g)
      if ((g * 7 + world_rank()) % 11 == 0) v.insert(v.end(), {g, g});
    return v;
  }
  WantedPlan plan() const {
    return plan_wanted(
        MPI_COMM_WORLD, items(), [&](std::int64_t g) { return owner(g); },
        [&](std::int64_t g) { return offset(g); });
  }
};

// Every value received along `plan` against value(node, i) of the node asked for.
int count_wrong(const WantedPlan& plan, const PopulationTransfer<double>& t,
                const std::function<double(std::int64_t, int)>& expected) {
  int wrong = 0;
  const int per_node = t.values_per_node();
  for (int r = 0; r < world_size(); ++r)
    for (std::int64_t item : plan.wanted[r]) {
      const std::int64_t k = t.first_node_from(r) + plan.index_in(r, item);
      for (int v = 0; v < per_node; ++v)
        if (t.received()[k * per_node + v] != expected(item, v)) ++wrong;
    }
  return wrong;
}

}  // namespace

TEST(ExchangeWanted, EachOwnerLearnsWhatEachAskerListed) {
  const int size = world_size(), me = world_rank();
  std::vector<std::vector<std::int64_t>> wanted(size);
  for (int r = 0; r < size; ++r) wanted[r] = list_from(me, r);
  const auto asked = exchange_wanted(MPI_COMM_WORLD, wanted);
  ASSERT_EQ(int(asked.size()), size);
  for (int r = 0; r < size; ++r) EXPECT_EQ(asked[r], list_from(r, me)) << "from rank " << r;
  EXPECT_THROW(exchange_wanted(MPI_COMM_WORLD, std::vector<std::vector<std::int64_t>>(size + 1)),
               std::invalid_argument);
}

TEST(PlanWanted, SortedOnceEachPerOwner) {
  const Grid grid;
  const WantedPlan plan = grid.plan();
  std::vector<std::int64_t> mine = grid.items();
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  std::int64_t total = 0;
  for (int r = 0; r < world_size(); ++r) {
    EXPECT_TRUE(std::is_sorted(plan.wanted[r].begin(), plan.wanted[r].end()));
    for (std::int64_t g : plan.wanted[r]) EXPECT_EQ(grid.owner(g), r);
    total += plan.recv_nodes()[r];
  }
  EXPECT_EQ(total, std::int64_t(mine.size()));
  EXPECT_THROW(plan.index_in(0, -5), std::logic_error);
}

TEST(PopulationTransfer, PostCarriesTheAskedPopulations) {
  const Grid grid;
  const WantedPlan plan = grid.plan();
  PopulationTransfer<double> t(MPI_COMM_WORLD, 7, plan.send_offsets, plan.recv_nodes());
  t.post(grid.f);
  t.wait();
  EXPECT_EQ(t.received_nodes(), std::int64_t(grid.items().size() / 2));
  EXPECT_EQ(count_wrong(plan, t, value), 0);
  // A second transfer along the same plan after the field changed carries the new values.
  Grid changed;
  for (int i = 0; i < d3q15::Q; ++i)
    for_each_node(Box{{0, 0, 0}, changed.f.interior()},
                  [&](int x, int y, int z) { changed.f(i, x, y, z) *= -2; });
  t.post(changed.f);
  t.wait();
  EXPECT_EQ(count_wrong(plan, t, [](std::int64_t g, int i) { return -2 * value(g, i); }), 0);
}

TEST(PopulationTransfer, PackingInPartsWithACustomPacker) {
  const Grid grid;
  const WantedPlan plan = grid.plan();
  // Two values per node: the sum of the populations and f_0.
  PopulationTransfer<double> t(MPI_COMM_WORLD, 8, plan.send_offsets, plan.recv_nodes(), 2);
  auto pack = [](const Field<double>& f, const std::int64_t* offsets, std::size_t count,
                 double* out) {
    for (std::size_t k = 0; k < count; ++k) {
      double s = 0;
      for (int i = 0; i < d3q15::Q; ++i) s += f.component(i)[offsets[k]];
      out[2 * k] = s;
      out[2 * k + 1] = f.component(0)[offsets[k]];
    }
  };
  auto expected = [](std::int64_t g, int v) {
    if (v == 1) return value(g, 0);
    double s = 0;
    for (int i = 0; i < d3q15::Q; ++i) s += value(g, i);
    return s;
  };
  t.begin_parts();
  const Index3 n = grid.f.interior();
  t.pack_until(grid.f, grid.f.index(0, 0, n[2] / 2), pack);  // the lower half of the box first
  t.finish_parts(grid.f, pack);
  t.wait();
  EXPECT_EQ(count_wrong(plan, t, expected), 0);
  EXPECT_THROW(t.post(grid.f), std::logic_error);  // post() sends 15 populations
}

TEST(PopulationTransfer, RejectsMalformedPlans) {
  const int size = world_size(), me = world_rank();
  std::vector<std::vector<std::int64_t>> offsets(size);
  std::vector<std::int64_t> recv(size, 0);
  EXPECT_THROW(PopulationTransfer<double>(MPI_COMM_WORLD, 9, offsets, {}), std::invalid_argument);
  offsets[me] = {5, 3};  // a self message of two nodes, not ascending
  EXPECT_THROW(PopulationTransfer<double>(MPI_COMM_WORLD, 9, offsets, recv), std::logic_error);
  recv[me] = 2;
  PopulationTransfer<double> t(MPI_COMM_WORLD, 9, offsets, recv);
  EXPECT_THROW(t.begin_parts(), std::logic_error);
}
