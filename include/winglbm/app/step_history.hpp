// The per-step time series of a run (DESIGN.md section 5) and its part of the progress line:
// forces.h5 with wings (force, power, coefficients; the period means and free flight's
// statistics accumulate as its rows are made), history.h5 (kinetic energy) without. Each
// owns its columns and its rows.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "winglbm/analysis/coefficients.hpp"
#include "winglbm/analysis/flight_stats.hpp"
#include "winglbm/app/simulation.hpp"
#include "winglbm/io/time_series.hpp"

namespace winglbm {

template <class T>
class StepHistory {
 public:
  virtual ~StepHistory() = default;
  virtual const char* file_name() const = 0;
  virtual std::vector<std::string> columns() const = 0;
  // The rows of a fresh run's initial state, if the series has any (`series`: rank 0's).
  virtual void start(TimeSeriesWriter* series) { (void)series; }
  // After sim.advance() from fine step `before`: the values of the new steps, and their rows
  // where due (`series` may be null: the ranks other than 0 write nothing).
  virtual void record(Simulation<T>& sim, long long before, TimeSeriesWriter* series) = 0;
  // Rows still owed for steps taken (a history may take a step's value during the next one):
  // written now, before a checkpoint and at the end. Collective.
  virtual void complete(Simulation<T>& sim, TimeSeriesWriter* series) {
    (void)sim;
    (void)series;
  }
  // Whether the newest values are finite; the force alone (true without wings).
  virtual bool finite() const = 0;
  virtual bool force_finite() const { return true; }
  // Whether record() may read the levels between advances (the energy): then no two advances
  // are paired (Simulation::pair_next_two_advances).
  virtual bool reads_levels() const { return false; }
  // Its part of the progress line.
  virtual std::string progress() const = 0;
};

// `flight`: free flight's statistics, else nullptr. The averagers outlive the history.
template <class T>
std::unique_ptr<StepHistory<T>> make_force_history(const RunPlan& plan, bool moving,
                                                   PeriodAverager& averager,
                                                   FlightAverager* flight);
// Rows every forces_every_steps fine steps of E / U_ref^2, the mean kinetic energy density.
template <class T>
std::unique_ptr<StepHistory<T>> make_energy_history(const RunPlan& plan, double energy_start);

}  // namespace winglbm
