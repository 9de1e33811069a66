// The multi-block grid of the paper (section 4; Inamuro 2012): a coarse level of spacing 2 on
// the whole domain and a fine level of spacing 1 on the block around the body, both split
// over all ranks (each level has its own Cartesian communicator and rank grid, for load
// balance), coupled by the interface of coarse_to_fine.hpp and fine_to_coarse.hpp (their
// numerics, per node: prolongation.hpp and restriction.hpp).
//
// Units: fine lattice units everywhere (dx = dt = 1 on the fine level); the coarse level has
// dx = dt = 2, and with c = 1 on both, p and u are the same numbers on both levels.
// The common viscosity gives tau_c = 1/2 + (tau_f - 1/2)/2 (eq. A.7 with dx = 2), and a body
// force g (acceleration per fine step) is 2 g per coarse step.
#pragma once

#include <mpi.h>

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/block_geometry.hpp"
#include "winglbm/refinement/block_shift.hpp"
#include "winglbm/refinement/coarse_to_fine.hpp"
#include "winglbm/refinement/fine_to_coarse.hpp"

namespace winglbm {

struct TwoLevelSpec {
  BlockGeometry block;
  double tau_fine = 0.6, tau_coarse = 0.55;
  // Linear: quadratic feeds the fine level the period-2 oscillations that BGK barely damps
  // near tau = 1/2 (prolongation.hpp).
  TimeInterpolation time_interpolation = TimeInterpolation::linear;
  RestrictionFilter restriction_filter = RestrictionFilter::full_weighting;
  LevelSpec coarse, fine;  // resolved shapes, taus, rank grids and body forces
};

// Resolves both levels for `ranks` ranks. `body_force` is in fine lattice units; `requested`
// is parallel.ranks (0 = automatic), applied to each level's own shape; `collision` is the
// operator of both levels (each with its own tau). Throws ConfigError (from choose_rank_grid)
// when a level cannot be split so.
TwoLevelSpec make_two_level_spec(const BlockGeometry& block, double tau_fine,
                                 const std::array<double, 3>& body_force, int ranks,
                                 const Index3& requested = {0, 0, 0},
                                 const CollisionSpec& collision = {});

// Wall-clock seconds spent in each phase of step(), summed over the steps since reset (this
// rank; for `winglbm bench`). The phases are those of the numbered comments in step().
struct TwoLevelProfile {
  enum Phase {
    fine_step_1,
    restrict_,
    coarse_step,
    post_complete,
    fill_1,
    fine_step_2,
    fill_2,
    count
  };
  static constexpr const char* names[count] = {
      "fine step 1 (+ filter)", "fine->coarse restriction", "coarse step",
      "coarse->fine exchange",  "coarse->fine fill 1",      "fine step 2",
      "coarse->fine fill 2"};
  double seconds[count] = {};
  long steps = 0;
};

template <class T>
class TwoLevelGrid {
 public:
  TwoLevelGrid(MPI_Comm comm, const TwoLevelSpec& spec);
  ~TwoLevelGrid();
  TwoLevelGrid(const TwoLevelGrid&) = delete;
  TwoLevelGrid& operator=(const TwoLevelGrid&) = delete;

  // One coarse step = two fine steps (collective). `after_fine_substep(s)`, if given, runs
  // after fine sub-step s = 1, 2 has its interface layer: the place of the immersed boundary,
  // which forces the fine level at fine time t + s. In place, the layer's nodes on the block's
  // x faces are then not in the fine level's storage but held for the next sweep
  // (set_hand_x_ends): the callback must not read or write them (the immersed boundary's
  // supports stay clear of the layer). After sub-step 2 they stay held past the step, for
  // the next step's first sweep, until something reads the fine level or the sums (fine(),
  // coarse(), restrict_all(), mass() ...: each stores them first). The restriction of the state at
  // t into the coarse level's border layer is done at the start (two_level_grid.cpp), so between
  // steps the coarse nodes under the block lag behind the fine level until coarse() is read.
  void step(const std::function<void(int)>& after_fine_substep = {});
  // Makes the coarse steps of the next two step() calls one pass over memory where the block
  // does not reach (Level::begin_pair / finish_pair: bitwise two steps), if the next one starts
  // from the canonical state (every other step; otherwise nothing changes). Between the two
  // calls the coarse level is half-stepped: only the fine level may be read or written (the
  // immersed boundary, forces), and the calls that read the coarse level (coarse(), the sums,
  // set_equilibrium, shift_block, measuring the energy) throw std::logic_error.
  void pair_next_two_steps() { pair_requested_ = true; }
  // Whether the next step() would begin a pair if asked (the coarse level canonical, no pair
  // open, nothing measured by its next sweep: Level::can_step_pair).
  bool can_pair_next() const { return !coarse_.pair_open() && coarse_.can_step_pair(); }
  bool in_pair() const { return coarse_.pair_open(); }
  // For benchmarks: the coarse step and the two fine steps of step() alone, with no interface
  // work (no restriction, no interface layer: the levels then hold no solution of the coupled
  // problem), so that step()'s time against this one is the interface's.
  void step_uncoupled() {
    store_held_ends();
    coarse_.step();
    fine_.step();
    fine_.step();
    coarse_stale_ = true;
  }
  // Whether step() hands its fills' x-face nodes to the next fine sweep in registers (on, the
  // default) or stores them (for tests and benchmarks; the populations are bitwise the same).
  void set_hand_x_ends(bool on) { hand_x_ends_ = on; }
  // Whether the coarse sweeps leave the coarse nodes deep under the block (on, the default:
  // BlockGeometry::unread_coarse_box, Level::leave_unswept) or relax them too (for tests and
  // benchmarks; what any reader sees, through coarse() or fine(), is bitwise the same).
  void set_leave_unread(bool on) {
    leave_unread_ = on;
    leave_unread_coarse_nodes();
  }
  // Whether the last fill 2's x-face nodes are held, not yet stored (inspection, for tests).
  bool holds_x_ends() const { return held_ends_; }
  // With a profile set, step() adds the time of each phase to it (nullptr: none, the default).
  void set_profile(TwoLevelProfile* profile) { profile_ = profile; }
  // Each level's halo exchange adds its time to these (nullptr: none, the default).
  void set_halo_timers(double* coarse, double* fine) {
    coarse_.set_halo_timer(coarse);
    fine_.set_halo_timer(fine);
  }

  // f = f^eq(p, u) on both levels, with (p, u) given at domain fine positions (coarse node j
  // at 2j); then the interface history starts from this state.
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state);
  // Replaces the coarse nodes under the block from the fine level. step() restricts only the
  // border layer, the only one that reaches the coarse solution outside (fine_to_coarse.hpp),
  // and does so at the start of the next step; reading the coarse level (coarse()) calls this
  // when anything changed since. It changes nothing else: the next step restricts the border
  // layer again to the same values. Collective.
  void restrict_all();
  // Moves the fine block by `by` fine cells per axis (even: whole coarse cells), keeping its
  // shape: the whole block restricted to the coarse level, the fine populations moved or
  // filled from the coarse level (block_shift.hpp), the interface plans rebuilt. Throws
  // std::invalid_argument when the shifted block would change shape (reach a wall).
  // Collective.
  BlockShiftCounts shift_block(const Index3& by);
  // Rebuilds the interface plans (after the block moved; the levels' data are the caller's)
  // and restarts the interface history from the current coarse state. Collective.
  void rebuild_interface();

  // Sums over both levels, each point of the domain counted once (BlockGeometry weights, in
  // fine cell volumes). Collective.
  double mass() const;            // sum of p
  double kinetic_energy() const;  // sum of |u|^2 / 2
  // The same sum of the state at the start of the next step(), taken by that step's sweeps
  // (Level::measure_energy_in_next_step); swept_energy() after the step (collective) is
  // bitwise kinetic_energy() of that state.
  void measure_energy_in_next_step();
  double swept_energy() const;
  std::array<double, 3> momentum() const;  // sum of u (rho_0 = 1, eq. A.6)

  const TwoLevelSpec& spec() const { return spec_; }
  const BlockGeometry& block() const { return spec_.block; }
  // The coarse level, its nodes under the block restricted from the fine level first if
  // anything changed since the last restriction: no caller reads stale values there.
  // Collective (every rank reads it together).
  const Level<T>& coarse();
  // The same, for a caller that may change it (the restriction is redone at the next read).
  Level<T>& coarse_for_update();
  // The coarse level as the last step left it: of its nodes under the block only the block's
  // border layer is restricted each step. For readers that skip those nodes (the health check).
  const Level<T>& coarse_as_swept() const { return coarse_; }
  // The health check of the state at the start of the next step(), taken by that step's
  // sweeps (Level::measure_health_in_next_step; the fine level's by its first fine step).
  void measure_health_in_next_step(std::vector<AxisCover> coarse, std::vector<AxisCover> fine) {
    refuse_in_pair("measure_health_in_next_step");
    coarse_.measure_health_in_next_step(std::move(coarse));
    fine_.measure_health_in_next_step(std::move(fine));
  }
  // The fine level, with the held x-face nodes stored (called by the callback of step(), as
  // it stands: the callback must not read the layer); the non-const form marks the coarse level
  // for restriction.
  Level<T>& fine();
  const Level<T>& fine() const;
  // Its decomposition (reading it stores nothing).
  const Decomposition& fine_decomposition() const { return fine_.decomposition(); }
  const CoarseToFine<T>& coarse_to_fine() const { return *c2f_; }
  const FineToCoarse<T>& fine_to_coarse() const { return *f2c_; }
  // Lattice updates per coarse step: coarse nodes + 2 x fine nodes (all ranks).
  double updates_per_step() const;
  std::size_t bytes() const;  // this rank: both levels and the interface
  // About bytes() of the rank that owns `coarse` and `fine` (boxes of spec's levels), before
  // anything is allocated (`winglbm check`).
  static std::size_t bytes_for(const TwoLevelSpec& spec, const Box& coarse, const Box& fine);

 private:
  // The coarse level's unswept nodes (Level::leave_unswept) for the current block.
  void leave_unread_coarse_nodes();
  template <class Fn>
  double weighted_sum(Fn&& per_node) const;
  // The BlockGeometry weights of the rows of this rank's box of each level (lbm/row_energy.hpp).
  RowWeights coarse_weights() const;
  RowWeights fine_weights() const;
  Prolongation prolongation() const;  // the interface's and the block shift's
  // Per row of this rank's coarse box: held by a pair (the block's rows and two beyond).
  std::vector<char> held_coarse_rows() const;
  void refuse_in_pair(const char* what) const;
  // Stores the x-face nodes held since the last fill 2 in their slots (held_ends_).
  void store_held_ends() const;

  TwoLevelSpec spec_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // for the interface messages (owned)
  Level<T> coarse_, fine_;
  std::unique_ptr<CoarseToFine<T>> c2f_;
  std::unique_ptr<FineToCoarse<T>> f2c_;
  TwoLevelProfile* profile_ = nullptr;
  bool pair_requested_ = false;
  bool hand_x_ends_ = true;
  bool leave_unread_ = true;
  mutable bool held_ends_ = false;  // fill 2's x-face nodes in c2f_->x_ends(), not stored
  bool in_callback_ = false;        // within step()'s after_fine_substep
  bool coarse_stale_ = true;        // the coarse nodes under the block wait for restrict_all()
};

}  // namespace winglbm
