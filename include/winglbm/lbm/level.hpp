// One grid level: its populations on this rank's box, the collision operator, the halo
// exchange and the walls, and the time step of DESIGN.md section 3 for a single level.
#pragma once

#include <mpi.h>

#include <array>
#include <functional>
#include <vector>

#include "winglbm/boundary/walls.hpp"
#include "winglbm/collision/any.hpp"
#include "winglbm/grid/field.hpp"
#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/lattice/population_slots.hpp"
#include "winglbm/lbm/row_ends.hpp"
#include "winglbm/lbm/row_energy.hpp"
#include "winglbm/lbm/row_health.hpp"
#include "winglbm/lbm/row_moments.hpp"
#include "winglbm/lbm/row_tap.hpp"
#include "winglbm/lbm/streaming.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/parallel/population_halo.hpp"

namespace winglbm {

// What lies beyond one face of a level: the level itself again (periodic), a no-slip wall on
// the outermost nodes (Appendix A.4), or a coarser level whose solution fills the outermost
// nodes (the fine block's interface, refinement/coarse_to_fine.hpp).
enum class FaceKind { periodic, wall, interface };

struct LevelSpec {
  Index3 nodes{0, 0, 0};  // global node counts
  std::array<bool, 3> periodic{true, true, true};
  // [axis][0 low, 1 high]: a face of a non-periodic axis is a wall unless marked here.
  std::array<std::array<bool, 2>, 3> interface_face{};
  double tau = 0.6;                           // relaxation time on this level's lattice
  CollisionSpec collision;                    // the operator (BGK by default), tau its shear time
  Index3 rank_grid{1, 1, 1};                  // from choose_rank_grid
  std::array<double, 3> body_force{0, 0, 0};  // uniform g on the non-wall nodes
  Streaming streaming = Streaming::two_array;

  FaceKind face(int axis, int side) const {
    if (periodic[axis]) return FaceKind::periodic;
    return interface_face[axis][side] ? FaceKind::interface : FaceKind::wall;
  }
  WallFaces wall_faces() const {
    WallFaces w{};
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s) w[a][s] = face(a, s) == FaceKind::wall;
    return w;
  }
};

// The state held between steps is the post-streaming, post-forcing f(x, t) of eq. (A.9),
// from which p and u follow by eqs. (A.5), (A.6). With in-place streaming it is stored
// swapped after every other step (population_slots.hpp): read and write it through slots()
// or population(), never by component of populations() alone.
template <class T>
class Level {
 public:
  Level(MPI_Comm comm, const LevelSpec& spec);

  // One step: collide and stream (A.8), halo exchange, walls (A.19 + slip force), uniform
  // body force (A.9). Only the collision depends on spec.collision: the walls, the body force
  // and the immersed boundary act after streaming on the moments p and u, which every
  // operator conserves, and the forcing 3 E_i c_i.g has the shape of the equilibrium's own
  // u-term, so it moves f^eq with u and leaves f - f^eq unchanged to O(u g) whatever relaxes
  // it next; bounce-back reflects populations whichever operator made them (with TRT and MRT
  // the wall's exact position follows from Lambda, not from tau). `after_plane(z)`, if given, runs
  // during the sweep once every plane <= z of the state at the start of the step has been read
  // (stream_collide.hpp), for each z in order; with in-place streaming there is no such moment,
  // and it is refused. `tap`, if given (lbm/row_tap.hpp), gets f^eq - f of the state at the
  // start of the step of its rows' tapped lines as the sweep relaxes them, rows in the sweep's
  // order (the halo's rows first), with an operator that has a tap (BGK; others ignore it);
  // in place, only from the canonical state (refused otherwise). `ends`, if given
  // (lbm/row_ends.hpp), are the state's populations of those rows' end nodes, not in their slots:
  // the in-place sweep relaxes them from registers (or stores them first where it cannot).
  void step(const std::function<void(int)>& after_plane = {}, RowTap<T>* tap = nullptr,
            const RowEnds<T>* ends = nullptr);
  // Two steps, bitwise step(); step(), in one pass over memory where it can (temporal
  // blocking of the in-place pair, src/lbm/level_pair.cpp): from the canonical state the even
  // sweep and the odd sweep run together plane by plane, the odd one a few planes behind, in
  // tiles of rows, so that the odd sweep finds in the cache what the even one left there. The
  // rows next to a neighbour rank along y or z (or this rank across a periodic y or z) wait
  // for the halo and are stepped after the pass. Without the conditions of can_step_pair() it
  // is step(); step().
  void step_pair();
  // In place, canonical, no other rank along x (its halo nodes lie in every row), at least 4
  // rows and planes on every rank, and no energy or health asked of the next step. The same on
  // every rank when they were asked alike.
  bool can_step_pair() const;
  // step_pair() in two halves, for a level whose second step waits for something else (the
  // coarse level of the two-level grid: its border layer is restricted from the fine level
  // between its steps, and its interface stencil read after the first). begin_pair(held): the
  // first step whole, and the second on every row but the held ones (one flag per row of this
  // rank's box, ny per plane, z-major; empty: none) and those beside them or next to a halo;
  // the level is then swapped, as after step(), on the held rows (their slots() values are
  // the state after one step, lattice/population_slots.hpp), and a step ahead elsewhere.
  // finish_pair(): the rest of the second step. Between them the level must not be read or
  // written except through slots() on the held rows; step() is refused. Needs
  // can_step_pair() (throws std::logic_error).
  void begin_pair(const std::vector<char>& held);
  void finish_pair();
  bool pair_open() const { return pair_open_; }
  // Rows per tile of step_pair()'s pass (default 16; for tests and benchmarks).
  void set_pair_tile_rows(int rows) { pair_tile_rows_ = rows < 1 ? 1 : rows; }

  // With a clock set, step() adds the seconds of its halo exchange to it (run --profile): with
  // the overlap, the seconds spent in the halo's calls, not those of the sweep between them.
  void set_halo_timer(double* seconds) { halo_timer_ = seconds; }
  // With a neighbour rank across a y or z face, step() sweeps the rows that feed the halo's
  // messages first and the rest while they fly (level.cpp); off, it sweeps every row before
  // the exchange, as a level with no neighbour rank does. The populations are bitwise the same.
  void set_overlap(bool on) { overlap_ = on; }
  // Nodes of this rank's box (local indices) that the in-place sweeps of step() and the pairs
  // leave as they are, in the lines form the whole lines among them: for nodes whose swept
  // values nothing reads (the coarse nodes deep under a finer level, whose states the
  // restriction replaces: BlockGeometry::unread_coarse_box). What they stream then reaches
  // only other such nodes, or nodes whose states are replaced before they are read. An empty
  // box (the default) sweeps every node; the push sweeps (two arrays) always do.
  void leave_unswept(const Box& local) { unswept_ = local; }
  const Box& unswept() const { return unswept_; }
  // Whether step()'s operator hands a row tap f^eq - f (lbm/row_tap.hpp; BGK).
  bool collision_taps() const {
    return std::visit([](const auto& c) { return std::decay_t<decltype(c)>::taps_non_equilibrium; },
                      collision_);
  }

  // Sets f = f^eq(p, u) with (p, u) given at global node coordinates.
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state);

  d3q15::Moments moments_at(int x, int y, int z) const;  // local coordinates
  // f_i of local node (x, y, z) between steps, whatever the parity.
  T& population(int i, int x, int y, int z) { return f_.component(0)[slot(i, x, y, z)]; }
  T population(int i, int x, int y, int z) const { return f_.component(0)[slot(i, x, y, z)]; }
  // sum over all nodes of all ranks of |u|^2 / 2 (collective)
  double kinetic_energy() const;
  // This rank's sum of w |u|^2 / 2 over its nodes (lbm/row_energy.hpp), a pass of its own.
  double local_kinetic_energy(const RowWeights& weights = {}) const;
  // The same sum of the state at the start of the next step(), taken by that step's sweep as
  // it relaxes each row (in place, no loads of its own: lbm/row_moments.hpp); swept_energy()
  // has it after the step, bitwise local_kinetic_energy() of that state.
  void measure_energy_in_next_step(RowWeights weights = {}) {
    energy_requested_ = true;
    energy_weights_ = std::move(weights);
  }
  double swept_energy() const { return swept_energy_; }
  // The health check's row results (lbm/row_health.hpp) of the state at the start of the next
  // step(), taken by that step's sweep as it relaxes each row; swept_health() has them after the
  // step, bitwise those of RowHealth::measure_all on that state. `covers`: this rank's nodes
  // under finer levels.
  void measure_health_in_next_step(std::vector<AxisCover> covers) {
    health_requested_ = true;
    health_covers_ = std::move(covers);
  }
  const RowHealth& swept_health() const { return health_; }

  // Replaces the state: `build(now, next)` writes every owned node of `next` (the level's
  // second copy of the populations, free between steps; in place, a temporary array for the
  // time of the call), which then becomes the state. Both in canonical order: the level must
  // be canonical (throws std::logic_error otherwise). For the block shift of free flight
  // (refinement/block_shift.hpp).
  void replace_populations(const std::function<void(const Field<T>&, Field<T>&)>& build);

  const LevelSpec& spec() const { return spec_; }
  const Decomposition& decomposition() const { return dec_; }
  // The storage: its layout, and f itself through slots().
  const Field<T>& populations() const { return f_; }
  Field<T>& populations() { return f_; }
  // Where f_i of a node lies in populations() now: data[slots().at[i] + index].
  const PopulationSlots& slots() const { return slots_; }
  Parity parity() const { return parity_; }
  std::size_t bytes() const { return f_.bytes() + f_next_.bytes(); }
  // bytes() of a level of `spec` whose rank owns `box`, before it is allocated.
  static std::size_t bytes_for(const LevelSpec& spec, const Box& box) {
    const int copies = spec.streaming == Streaming::aa ? 1 : 2;
    return copies * Field<T>::bytes_for(d3q15::Q, {box.size(0), box.size(1), box.size(2)});
  }

 private:
  void add_body_force();
  // step_pair's parts (level_pair.cpp): the kernel over rows [y0, y1) of plane z, with their
  // x copies; the walls and body force after a sweep on them.
  void pair_rows(bool odd, int y0, int y1, int z);
  void pair_walls(Parity parity, int y0, int y1, int z);
  // A call of the halo's, its seconds added to the halo timer if one is set.
  void timed_halo(const std::function<void()>& part);
  // The same on rows y in [y_lo, y_hi) of planes z in [z_lo, z_hi), stored as `at`.
  void add_body_force_rows(const PopulationSlots& at, int y_lo, int y_hi, int z_lo, int z_hi);
  void set_parity(Parity p) {
    parity_ = p;
    slots_ = PopulationSlots::of(f_, p);
  }
  std::int64_t slot(int i, int x, int y, int z) const { return slots_.at[i] + f_.index(x, y, z); }

  LevelSpec spec_;
  Decomposition dec_;
  Field<T> f_, f_next_;  // f_next_: two arrays, or in place once the block has shifted
  Parity parity_ = Parity::canonical;
  PopulationSlots slots_;
  PopulationHalo<T> halo_;
  Walls<T> walls_;
  AnyCollision<T> collision_;  // chosen once, from spec.collision and spec.tau
  double* halo_timer_ = nullptr;
  bool overlap_ = true;
  Box unswept_{};
  int pair_tile_rows_ = 16;
  bool pair_open_ = false;                             // between begin_pair and finish_pair
  bool pair_linked_ = false;                           // a z halo in the open pair
  std::vector<char> pair_late_odd_, pair_late_walls_;  // per row: left to finish_pair
  bool energy_requested_ = false;
  RowWeights energy_weights_;
  RowEnergy energy_;
  double swept_energy_ = 0;
  bool health_requested_ = false;
  std::vector<AxisCover> health_covers_;
  RowHealth health_;
  RowMoments moments_;  // the kernel's moments for both (in place)
};

}  // namespace winglbm
