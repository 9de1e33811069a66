// A run's state and its time step, independent of files and terminals: the grid (one uniform
// level, or the fine/coarse pair of the multi-block method), the wings and their immersed
// boundary on the finest level, and the force and power of every fine step.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "winglbm/app/solver_grid.hpp"
#include "winglbm/app/wing_body.hpp"
#include "winglbm/body/free_body.hpp"
#include "winglbm/ib/multi_direct_forcing.hpp"

namespace winglbm {

struct RunPlan;
class RunProfile;

struct StepSample {
  long long step = 0;  // fine step the sample belongs to (time t = step)
  Eigen::Vector3d force{0, 0, 0};
  double power = 0;      // eq. (8), (A.21): the fluid velocity at the points, lab frame
  double power_rel = 0;  // P + F_aero . V_body: the power spent moving the wings relative to
                         // the body (equals P for a fixed body)
  double rms_slip = 0;
  kinematics::BodyState body;  // the body centre and velocity the forcing used
};

// Raised between coarse steps when the fine block, following a free-flying body, would
// reach a wall: the run stops with its state intact (between steps) and a checkpoint.
class BlockAtWall : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised between coarse steps when a free body's velocity is no longer a flow speed (not
// finite, or beyond the lattice's speed of sound): the coupled solution has blown up.
class BodyDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the moving block cost so far (this rank).
struct BlockShiftLog {
  long long shifts = 0;
  double seconds = 0;
  long long filled_nodes = 0;  // this rank's nodes filled from the coarse level
  long long delayed = 0;       // shifts due between the two advances of a pair, made after it
};

template <class T>
class Simulation {
 public:
  Simulation(MPI_Comm comm, const RunPlan& plan);

  // One coarse step (two fine steps) on two levels, one fine step on one level.
  void advance();
  // The next two advances in one pass over memory where the grid can (SolverGrid::
  // pair_next_two_steps); mid_pair() between them, when only the forces may be read.
  void pair_next_two_advances() { grid_->pair_next_two_steps(); }
  bool mid_pair() const { return grid_->in_pair(); }
  // Whether pair_next_two_advances() now would pair (the coarse level's parity allows it).
  bool can_pair_next() const { return grid_->can_pair_next(); }
  // Whether the block may have to follow the body at the start of the next advance but one
  // (then the next two advances are not paired): block_may_shift_soon (simulation.cpp).
  bool block_may_shift_soon() const;
  int fine_steps_per_advance() const { return grid_->fine_steps_per_step(); }
  long long step() const { return step_; }
  void set_step(long long s) { step_ = s; }
  // Force, power and slip of the fine steps of the last advance (empty without wings).
  const std::vector<StepSample>& samples() const { return samples_; }

  bool has_wings() const { return body_ != nullptr; }
  WingBody* body() { return body_.get(); }
  // Free flight (body.free): the integrated body, else nullptr.
  body::FreeBody* free_body() { return free_.get(); }
  // Free or translating at a prescribed velocity (body.velocity).
  bool body_moves() const { return free_ || prescribed_; }
  const BlockShiftLog& block_shifts() const { return shifts_; }
  // After a restart: the body state and force history of the checkpoint.
  void restore_body(const kinematics::BodyState& s, const body::ForceHistory& h);
  // Mean of |u|^2/2 per fine cell of the domain, each point counted once.
  double kinetic_energy_density() const { return grid_->kinetic_energy_density(); }
  // The same of the state before the next advance(), taken by its sweeps; read it with
  // swept_energy_density() after that advance (solver_grid.hpp). Collective.
  void measure_energy_in_next_advance() { grid_->measure_energy_in_next_step(); }
  double swept_energy_density() const { return grid_->swept_energy_density(); }
  // The fluid's total momentum, sum of u over the domain at the fine spacing (each point once;
  // rho_0 = 1). Collective; the two-level grid's coarse nodes under the block restricted first.
  Eigen::Vector3d fluid_momentum() { return grid_->momentum(); }
  // After populations were read from a checkpoint: the interface history restarts from the
  // current coarse state (exact for the linear time interpolation, the default).
  void restore_interface() { grid_->restore_interface(); }
  double updates_per_advance() const { return grid_->updates_per_step(); }
  // The levels for output, each read as it stands (the two-level grid restricts the coarse
  // nodes under the block on demand). Collective.
  std::vector<LevelView<T>> levels() { return grid_->levels(); }
  std::vector<CheckpointLevel<T>> checkpoint_levels() { return grid_->checkpoint_levels(); }
  // The levels as the last advance left them (no restriction first), and the health check of
  // the state before the next advance taken by its sweeps: app/health.hpp.
  std::vector<LevelView<T>> levels_as_swept() const { return grid_->levels_as_swept(); }
  void measure_health_in_next_advance(std::vector<std::vector<AxisCover>> covers) {
    grid_->measure_health_in_next_step(std::move(covers));
  }
  std::vector<RowHealth::Summary> swept_health() const { return grid_->swept_health(); }
  std::array<int, 3> block_origin() const;
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) {
    grid_->set_equilibrium(state);
  }
  // advance() adds its phases to `profile` (run --profile; nullptr: none).
  void set_profile(RunProfile* profile);

 private:
  void immersed_boundary(Level<T>& level, long long step, const std::array<int, 3>& origin);
  void follow_body();
  void move_body(long long step);
  void shift_block_to_body();
  std::array<int, 3> level_origin() const;

  long long release_step_ = 0;
  std::unique_ptr<body::FreeBody> free_;
  bool prescribed_ = false, follow_ = true;  // body.velocity; grid.follow_body
  kinematics::Vec3 start_ = kinematics::Vec3::Zero(), velocity_ = kinematics::Vec3::Zero();
  BlockShiftLog shifts_;

  std::unique_ptr<SolverGrid<T>> grid_;
  std::unique_ptr<WingBody> body_;
  std::unique_ptr<ib::MultiDirectForcing<T>> ib_;
  long long step_ = 0;
  std::vector<StepSample> samples_;
  RunProfile* profile_ = nullptr;
};

}  // namespace winglbm
