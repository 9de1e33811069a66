#include "winglbm/app/solver_grid.hpp"

#include <stdexcept>

#include "winglbm/app/plan.hpp"
#include "winglbm/app/run_profile.hpp"

namespace winglbm {

namespace {

template <class T>
class UniformGrid final : public SolverGrid<T> {
 public:
  UniformGrid(MPI_Comm comm, const LevelSpec& spec) : level_(comm, spec) {}

  void step(const std::function<void(int)>& after_fine_step) override {
    level_.step();
    after_fine_step(1);
  }
  int fine_steps_per_step() const override { return 1; }
  double updates_per_step() const override { return cells(); }
  Level<T>& finest() override { return level_; }
  const Level<T>& finest() const override { return level_; }
  const Decomposition& finest_decomposition() const override { return level_.decomposition(); }
  BlockShiftCounts shift_block(const Index3&) override {
    throw std::logic_error("one uniform level has no block to shift");
  }
  double kinetic_energy_density() const override { return level_.kinetic_energy() / cells(); }
  void measure_energy_in_next_step() override { level_.measure_energy_in_next_step(); }
  double swept_energy_density() const override {
    const double e = level_.swept_energy();
    double total = 0;
    MPI_Allreduce(&e, &total, 1, MPI_DOUBLE, MPI_SUM, level_.decomposition().comm);
    return total / cells();
  }
  Eigen::Vector3d momentum() override {
    Eigen::Vector3d local(0, 0, 0), total(0, 0, 0);
    for_each_node(Box{{0, 0, 0}, level_.populations().interior()}, [&](int x, int y, int z) {
      const d3q15::Moments m = level_.moments_at(x, y, z);
      local += Eigen::Vector3d(m.ux, m.uy, m.uz);
    });
    MPI_Allreduce(local.data(), total.data(), 3, MPI_DOUBLE, MPI_SUM, level_.decomposition().comm);
    return total;
  }
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) override {
    level_.set_equilibrium(state);
  }
  std::vector<LevelView<T>> levels() override {
    return {{"coarse", &level_, LevelPlacement{{0, 0, 0}, 1.0}}};
  }
  std::vector<CheckpointLevel<T>> checkpoint_levels() override { return {{"coarse", &level_}}; }
  std::vector<LevelView<T>> levels_as_swept() const override {
    return {{"coarse", &level_, LevelPlacement{{0, 0, 0}, 1.0}}};
  }
  void measure_health_in_next_step(std::vector<std::vector<AxisCover>> covers) override {
    level_.measure_health_in_next_step(std::move(covers.at(0)));
  }
  std::vector<RowHealth::Summary> swept_health() const override {
    return {level_.swept_health().summary()};
  }
  void set_profile(RunProfile* p) override {
    level_.set_halo_timer(p ? p->halo_seconds(false) : nullptr);
  }

 private:
  double cells() const {
    const Index3& n = level_.decomposition().global;
    return double(n[0]) * n[1] * n[2];
  }
  Level<T> level_;
};

template <class T>
class RefinedGrid final : public SolverGrid<T> {
 public:
  RefinedGrid(MPI_Comm comm, const TwoLevelSpec& spec) : grid_(comm, spec) {}

  void step(const std::function<void(int)>& after_fine_step) override {
    grid_.step(after_fine_step);
  }
  int fine_steps_per_step() const override { return 2; }
  void pair_next_two_steps() override { grid_.pair_next_two_steps(); }
  bool in_pair() const override { return grid_.in_pair(); }
  bool can_pair_next() const override { return grid_.can_pair_next(); }
  double updates_per_step() const override { return grid_.updates_per_step(); }
  Level<T>& finest() override { return grid_.fine(); }
  const Level<T>& finest() const override { return grid_.fine(); }
  const Decomposition& finest_decomposition() const override { return grid_.fine_decomposition(); }
  const BlockGeometry* block() const override { return &grid_.block(); }
  BlockShiftCounts shift_block(const Index3& by) override { return grid_.shift_block(by); }
  double kinetic_energy_density() const override { return grid_.kinetic_energy() / cells(); }
  void measure_energy_in_next_step() override { grid_.measure_energy_in_next_step(); }
  double swept_energy_density() const override { return grid_.swept_energy() / cells(); }
  Eigen::Vector3d momentum() override {
    grid_.coarse();  // the coarse nodes under the block restricted if the fine level changed
    const std::array<double, 3> m = grid_.momentum();
    return {m[0], m[1], m[2]};
  }
  void set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) override {
    grid_.set_equilibrium(state);
  }
  void restore_interface() override { grid_.rebuild_interface(); }
  std::vector<LevelView<T>> levels() override {
    const Index3& o = grid_.block().origin;
    return {
        {"coarse", &grid_.coarse(), LevelPlacement{{0, 0, 0}, 2.0}},
        {"fine", &grid_.fine(), LevelPlacement{{double(o[0]), double(o[1]), double(o[2])}, 1.0}}};
  }
  std::vector<CheckpointLevel<T>> checkpoint_levels() override {
    return {{"coarse", &grid_.coarse_for_update()}, {"fine", &grid_.fine()}};
  }
  std::vector<LevelView<T>> levels_as_swept() const override {
    const Index3& o = grid_.block().origin;
    return {
        {"coarse", &grid_.coarse_as_swept(), LevelPlacement{{0, 0, 0}, 2.0}},
        {"fine", &grid_.fine(), LevelPlacement{{double(o[0]), double(o[1]), double(o[2])}, 1.0}}};
  }
  void measure_health_in_next_step(std::vector<std::vector<AxisCover>> covers) override {
    grid_.measure_health_in_next_step(std::move(covers.at(0)), std::move(covers.at(1)));
  }
  std::vector<RowHealth::Summary> swept_health() const override {
    return {grid_.coarse_as_swept().swept_health().summary(),
            grid_.fine().swept_health().summary()};
  }
  void set_profile(RunProfile* p) override {
    grid_.set_profile(p ? p->two_level() : nullptr);
    grid_.set_halo_timers(p ? p->halo_seconds(true) : nullptr,
                          p ? p->halo_seconds(false) : nullptr);
  }

 private:
  double cells() const {
    const Index3& w = grid_.block().domain_cells;
    return double(w[0]) * w[1] * w[2];
  }
  TwoLevelGrid<T> grid_;
};

}  // namespace

template <class T>
std::unique_ptr<SolverGrid<T>> make_solver_grid(MPI_Comm comm, const RunPlan& plan) {
  if (plan.two_level) return std::make_unique<RefinedGrid<T>>(comm, *plan.two_level);
  return std::make_unique<UniformGrid<T>>(comm, plan.level);
}

template std::unique_ptr<SolverGrid<double>> make_solver_grid(MPI_Comm, const RunPlan&);
template std::unique_ptr<SolverGrid<float>> make_solver_grid(MPI_Comm, const RunPlan&);

}  // namespace winglbm
