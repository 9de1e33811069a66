// The grid a Simulation steps: one uniform fine level, or the coarse level and fine block of
// the multi-block method (refinement/two_level_grid.hpp), behind one interface, so that the
// run does not ask which it has.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "winglbm/io/checkpoint.hpp"
#include "winglbm/io/field_file.hpp"
#include "winglbm/lbm/level.hpp"
#include "winglbm/refinement/two_level_grid.hpp"

namespace winglbm {

struct RunPlan;
class RunProfile;

template <class T>
class SolverGrid {
 public:
  virtual ~SolverGrid() = default;

  // One step of the grid (collective): a fine step on one level, a coarse step (two fine
  // steps) on two. `after_fine_step(s)` runs on the finest level after its s-th fine step.
  virtual void step(const std::function<void(int)>& after_fine_step) = 0;
  virtual int fine_steps_per_step() const = 0;
  // Makes the next two step() calls one pass over memory where the grid can (the two-level
  // grid's coarse level away from the block: TwoLevelGrid::pair_next_two_steps; bitwise the
  // same), if the next one starts a pair. Between the two, in_pair(): only the finest level and
  // the forces may be read (the other readers throw std::logic_error).
  virtual void pair_next_two_steps() {}
  virtual bool in_pair() const { return false; }
  // Whether asking now would pair the next two steps (the coarse level's parity allows it).
  virtual bool can_pair_next() const { return false; }
  // Lattice updates of one step(), all ranks.
  virtual double updates_per_step() const = 0;

  // The level the wings live on (on two levels, with every value in its slots: the x-face
  // interface nodes a step holds for the next one are stored first, TwoLevelGrid::fine).
  virtual Level<T>& finest() = 0;
  virtual const Level<T>& finest() const = 0;
  // Its decomposition, which reading stores nothing (for the checks before every step).
  virtual const Decomposition& finest_decomposition() const = 0;
  // The fine block (nullptr on one level) and moving it by whole coarse cells (collective).
  virtual const BlockGeometry* block() const { return nullptr; }
  virtual BlockShiftCounts shift_block(const Index3& by) = 0;

  // Mean of |u|^2/2 per fine cell of the domain, each point counted once (collective).
  virtual double kinetic_energy_density() const = 0;
  // The same of the state at the start of the next step, taken by that step's sweeps (no
  // pass of its own over memory); swept_energy_density() after the step, bitwise
  // kinetic_energy_density() of that state (collective).
  virtual void measure_energy_in_next_step() = 0;
  virtual double swept_energy_density() const = 0;
  // Sum of u over the domain at the fine spacing, each point once (collective).
  virtual Eigen::Vector3d momentum() = 0;

  virtual void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) = 0;
  // After populations were read from a checkpoint: the interface history from the current
  // coarse state.
  virtual void restore_interface() {}
  // The levels as they stand: the two-level grid restricts the coarse nodes under the block
  // first when the fine level changed since (collective).
  virtual std::vector<LevelView<T>> levels() = 0;
  virtual std::vector<CheckpointLevel<T>> checkpoint_levels() = 0;
  // The levels as the last step left them, no restriction first: for the health check, which
  // skips the coarse nodes under the block.
  virtual std::vector<LevelView<T>> levels_as_swept() const = 0;
  // The health check's rows of the state at the start of the next step, taken by that step's
  // sweeps (lbm/row_health.hpp); `covers` per level of levels_as_swept(); swept_health() after
  // the step, one summary per level.
  virtual void measure_health_in_next_step(std::vector<std::vector<AxisCover>> covers) = 0;
  virtual std::vector<RowHealth::Summary> swept_health() const = 0;
  // The clocks of run --profile: the levels' halo exchanges and the two-level phases
  // (nullptr: none).
  virtual void set_profile(RunProfile* profile) = 0;
};

// The grid of the plan: two levels when it has a fine block, else one.
template <class T>
std::unique_ptr<SolverGrid<T>> make_solver_grid(MPI_Comm comm, const RunPlan& plan);

}  // namespace winglbm
