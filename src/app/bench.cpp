// `winglbm bench`: the speed of one fused stream-collide sweep plus its halo exchange on a
// periodic cube split over all ranks, in million lattice updates per second.
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "winglbm/app/commands.hpp"
#include "winglbm/lbm/level.hpp"

namespace winglbm {

namespace {

template <class T>
double bench_level(const BenchOptions& o, MPI_Comm world, int rank, int size) {
  LevelSpec spec;
  spec.nodes = {o.cells, o.cells, o.cells};
  spec.periodic = {true, true, true};
  spec.tau = 0.6;
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  Level<T> level(world, spec);
  level.set_equilibrium([&](int x, int y, int z) {
    return d3q15::Moments{1.0 / 3, 0.01 * ((x * 7 + y * 3 + z) % 5) / 5.0, 0.0, 0.0};
  });
  for (int s = 0; s < o.warmup; ++s) level.step();
  // Best of several timed repeats, as STREAM (and so ../shared/tools/roofline) does: on a
  // shared machine the fastest repeat is the one least disturbed by other work.
  double seconds = 1e300;
  for (int r = 0; r < o.repeats; ++r) {
    MPI_Barrier(world);
    const double t0 = MPI_Wtime();
    for (int s = 0; s < o.steps; ++s) level.step();
    MPI_Barrier(world);
    double t = MPI_Wtime() - t0;
    MPI_Bcast(&t, 1, MPI_DOUBLE, 0, world);
    if (rank == 0)
      std::printf("bench: repeat %d: %.2f MLUPS\n", r + 1,
                  double(o.cells) * o.cells * o.cells * o.steps / t / 1e6);
    seconds = std::min(seconds, t);
  }
  const double updates = double(o.cells) * o.cells * o.cells * o.steps;
  if (rank == 0) {
    std::printf("bench: %d^3 periodic nodes, %d steps, %d ranks as %d x %d x %d, %s\n", o.cells,
                o.steps, size, spec.rank_grid[0], spec.rank_grid[1], spec.rank_grid[2],
                o.precision.c_str());
    std::printf("bench: best %.3f s, %.1f B moved per update (15 populations read + written)\n",
                seconds, 2.0 * d3q15::Q * sizeof(T));
  }
  return updates / seconds / 1e6;
}

}  // namespace

int bench_command(const BenchOptions& o, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);
  if (o.cells < 4 || o.steps < 1 || o.repeats < 1 ||
      (o.precision != "double" && o.precision != "float")) {
    if (rank == 0)
      std::fprintf(stderr,
                   "winglbm: error: bench needs --cells >= 4 (got %d), --steps >= 1 (got %d), "
                   "--repeat >= 1 (got %d), --precision double or float (got %s)\n",
                   o.cells, o.steps, o.repeats, o.precision.c_str());
    return 2;
  }
  double mlups = 0;
  try {
    mlups = o.precision == "double" ? bench_level<double>(o, world, rank, size)
                                    : bench_level<float>(o, world, rank, size);
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
  if (rank == 0) std::printf("mlups=%.2f\n", mlups);
  return 0;
}

}  // namespace winglbm
