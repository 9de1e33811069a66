#include "winglbm/app/step_history.hpp"

#include <cmath>
#include <cstdio>

#include "winglbm/app/force_row.hpp"
#include "winglbm/app/plan.hpp"

namespace winglbm {

namespace {

template <class T>
class ForceHistory final : public StepHistory<T> {
 public:
  ForceHistory(const RunPlan& plan, bool moving, PeriodAverager& averager, FlightAverager* flight)
      : scales_{plan.derived.U_ref, double(plan.config.grid.L_cells)},
        period_steps_(plan.config.time.period_steps),
        every_(plan.config.output.forces_every_steps),
        moving_(moving),
        averager_(averager),
        flight_(flight) {}

  const char* file_name() const override { return "forces.h5"; }
  std::vector<std::string> columns() const override { return force_columns(moving_); }
  void record(Simulation<T>& sim, long long, TimeSeriesWriter* series) override {
    for (const StepSample& s : sim.samples()) {
      last_ = coefficients({s.force.x(), s.force.y(), s.force.z()}, s.power, scales_);
      averager_.add(s.step, last_);
      if (flight_)
        flight_->add(s.step, {s.body.velocity.x(), s.body.velocity.y(), s.body.velocity.z()},
                     s.body.centre.y(), s.force.y());
      if (series && s.step % every_ == 0)
        series->append(force_row({s, last_, period_steps_}, moving_));
    }
  }
  bool finite() const override { return force_finite(); }
  bool force_finite() const override { return std::isfinite(last_.CL); }
  std::string progress() const override {
    char text[96];
    std::snprintf(text, sizeof text, "CL %.4f  CP %.4f", last_.CL, last_.CP);
    return text;
  }

 private:
  CoefficientScales scales_;
  int period_steps_, every_;
  bool moving_;
  PeriodAverager& averager_;
  FlightAverager* flight_;
  Coefficients last_{};
};

template <class T>
class EnergyHistory final : public StepHistory<T> {
 public:
  EnergyHistory(const RunPlan& plan, double energy_start)
      : scale_(1.0 / (plan.derived.U_ref * plan.derived.U_ref)),
        period_steps_(plan.config.time.period_steps),
        every_(plan.config.output.forces_every_steps),
        energy_(energy_start) {}

  const char* file_name() const override { return "history.h5"; }
  std::vector<std::string> columns() const override {
    return {"step", "t_over_T", "kinetic_energy"};
  }
  void start(TimeSeriesWriter* series) override {
    if (series) series->append({0.0, 0.0, energy_});
  }
  // A due step's energy is taken by the sweeps of the advance after it (no pass of its own
  // over memory), so its row is written one advance late; complete() writes an owed row from a
  // pass of its own, the same number to the last bit (lbm/row_energy.hpp).
  void record(Simulation<T>& sim, long long before, TimeSeriesWriter* series) override {
    if (owed_ == before) {  // the advance just taken measured the state of step `before`
      energy_ = sim.swept_energy_density() * scale_;
      append(series);
    }
    const long long step = sim.step();
    if (step / every_ == before / every_) return;
    owed_ = step;
    sim.measure_energy_in_next_advance();
  }
  void complete(Simulation<T>& sim, TimeSeriesWriter* series) override {
    if (owed_ < 0) return;
    energy_ = sim.kinetic_energy_density() * scale_;
    append(series);
  }
  bool finite() const override { return std::isfinite(energy_); }
  bool reads_levels() const override { return true; }
  std::string progress() const override {
    char text[96];
    std::snprintf(text, sizeof text, "E/U^2 %.4e", energy_);
    return text;
  }

 private:
  void append(TimeSeriesWriter* series) {
    if (series) series->append({double(owed_), double(owed_) / period_steps_, energy_});
    owed_ = -1;
  }

  double scale_;
  int period_steps_, every_;
  double energy_;
  long long owed_ = -1;  // the step whose row is not written yet
};

}  // namespace

template <class T>
std::unique_ptr<StepHistory<T>> make_force_history(const RunPlan& plan, bool moving,
                                                   PeriodAverager& averager,
                                                   FlightAverager* flight) {
  return std::make_unique<ForceHistory<T>>(plan, moving, averager, flight);
}

template <class T>
std::unique_ptr<StepHistory<T>> make_energy_history(const RunPlan& plan, double energy_start) {
  return std::make_unique<EnergyHistory<T>>(plan, energy_start);
}

template std::unique_ptr<StepHistory<double>> make_force_history(const RunPlan&, bool,
                                                                 PeriodAverager&, FlightAverager*);
template std::unique_ptr<StepHistory<float>> make_force_history(const RunPlan&, bool,
                                                                PeriodAverager&, FlightAverager*);
template std::unique_ptr<StepHistory<double>> make_energy_history(const RunPlan&, double);
template std::unique_ptr<StepHistory<float>> make_energy_history(const RunPlan&, double);

}  // namespace winglbm
