// `winglbm bench`: the speed of one fused stream-collide sweep plus its halo exchange on a
// periodic cube split over all ranks, in million lattice updates per second. With
// --fine-fraction, the speed of one two-level step (coarse step, two fine steps, interface
// and restriction) on the same cube, counted as (coarse nodes + 2 x fine nodes) updates per
// coarse step; beside it the same two levels stepped without their coupling (the interface's
// own cost) and one uniform level of as many updates per step (the multi-block overhead as
// the issue defines it, which also holds the kernel's dependence on box shapes), timed in
// turn within each repeat, and where the two-level step spends its time, phase by phase.
// With --calibrate, both (the two-level step also with its coarse steps paired) on the ranks
// running, kept for check's time estimates. With --pair, two in-place steps in one pass
// (Level::step_pair, temporal blocking) against two steps, on the paper's coarse level's
// boundaries (walls in y and z, periodic x), in turn per repeat; with --pair and
// --fine-fraction, the two-level step with the coarse level's steps two per pass where the
// grid can (TwoLevelGrid::pair_next_two_steps, as `winglbm run` makes them), an even number
// of steps per repeat.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "winglbm/app/calibration.hpp"
#include "winglbm/app/commands.hpp"
#include "winglbm/collision/spec.hpp"
#include "winglbm/ib/multi_direct_forcing.hpp"
#include "winglbm/io/descriptions.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm {

namespace {

d3q15::Moments bench_flow(int x, int y, int z) {
  return d3q15::Moments{1.0 / 3, 0.01 * ((x * 7 + y * 3 + z) % 5) / 5.0, 0.0, 0.0};
}

// The collision operator of --collision (bgk, trt or mrt, with their default parameters).
CollisionSpec bench_collision(const BenchOptions& o) {
  CollisionSpec c;
  c.kind = o.collision == "mrt"   ? CollisionKind::mrt
           : o.collision == "trt" ? CollisionKind::trt
                                  : CollisionKind::bgk;
  return c;
}

// A periodic box of `n` nodes at tau = 0.6, split over `size` ranks.
LevelSpec periodic_box(const Index3& n, int size, const CollisionSpec& collision = {}) {
  LevelSpec spec;
  spec.collision = collision;
  spec.nodes = n;
  spec.periodic = {true, true, true};
  spec.tau = 0.6;
  spec.rank_grid = choose_rank_grid(size, spec.nodes, {0, 0, 0});
  return spec;
}

// Seconds of `steps` calls of `step` on all ranks (rank 0's clock, between barriers).
double timed(MPI_Comm world, int steps, const std::function<void()>& step) {
  MPI_Barrier(world);
  const double t0 = MPI_Wtime();
  for (int s = 0; s < steps; ++s) step();
  MPI_Barrier(world);
  double t = MPI_Wtime() - t0;
  MPI_Bcast(&t, 1, MPI_DOUBLE, 0, world);
  return t;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Seconds of the timed repeats: the best, as STREAM (and so ../shared/tools/roofline) reports
// (on a shared machine the fastest repeat is the one least disturbed by other work), and the
// median, the typical repeat (what --calibrate keeps for estimates of whole runs).
struct RepeatSeconds {
  double best = 1e300, median = 0;
};

RepeatSeconds repeat_seconds(const BenchOptions& o, MPI_Comm world, int rank,
                             double updates_per_step, const char* what,
                             const std::function<void()>& step) {
  for (int s = 0; s < o.warmup; ++s) step();
  RepeatSeconds out;
  std::vector<double> all;
  for (int r = 0; r < o.repeats; ++r) {
    const double t = timed(world, o.steps, step);
    if (rank == 0 && updates_per_step > 0)
      std::printf("bench: %s repeat %d: %.2f MLUPS\n", what, r + 1,
                  updates_per_step * o.steps / t / 1e6);
    else if (rank == 0)
      std::printf("bench: %s repeat %d: %.3f ms per call\n", what, r + 1, 1e3 * t / o.steps);
    out.best = std::min(out.best, t);
    all.push_back(t);
  }
  out.median = median(all);
  return out;
}

// MLUPS of the best and of the median repeat.
struct Mlups {
  double best = 0, median = 0;
};

// The two-level step one step at a time and, with --pair, with its coarse steps paired (both
// timed in turn within each repeat; zero when not timed).
struct TwoLevelMlups {
  Mlups stepwise, paired;
};

template <class T>
Mlups bench_level(const BenchOptions& o, MPI_Comm world, int rank, int size, const Index3& n,
                  const char* what) {
  LevelSpec spec = periodic_box(n, size, bench_collision(o));
  spec.streaming = o.streaming == "aa" ? Streaming::aa : Streaming::two_array;
  Level<T> level(world, spec);
  level.set_equilibrium(bench_flow);
  const double updates = double(n[0]) * n[1] * n[2];
  const RepeatSeconds t = repeat_seconds(o, world, rank, updates, what, [&] { level.step(); });
  const double seconds = t.best;
  if (rank == 0) {
    std::printf(
        "bench: %s: %d x %d x %d periodic nodes, %d steps, %d ranks as %d x %d x %d, %s, %s, "
        "%s\n",
        what, n[0], n[1], n[2], o.steps, size, spec.rank_grid[0], spec.rank_grid[1],
        spec.rank_grid[2], o.precision.c_str(), o.streaming.c_str(), o.collision.c_str());
    std::printf(
        "bench: %s: best %.3f s, %.1f B moved per update (15 populations read + "
        "written)\n",
        what, seconds, 2.0 * d3q15::Q * sizeof(T));
  }
  return {updates * o.steps / t.best / 1e6, updates * o.steps / t.median / 1e6};
}

// The two-level step against (a) its own levels stepped without the coupling and (b) one
// uniform level of as many updates per step. The three are timed in turn within each repeat,
// so that a change of the machine's load hits all three alike: on a shared machine the
// ratios of one repeat are steadier than ratios of best times taken minutes apart. The order
// is reversed every other repeat, so that a drift within a repeat (this host's bandwidth
// moves 2x within seconds) does not always favour the first mode.
template <class T>
TwoLevelMlups bench_two_level(const BenchOptions& options, MPI_Comm world, int rank, int size) {
  BenchOptions o = options;
  o.steps += o.pair ? o.steps % 2 : 0;  // paired: whole pairs per repeat
  const int w = o.cells - o.cells % 2;
  const int d = std::max(8, 2 * int(std::lround(o.fine_fraction * w / 2)));
  const BlockGeometry block =
      place_block({w, w, w}, {true, true, true},
                  centred_origin({w / 2.0, w / 2.0, w / 2.0}, {d, d, d}), {d, d, d});
  const Streaming streaming = o.streaming == "aa" ? Streaming::aa : Streaming::two_array;
  TwoLevelSpec spec =
      make_two_level_spec(block, 0.6, {0, 0, 0}, size, {0, 0, 0}, bench_collision(o));
  spec.coarse.streaming = spec.fine.streaming = streaming;
  TwoLevelGrid<T> grid(world, spec);
  grid.set_equilibrium(bench_flow);
  const double updates = grid.updates_per_step();

  // One level with the same updates per step (a box of about as many nodes).
  const int m = int(std::lround(std::cbrt(updates)));
  LevelSpec one = periodic_box({m, m, std::max(4, int(std::lround(updates / (double(m) * m))))},
                               size, bench_collision(o));
  one.streaming = streaming;
  Level<T> level(world, one);
  level.set_equilibrium(bench_flow);
  const double one_updates = double(one.nodes[0]) * one.nodes[1] * one.nodes[2];

  if (rank == 0) {
    const auto& c = grid.spec().coarse;
    const auto& f = grid.spec().fine;
    std::printf(
        "bench: two-level: coarse %d^3 nodes (%d x %d x %d ranks), fine block %d^3 nodes "
        "(%d x %d x %d ranks), %.0f updates per coarse step, %d coarse steps per repeat, %s, "
        "%s, %s%s\n",
        c.nodes[0], c.rank_grid[0], c.rank_grid[1], c.rank_grid[2], f.nodes[0], f.rank_grid[0],
        f.rank_grid[1], f.rank_grid[2], updates, o.steps, o.precision.c_str(), o.streaming.c_str(),
        o.collision.c_str(),
        o.pair ? "; also with its coarse steps paired, in turn (the one level one at a time)" : "");
    std::printf("bench: one level: %d x %d x %d periodic nodes (%d x %d x %d ranks)\n",
                one.nodes[0], one.nodes[1], one.nodes[2], one.rank_grid[0], one.rank_grid[1],
                one.rank_grid[2]);
  }
  auto two_level = [&] { grid.step(); };
  // Paired (--pair): asked every step, the grid pairs every other one, from the canonical
  // state; the repeats' steps are even (rounded up above), so no pair is open between them.
  auto two_level_paired = [&] {
    grid.pair_next_two_steps();
    grid.step();
  };
  // The same two levels stepped without their coupling (coarse step + two fine steps): the
  // cost of the interface alone, free of the kernel's dependence on box shapes. (Stepped
  // through coarse_for_update() it paid a restriction of every covered node each step.)
  auto uncoupled = [&] { grid.step_uncoupled(); };
  auto uniform = [&] { level.step(); };
  // Paired, the others too step in twos, so that each timed part starts from the canonical
  // coarse state with no pair open.
  const int twos = o.pair ? 2 : 1;
  for (int s = 0; s < o.warmup; ++s) {
    for (int k = 0; k < twos; ++k) two_level();
    for (int k = 0; k < twos && o.pair; ++k) two_level_paired();
    for (int k = 0; k < twos; ++k) uncoupled();
    uniform();
  }
  std::vector<double> coupling, multi_block, two_level_seconds, paired_overhead, paired_seconds;
  double best_two = 1e300, best_uncoupled = 1e300, best_one = 1e300, best_paired = 1e300;
  TwoLevelProfile best_profile;
  for (int r = 0; r < o.repeats; ++r) {
    TwoLevelProfile profile;
    double t2 = 0, tp = 0, tu = 0, t1 = 0;
    auto time_two_level = [&] {
      grid.set_profile(&profile);
      t2 = timed(world, o.steps, two_level);
      grid.set_profile(nullptr);
    };
    auto time_paired = [&] {
      if (o.pair) tp = timed(world, o.steps, two_level_paired);
    };
    // In turn, the order reversed every other repeat (A B C D, D C B A, ...): a drift of the
    // host's bandwidth within a repeat then favours no mode over the medians of the repeats.
    if (r % 2 == 0) {
      time_two_level();
      time_paired();
      tu = timed(world, o.steps, uncoupled);
      t1 = timed(world, o.steps, uniform);
    } else {
      t1 = timed(world, o.steps, uniform);
      tu = timed(world, o.steps, uncoupled);
      time_paired();
      time_two_level();
    }
    const double mlups2 = updates * o.steps / t2 / 1e6, mlups1 = one_updates * o.steps / t1 / 1e6;
    coupling.push_back(100.0 * (t2 / tu - 1));
    multi_block.push_back(100.0 * (mlups1 / mlups2 - 1));
    two_level_seconds.push_back(t2);
    if (t2 < best_two) best_profile = profile;
    best_two = std::min(best_two, t2);
    best_uncoupled = std::min(best_uncoupled, tu);
    best_one = std::min(best_one, t1);
    char paired_text[96] = "";
    if (o.pair) {
      const double mlups_p = updates * o.steps / tp / 1e6;
      paired_overhead.push_back(100.0 * (mlups1 / mlups_p - 1));
      paired_seconds.push_back(tp);
      best_paired = std::min(best_paired, tp);
      std::snprintf(paired_text, sizeof paired_text,
                    "; paired %.2f MLUPS, multi-block overhead %.1f %%", mlups_p,
                    paired_overhead.back());
    }
    if (rank == 0)
      std::printf(
          "bench: repeat %d: two-level %.2f MLUPS, uncoupled levels %.2f, one level %.2f: "
          "coupling overhead %.1f %%, multi-block overhead %.1f %%%s\n",
          r + 1, mlups2, updates * o.steps / tu / 1e6, mlups1, coupling.back(), multi_block.back(),
          paired_text);
  }
  const double mlups = updates * o.steps / best_two / 1e6;
  const double reference = one_updates * o.steps / best_one / 1e6;
  // The phases' least and most over the ranks (the fastest repeat is the same on every rank:
  // timed() broadcasts rank 0's time). A rank that waits for a slower one (another core, more
  // nodes) spends the wait in the phase that synchronises next (the coarse-to-fine exchange
  // after the coarse step, the restriction after the first fine step), so rank 0's figure
  // alone can overstate what a phase costs; the least over the ranks is nearer its own work.
  using P = TwoLevelProfile;
  double least[P::count], most[P::count];
  MPI_Reduce(best_profile.seconds, least, P::count, MPI_DOUBLE, MPI_MIN, 0, world);
  MPI_Reduce(best_profile.seconds, most, P::count, MPI_DOUBLE, MPI_MAX, 0, world);
  if (rank == 0) {
    // Where the fastest two-level repeat spent its time (rank 0), against its three sweeps.
    const double* t = best_profile.seconds;
    const double sweeps = t[P::coarse_step] + t[P::fine_step_1] + t[P::fine_step_2];
    std::printf(
        "bench: two-level phases (fastest repeat, ms per coarse step; rank 0 and %% of its "
        "three sweeps; least and most over the ranks):\n");
    for (int k = 0; k < P::count; ++k)
      std::printf("bench:   %-26s %9.3f ms %6.1f %%   %9.3f %9.3f\n", P::names[k],
                  1e3 * t[k] / o.steps, 100.0 * t[k] / sweeps, 1e3 * least[k] / o.steps,
                  1e3 * most[k] / o.steps);
    std::printf(
        "bench: two-level best %.3f s, uncoupled levels best %.3f s, one level best "
        "%.3f s (%d steps)\n",
        best_two, best_uncoupled, best_one, o.steps);
    std::printf(
        "bench: coupling (interface) overhead: %.1f %% of the best times, median of the "
        "repeats %.1f %%\n",
        100.0 * (best_two / best_uncoupled - 1), median(coupling));
    std::printf(
        "bench: two-level %.2f MLUPS vs one level of the same updates %.2f MLUPS: "
        "multi-block overhead %.1f %% of the best times, median of the repeats %.1f %%\n",
        mlups, reference, 100.0 * (reference / mlups - 1), median(multi_block));
  }
  TwoLevelMlups out;
  out.stepwise = {mlups, updates * o.steps / median(two_level_seconds) / 1e6};
  if (o.pair) {
    out.paired = {updates * o.steps / best_paired / 1e6,
                  updates * o.steps / median(paired_seconds) / 1e6};
    if (rank == 0)
      std::printf(
          "bench: two-level with its coarse steps paired %.2f MLUPS vs one level of the same "
          "updates %.2f MLUPS: multi-block overhead %.1f %% of the best times, median of the "
          "repeats %.1f %%\n",
          out.paired.best, reference, 100.0 * (reference / out.paired.best - 1),
          median(paired_overhead));
  }
  return out;
}

// --pair: Level::step_pair against two calls of Level::step on one level (both advance the
// same state), timed in turn within each repeat; MLUPS of the best repeat of each and the
// median of the repeats' ratios. Returns the pair's best.
template <class T>
double bench_pair(const BenchOptions& o, MPI_Comm world, int rank, int size) {
  LevelSpec spec;
  spec.nodes = {o.cells, o.cells, o.cells};
  spec.periodic = {true, false, false};
  spec.tau = 0.6;
  spec.collision = bench_collision(o);
  spec.rank_grid = {1, 1, size};
  spec.streaming = Streaming::aa;
  Level<T> level(world, spec);
  level.set_equilibrium(bench_flow);
  if (!level.can_step_pair())
    throw std::invalid_argument(
        "bench --pair: the pass needs at least 4 planes per rank (--cells " +
        std::to_string(o.cells) + " over " + std::to_string(size) + " ranks)");
  const int pairs = std::max(1, o.steps / 2);
  const double updates = 2.0 * pairs * double(o.cells) * o.cells * o.cells;
  for (int s = 0; s < o.warmup; ++s) level.step_pair();
  double best_two = 1e300, best_pair = 1e300;
  std::vector<double> ratios;
  for (int r = 0; r < o.repeats; ++r) {
    auto two_steps = [&] {
      return timed(world, pairs, [&] {
        level.step();
        level.step();
      });
    };
    auto pass = [&] { return timed(world, pairs, [&] { level.step_pair(); }); };
    double two = 0, one_pass = 0;
    if (r % 2 == 0) {  // the order reversed every other repeat, as in bench_two_level
      two = two_steps();
      one_pass = pass();
    } else {
      one_pass = pass();
      two = two_steps();
    }
    best_two = std::min(best_two, two);
    best_pair = std::min(best_pair, one_pass);
    ratios.push_back(two / one_pass);
    if (rank == 0)
      std::printf("bench: pair repeat %d: two steps %.2f MLUPS, one pass %.2f MLUPS (x %.3f)\n",
                  r + 1, updates / two / 1e6, updates / one_pass / 1e6, two / one_pass);
  }
  if (rank == 0)
    std::printf(
        "bench: pair: %d^3 nodes, x periodic, walls on y and z, %d ranks along z, %s, %s; "
        "best repeats: two steps %.2f MLUPS, one pass %.2f MLUPS; one pass faster x %.3f "
        "(median of the repeats' ratios)\n",
        o.cells, size, o.precision.c_str(), o.collision.c_str(), updates / best_two / 1e6,
        updates / best_pair / 1e6, median(ratios));
  return updates / best_pair / 1e6;
}

// The immersed boundary's forcing (the paper's 5 iterations) of a sphere of points centred in
// a periodic level of side `side`, on the ranks running, for two sphere sizes: the seconds of
// one forcing as fixed + per point (its collectives, waits included), each from the median
// repeat.
template <class T>
std::pair<double, double> bench_ib(const BenchOptions& o, MPI_Comm world, int rank, int size,
                                   int side) {
  Level<T> level(world, periodic_box({side, side, side}, size));
  level.set_equilibrium(bench_flow);
  ib::MultiDirectForcing<T> forcing(level.decomposition(), 5);
  double points[2], seconds[2];
  const double diameters[2] = {0.25 * side, 0.75 * side};
  for (int k = 0; k < 2; ++k) {
    ib::LagrangianPoints p = ib::make_sphere_points(diameters[k], 1.0);
    p.X = p.local.colwise() + Eigen::Vector3d::Constant(side / 2.0);
    points[k] = double(p.size());
    char what[64];
    std::snprintf(what, sizeof what, "immersed boundary, %lld points", (long long)p.size());
    const RepeatSeconds t =
        repeat_seconds(o, world, rank, 0, what, [&] { forcing.apply(level.populations(), p); });
    seconds[k] = t.median / o.steps;
    if (rank == 0)
      std::printf("bench: %s: %.3f ms per forcing (median repeat)\n", what, 1e3 * seconds[k]);
  }
  const double per_point = std::max(0.0, (seconds[1] - seconds[0]) / (points[1] - points[0]));
  return {std::max(0.0, seconds[0] - per_point * points[0]), per_point};
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm t{};
  gmtime_r(&now, &t);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &t);
  return text;
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// --calibrate: the kernel and the two-level step on the ranks running, their median repeats
// per rank kept in the calibration file for check's estimates (app/calibration.hpp).
int calibrate(const BenchOptions& o, MPI_Comm world, int rank, int size) {
  const std::string path = calibration_path();
  read_calibration(path);  // a malformed file is refused before minutes of timing, not after
  BenchOptions two = o;
  two.fine_fraction = o.fine_fraction > 0 ? o.fine_fraction : 0.25;
  const bool dp = o.precision == "double";
  const Index3 cube{o.cells, o.cells, o.cells};
  const Mlups kernel = dp ? bench_level<double>(o, world, rank, size, cube, "level")
                          : bench_level<float>(o, world, rank, size, cube, "level");
  // The two-level step one step at a time and with its coarse steps paired, as `winglbm run`
  // makes them where nothing reads the coarse level between two steps (check uses it for the
  // plans that pair), in turn within each repeat.
  two.pair = true;
  const TwoLevelMlups two_level = dp ? bench_two_level<double>(two, world, rank, size)
                                     : bench_two_level<float>(two, world, rank, size);
  // The block's side: a level the size of the two-level grid's fine block.
  const int block = std::max(16, int(std::lround(two.fine_fraction * o.cells)));
  const auto [ib_fixed, ib_per_point] = dp ? bench_ib<double>(o, world, rank, size, block)
                                           : bench_ib<float>(o, world, rank, size, block);
  if (rank != 0) return 0;
  CalibrationEntry e;
  e.precision = o.precision;
  e.ranks = size;
  e.kernel_mlups_per_rank = kernel.median / size;
  e.two_level_mlups_per_rank = two_level.stepwise.median / size;
  e.two_level_paired_mlups_per_rank = two_level.paired.median / size;
  e.date = utc_now();
  e.host = host_name();
  e.code_version = code_version();
  e.kernel_cells = e.two_level_cells = o.cells;
  e.fine_fraction = two.fine_fraction;
  e.steps = o.steps;
  e.repeats = o.repeats;
  e.ib_seconds_fixed = ib_fixed;
  e.ib_seconds_per_point = ib_per_point;
  double load[1] = {-1};
  if (getloadavg(load, 1) == 1) e.load_average = load[0];
  write_calibration(path, e);
  std::printf(
      "calibration %s: %d ranks, %s, median repeats: kernel %.2f MLUPS per rank (%d^3), "
      "two-level step %.2f MLUPS per rank, %.2f with its coarse steps paired (%d^3, fine "
      "fraction %g), immersed boundary %.3f ms + %.3f us per point per forcing; 1-minute load "
      "%.2f\n",
      path.c_str(), size, o.precision.c_str(), e.kernel_mlups_per_rank, o.cells,
      e.two_level_mlups_per_rank, e.two_level_paired_mlups_per_rank, o.cells, two.fine_fraction,
      1e3 * ib_fixed, 1e6 * ib_per_point, e.load_average);
  return 0;
}

}  // namespace

int bench_command(const BenchOptions& o, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);
  if (o.cells < 4 || o.steps < 1 || o.repeats < 1 ||
      (o.precision != "double" && o.precision != "float") || o.fine_fraction < 0 ||
      o.fine_fraction >= 1 || ((o.fine_fraction > 0 || o.calibrate) && o.cells < 16) ||
      (o.collision != "bgk" && o.collision != "trt" && o.collision != "mrt") ||
      (o.calibrate && o.collision != "bgk")) {
    if (rank == 0)
      std::fprintf(stderr,
                   "winglbm: error: bench needs --cells >= 4 (>= 16 with --fine-fraction or "
                   "--calibrate; got "
                   "%d), --steps >= 1 (got %d), --repeat >= 1 (got %d), --precision double or "
                   "float (got %s), --fine-fraction in [0, 1) (got %g), --collision bgk, trt "
                   "or mrt (got %s; bgk with --calibrate: check's estimates are BGK's)\n",
                   o.cells, o.steps, o.repeats, o.precision.c_str(), o.fine_fraction,
                   o.collision.c_str());
    return 2;
  }
  try {
    if (o.calibrate) return calibrate(o, world, rank, size);
    if (o.ib) {
      const auto [fixed, per_point] = o.precision == "double"
                                          ? bench_ib<double>(o, world, rank, size, o.cells)
                                          : bench_ib<float>(o, world, rank, size, o.cells);
      if (rank == 0)
        std::printf("ib: %.3f ms fixed + %.3f us per point per forcing (%d ranks)\n", 1e3 * fixed,
                    1e6 * per_point, size);
      return 0;
    }
    if (o.pair && o.fine_fraction == 0) {
      const double m = o.precision == "double" ? bench_pair<double>(o, world, rank, size)
                                               : bench_pair<float>(o, world, rank, size);
      if (rank == 0) std::printf("mlups=%.2f\n", m);
      return 0;
    }
    const Index3 cube{o.cells, o.cells, o.cells};
    Mlups mlups;
    if (o.fine_fraction > 0) {
      const TwoLevelMlups m = o.precision == "double"
                                  ? bench_two_level<double>(o, world, rank, size)
                                  : bench_two_level<float>(o, world, rank, size);
      mlups = o.pair ? m.paired : m.stepwise;
    } else {
      mlups = o.precision == "double" ? bench_level<double>(o, world, rank, size, cube, "level")
                                      : bench_level<float>(o, world, rank, size, cube, "level");
    }
    if (rank == 0) std::printf("mlups=%.2f\n", mlups.best);
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace winglbm
