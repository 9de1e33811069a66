#include "winglbm/app/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "winglbm/app/plan.hpp"
#include "winglbm/app/run_profile.hpp"

namespace winglbm {

template <class T>
Simulation<T>::Simulation(MPI_Comm comm, const RunPlan& plan)
    : grid_(make_solver_grid<T>(comm, plan)) {
  const Model model = plan.config.case_.model;
  if (model == Model::revolving || model == Model::flapping || model == Model::sphere) {
    body_ = std::make_unique<WingBody>(plan.config);
    ib_ = std::make_unique<ib::MultiDirectForcing<T>>(grid_->finest_decomposition(),
                                                      plan.config.ib.iterations);
  }
  const auto& v = plan.config.body.velocity;
  if (body_ && (v[0] != 0 || v[1] != 0 || v[2] != 0)) {
    start_ = body_->state().centre;
    velocity_ = kinematics::Vec3(v[0], v[1], v[2]) * plan.derived.U_ref;
    prescribed_ = true;
  }
  follow_ = plan.config.grid.follow_body;
  if (plan.free_flight) {
    const FreeFlightPlan& f = *plan.free_flight;
    free_ =
        std::make_unique<body::FreeBody>(body::FreeBodyParams{f.mass, f.gravity, f.virtual_mass},
                                         body_->state(), body::FreeBody::at_rest());
    release_step_ = f.release_step;
  }
}

template <class T>
void Simulation<T>::restore_body(const kinematics::BodyState& s, const body::ForceHistory& h) {
  if (!free_) return;
  free_->restore(s, h);
  body_->set_state(s);
}

// The body at fine step `step`: integrated (free flight) or closed form (prescribed).
template <class T>
void Simulation<T>::move_body(long long step) {
  if (free_) {
    if (step > release_step_) free_->advance();
    body_->set_state(free_->state());
  } else if (prescribed_) {  // closed form in t: exact after a restart
    kinematics::BodyState b;
    b.centre = start_ + velocity_ * double(step);
    b.velocity = velocity_;
    body_->set_state(b);
  }
}

// Between coarse steps: the block follows the body (DESIGN.md section 3, free flight) by whole
// coarse cells once the body centre is more than one coarse cell from the block centre.
template <class T>
void Simulation<T>::follow_body() {
  if (!free_ && !prescribed_) return;
  if (prescribed_) move_body(step_);
  const kinematics::Vec3& v = body_->state().velocity;
  if (!v.allFinite() || v.norm() >= 1 / std::sqrt(3.0)) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "free flight: at step %lld the body's velocity (%.3g, %.3g, %.3g) exceeds the "
                  "lattice's speed of sound: the solution has blown up",
                  step_, v.x(), v.y(), v.z());
    throw BodyDiverged(what);
  }
  if (grid_->block() && follow_) shift_block_to_body();
  // The wings must stay clear of the finest level's edges (an interface layer or a wall)
  // through the coming step.
  const auto& pts = body_->in_level(double(step_), level_origin());
  if (!ib::MultiDirectForcing<T>::supports_inside(pts, grid_->finest_decomposition().global, 2))
    throw BlockAtWall("free flight: at step " + std::to_string(step_) +
                      " the wings' delta support reaches the edge of the " +
                      (grid_->block() ? "fine block" : "domain") +
                      ": the run stops here (enlarge grid.fine_L or grid.domain_L)");
}

// No shift can be due at the start of the advance after the next one when the body centre
// is within one coarse cell (2 fine cells) of the block centre on every axis the block
// follows, with room for what the body can move in the next advance: per fine step twice its
// speed and 0.05 fine cells (its speed changes by far less per step). Else the next two
// advances are not paired (run.cpp); should the bound fail, the shift waits one advance.
template <class T>
bool Simulation<T>::block_may_shift_soon() const {
  if ((!free_ && !prescribed_) || !grid_->block() || !follow_) return false;
  const kinematics::BodyState& s = body_->state();
  const double reach = grid_->fine_steps_per_step() * (2 * s.velocity.norm() + 0.05);
  const std::array<double, 3> d =
      offset_from_block_centre(*grid_->block(), {s.centre.x(), s.centre.y(), s.centre.z()});
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) + reach > 2) return true;  // follow_shift's threshold
  return false;
}

// The block's domain position of fine node 0 as the body sees it: on a periodic axis the
// body centre is not wrapped (it flies on), so the image of the block nearest to it.
template <class T>
std::array<int, 3> Simulation<T>::level_origin() const {
  std::array<int, 3> o = block_origin();
  if (!grid_->block() || !body_) return o;
  const BlockGeometry& b = *grid_->block();
  for (int a = 0; a < 3; ++a) {
    if (!b.periodic[a] || b.faces[a][0] == FaceKind::periodic) continue;
    const int w = b.domain_cells[a];
    const double d = body_->state().centre[a] - (o[a] + b.extent[a] / 2.0);
    o[a] += w * int(std::lround(d / w));
  }
  return o;
}

template <class T>
void Simulation<T>::shift_block_to_body() {
  const kinematics::Vec3& c = body_->state().centre;
  Index3 by = follow_shift(*grid_->block(), {c.x(), c.y(), c.z()});
  // One decision for all ranks (the body state is the same on every rank; this makes sure).
  MPI_Bcast(by.data(), 3, MPI_INT, 0, grid_->finest_decomposition().comm);
  if (by == Index3{0, 0, 0}) return;
  // Between the two advances of a pair the coarse level is half-stepped and the block stays:
  // the shift comes after the pair (block_may_shift_soon keeps this rare).
  if (grid_->in_pair()) {
    ++shifts_.delayed;
    return;
  }
  const double t0 = MPI_Wtime();
  try {
    const BlockShiftCounts n = grid_->shift_block(by);
    shifts_.filled_nodes += n.filled;
  } catch (const std::invalid_argument& e) {
    char where[160];
    std::snprintf(where, sizeof where,
                  "free flight: at step %lld the body centre is at (%.1f, %.1f, %.1f) fine cells; ",
                  step_, c.x(), c.y(), c.z());
    throw BlockAtWall(std::string(where) + e.what() +
                      ": the run stops here (enlarge grid.domain_L or move the start, "
                      "grid.height_L)");
  }
  ++shifts_.shifts;
  shifts_.seconds += MPI_Wtime() - t0;
}

template <class T>
void Simulation<T>::immersed_boundary(Level<T>& level, long long step,
                                      const std::array<int, 3>& origin) {
  if (!ib_) return;
  // Free flight: the body moves to t + 1 with the forces up to t (body/free_body.hpp); held
  // fixed until its release. A prescribed translation: the body at t + 1.
  move_body(step);
  // The points at the new time t + 1 (eqs. (A.13)-(A.17) use X_k(t + dt), U_k(t + dt)).
  const auto& pts = body_->in_level(double(step), origin);
  const ib::ForcingResult r = ib_->apply(level.populations(), level.slots(), pts);
  if (free_) free_->record_force(r.force);
  const kinematics::BodyState& b = body_->state();
  samples_.push_back({step, r.force, r.power, r.power + r.force.dot(b.velocity), r.rms_slip, b});
}

template <class T>
void Simulation<T>::set_profile(RunProfile* profile) {
  profile_ = profile;
  grid_->set_profile(profile);
}

template <class T>
void Simulation<T>::advance() {
  samples_.clear();
  const double t0 = MPI_Wtime();
  follow_body();
  const double t1 = MPI_Wtime();
  const std::array<int, 3> origin = level_origin();
  double ib_seconds = 0;
  const double sums0 = ib_ ? ib_->reduce_seconds() : 0.0;
  grid_->step([&](int substep) {
    // Profiled, the ranks meet first: the sweeps' imbalance is then their wait here, not a part
    // of the immersed boundary's first sum (docs/performance.md).
    if (profile_ && ib_)
      profile_->timed(RunProfile::ib_wait,
                      [&] { MPI_Barrier(grid_->finest_decomposition().comm); });
    const double s = MPI_Wtime();
    immersed_boundary(grid_->finest(), step_ + substep, origin);
    ib_seconds += MPI_Wtime() - s;
  });
  if (profile_) {
    profile_->add(RunProfile::body_follow, t1 - t0);
    profile_->add(RunProfile::grid_step, MPI_Wtime() - t1);
    profile_->add(RunProfile::ib, ib_seconds);
    profile_->add(RunProfile::ib_sums, ib_ ? ib_->reduce_seconds() - sums0 : 0.0);
    profile_->count_steps(1);
  }
  step_ += grid_->fine_steps_per_step();
}

template <class T>
std::array<int, 3> Simulation<T>::block_origin() const {
  const BlockGeometry* b = grid_->block();
  if (!b) return {0, 0, 0};
  return {b->origin[0], b->origin[1], b->origin[2]};
}

template class Simulation<double>;
template class Simulation<float>;

}  // namespace winglbm
