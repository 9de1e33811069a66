#include "winglbm/app/simulation.hpp"

#include "winglbm/app/plan.hpp"

namespace winglbm {

template <class T>
Simulation<T>::Simulation(MPI_Comm comm, const RunPlan& plan) {
  if (plan.two_level) {
    grid_ = std::make_unique<TwoLevelGrid<T>>(comm, *plan.two_level);
  } else {
    single_ = std::make_unique<Level<T>>(comm, plan.level);
  }
  if (plan.config.case_.model == Model::revolving || plan.config.case_.model == Model::flapping) {
    body_ = std::make_unique<WingBody>(plan.config);
    Level<T>& finest = grid_ ? grid_->fine() : *single_;
    ib_ = std::make_unique<ib::MultiDirectForcing<T>>(finest.decomposition(),
                                                      plan.config.ib.iterations);
  }
}

template <class T>
void Simulation<T>::immersed_boundary(Level<T>& level, long long step,
                                      const std::array<int, 3>& origin) {
  if (!ib_) return;
  // The points at the new time t + 1 (eqs. (A.13)-(A.17) use X_k(t + dt), U_k(t + dt)).
  const auto& pts = body_->in_level(double(step), origin);
  const ib::ForcingResult r = ib_->apply(level.populations(), pts);
  samples_.push_back({step, r.force, r.power, r.rms_slip});
}

template <class T>
void Simulation<T>::advance() {
  samples_.clear();
  if (grid_) {
    const std::array<int, 3> origin = block_origin();
    grid_->step([&](int substep) { immersed_boundary(grid_->fine(), step_ + substep, origin); });
    step_ += 2;
  } else {
    single_->step();
    ++step_;
    immersed_boundary(*single_, step_, {0, 0, 0});
  }
}

template <class T>
double Simulation<T>::kinetic_energy_density() const {
  if (grid_) {
    const Index3& w = grid_->block().domain_cells;
    return grid_->kinetic_energy() / (double(w[0]) * w[1] * w[2]);
  }
  const Index3& n = single_->decomposition().global;
  return single_->kinetic_energy() / (double(n[0]) * n[1] * n[2]);
}

template <class T>
void Simulation<T>::restore_interface() {
  if (grid_) grid_->rebuild_interface();
}

template <class T>
double Simulation<T>::updates_per_advance() const {
  if (grid_) return grid_->updates_per_step();
  const Index3& n = single_->decomposition().global;
  return double(n[0]) * n[1] * n[2];
}

template <class T>
std::array<int, 3> Simulation<T>::block_origin() const {
  if (!grid_) return {0, 0, 0};
  const Index3& o = grid_->block().origin;
  return {o[0], o[1], o[2]};
}

template <class T>
std::vector<LevelView<T>> Simulation<T>::levels() const {
  if (!grid_) return {{"coarse", single_.get(), LevelPlacement{{0, 0, 0}, 1.0}}};
  const Index3& o = grid_->block().origin;
  return {
      {"coarse", &grid_->coarse(), LevelPlacement{{0, 0, 0}, 2.0}},
      {"fine", &grid_->fine(), LevelPlacement{{double(o[0]), double(o[1]), double(o[2])}, 1.0}}};
}

template <class T>
std::vector<CheckpointLevel<T>> Simulation<T>::checkpoint_levels() {
  if (!grid_) return {{"coarse", single_.get()}};
  return {{"coarse", &grid_->coarse()}, {"fine", &grid_->fine()}};
}

template <class T>
void Simulation<T>::set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) {
  if (grid_)
    grid_->set_equilibrium(state);
  else
    single_->set_equilibrium(state);
}

template class Simulation<double>;
template class Simulation<float>;

}  // namespace winglbm
