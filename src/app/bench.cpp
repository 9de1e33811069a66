// `winglbm bench`: the speed of one fused stream-collide sweep plus its halo exchange on a
// periodic cube split over all ranks, in million lattice updates per second. With
// --fine-fraction, the speed of one two-level step (coarse step, two fine steps, interface
// and restriction) on the same cube, counted as (coarse nodes + 2 x fine nodes) updates per
// coarse step; beside it the same two levels stepped without their coupling (the interface's
// own cost) and one uniform level of as many updates per step (the multi-block overhead as
// the issue defines it, which also holds the kernel's dependence on box shapes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "winglbm/app/commands.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm {

namespace {

d3q15::Moments bench_flow(int x, int y, int z) {
  return d3q15::Moments{1.0 / 3, 0.01 * ((x * 7 + y * 3 + z) % 5) / 5.0, 0.0, 0.0};
}

// Best of several timed repeats, as STREAM (and so ../shared/tools/roofline) does: on a
// shared machine the fastest repeat is the one least disturbed by other work.
double best_seconds(const BenchOptions& o, MPI_Comm world, int rank, double updates_per_step,
                    const char* what, const std::function<void()>& step) {
  for (int s = 0; s < o.warmup; ++s) step();
  double seconds = 1e300;
  for (int r = 0; r < o.repeats; ++r) {
    MPI_Barrier(world);
    const double t0 = MPI_Wtime();
    for (int s = 0; s < o.steps; ++s) step();
    MPI_Barrier(world);
    double t = MPI_Wtime() - t0;
    MPI_Bcast(&t, 1, MPI_DOUBLE, 0, world);
    if (rank == 0)
      std::printf("bench: %s repeat %d: %.2f MLUPS\n", what, r + 1,
                  updates_per_step * o.steps / t / 1e6);
    seconds = std::min(seconds, t);
  }
  return seconds;
}

template <class T>
double bench_level(const BenchOptions& o, MPI_Comm world, int rank, int size, const Index3& n,
                   const char* what) {
  LevelSpec spec;
  spec.nodes = n;
  spec.periodic = {true, true, true};
  spec.tau = 0.6;
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<T> level(world, spec);
  level.set_equilibrium(bench_flow);
  const double updates = double(n[0]) * n[1] * n[2];
  const double seconds = best_seconds(o, world, rank, updates, what, [&] { level.step(); });
  if (rank == 0) {
    std::printf("bench: %s: %d x %d x %d periodic nodes, %d steps, %d ranks as %d x %d x %d, %s\n",
                what, n[0], n[1], n[2], o.steps, size, spec.rank_grid[0], spec.rank_grid[1],
                spec.rank_grid[2], o.precision.c_str());
    std::printf(
        "bench: %s: best %.3f s, %.1f B moved per update (15 populations read + "
        "written)\n",
        what, seconds, 2.0 * d3q15::Q * sizeof(T));
  }
  return updates * o.steps / seconds / 1e6;
}

template <class T>
double bench_two_level(const BenchOptions& o, MPI_Comm world, int rank, int size) {
  const int w = o.cells - o.cells % 2;
  const int d = std::max(8, 2 * int(std::lround(o.fine_fraction * w / 2)));
  const BlockGeometry block =
      place_block({w, w, w}, {true, true, true},
                  centred_origin({w / 2.0, w / 2.0, w / 2.0}, {d, d, d}), {d, d, d});
  TwoLevelGrid<T> grid(world, make_two_level_spec(block, 0.6, {0, 0, 0}, size));
  grid.set_equilibrium(bench_flow);
  const double updates = grid.updates_per_step();
  const double seconds = best_seconds(o, world, rank, updates, "two-level", [&] { grid.step(); });
  const double mlups = updates * o.steps / seconds / 1e6;
  if (rank == 0) {
    const auto& c = grid.spec().coarse;
    const auto& f = grid.spec().fine;
    std::printf(
        "bench: two-level: coarse %d^3 nodes (%d x %d x %d ranks), fine block %d^3 nodes "
        "(%d x %d x %d ranks), %.0f updates per coarse step, %d coarse steps, %s\n",
        c.nodes[0], c.rank_grid[0], c.rank_grid[1], c.rank_grid[2], f.nodes[0], f.rank_grid[0],
        f.rank_grid[1], f.rank_grid[2], updates, o.steps, o.precision.c_str());
    std::printf("bench: two-level: best %.3f s\n", seconds);
  }
  // The same two levels stepped without their coupling (coarse step + two fine steps): the
  // cost of the interface alone, free of the kernel's dependence on box shapes.
  const double sweeps = best_seconds(o, world, rank, updates, "uncoupled levels", [&] {
    grid.coarse().step();
    grid.fine().step();
    grid.fine().step();
  });
  if (rank == 0)
    std::printf(
        "bench: two-level step %.3f s vs its levels' sweeps alone %.3f s: interface "
        "(coupling) overhead %.1f %%\n",
        seconds, sweeps, 100.0 * (seconds / sweeps - 1));
  // One level with the same updates per step (a box of about as many nodes).
  const int m = int(std::lround(std::cbrt(updates)));
  const Index3 n{m, m, std::max(4, int(std::lround(updates / (double(m) * m))))};
  const double reference = bench_level<T>(o, world, rank, size, n, "one-level");
  if (rank == 0)
    std::printf(
        "bench: two-level %.2f MLUPS vs one level of the same updates %.2f MLUPS: "
        "multi-block overhead %.1f %%\n",
        mlups, reference, 100.0 * (reference / mlups - 1));
  return mlups;
}

}  // namespace

int bench_command(const BenchOptions& o, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);
  if (o.cells < 4 || o.steps < 1 || o.repeats < 1 ||
      (o.precision != "double" && o.precision != "float") || o.fine_fraction < 0 ||
      o.fine_fraction >= 1 || (o.fine_fraction > 0 && o.cells < 16)) {
    if (rank == 0)
      std::fprintf(stderr,
                   "winglbm: error: bench needs --cells >= 4 (>= 16 with --fine-fraction; got "
                   "%d), --steps >= 1 (got %d), --repeat >= 1 (got %d), --precision double or "
                   "float (got %s), --fine-fraction in [0, 1) (got %g)\n",
                   o.cells, o.steps, o.repeats, o.precision.c_str(), o.fine_fraction);
    return 2;
  }
  double mlups = 0;
  try {
    const Index3 cube{o.cells, o.cells, o.cells};
    if (o.fine_fraction > 0)
      mlups = o.precision == "double" ? bench_two_level<double>(o, world, rank, size)
                                      : bench_two_level<float>(o, world, rank, size);
    else
      mlups = o.precision == "double" ? bench_level<double>(o, world, rank, size, cube, "level")
                                      : bench_level<float>(o, world, rank, size, cube, "level");
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
  if (rank == 0) std::printf("mlups=%.2f\n", mlups);
  return 0;
}

}  // namespace winglbm
