// Per-stroke statistics of free flight (paper section 6.3.3, figures 14 and 15): the mean
// body velocity, the climb over the stroke, and the largest instantaneous lift F_L,max with
// its phase t/T. Periods are those of PeriodAverager: (k - 1) T < t <= k T.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

namespace winglbm {

struct FlightPeriod {
  int period = 0;
  std::array<double, 3> mean_velocity{0, 0, 0};  // lattice units
  double climb = 0;                              // y(kT) - y((k-1)T), fine cells
  double max_lift = 0;                           // F_L,max = max F.e_y, lattice units
  double max_lift_t_over_T = 0;                  // its time
  int samples = 0;
};

class FlightAverager {
 public:
  FlightAverager(int period_steps, double start_y) : period_steps_(period_steps) {
    open_start_y_ = start_y;
    reset_open();
  }
  // The sample of fine step `step` (steps increase by one): the body state the forcing used
  // and the lift F.e_y it produced.
  void add(long long step, const std::array<double, 3>& velocity, double y, double lift) {
    for (int a = 0; a < 3; ++a) open_.mean_velocity[a] += velocity[a];
    if (lift > open_.max_lift) {
      open_.max_lift = lift;
      open_.max_lift_t_over_T = double(step) / period_steps_;
    }
    ++open_.samples;
    if (step % period_steps_ != 0) return;
    FlightPeriod p = open_;
    p.period = int(step / period_steps_);
    for (double& v : p.mean_velocity) v /= p.samples;
    p.climb = y - open_start_y_;
    done_.push_back(p);
    open_start_y_ = y;
    reset_open();
  }
  const std::vector<FlightPeriod>& periods() const { return done_; }

  // Everything a restart needs, as one flat list (checkpoint attribute), and back.
  std::vector<double> save() const {
    std::vector<double> v{open_start_y_,          open_.mean_velocity[0], open_.mean_velocity[1],
                          open_.mean_velocity[2], open_.max_lift,         open_.max_lift_t_over_T,
                          double(open_.samples)};
    for (const FlightPeriod& p : done_)
      v.insert(v.end(),
               {double(p.period), p.mean_velocity[0], p.mean_velocity[1], p.mean_velocity[2],
                p.climb, p.max_lift, p.max_lift_t_over_T, double(p.samples)});
    return v;
  }
  void restore(const std::vector<double>& v) {
    if (v.size() < 7) return;
    open_start_y_ = v[0];
    open_.mean_velocity = {v[1], v[2], v[3]};
    open_.max_lift = v[4];
    open_.max_lift_t_over_T = v[5];
    open_.samples = int(v[6]);
    done_.clear();
    for (std::size_t k = 7; k + 8 <= v.size(); k += 8)
      done_.push_back(
          {int(v[k]), {v[k + 1], v[k + 2], v[k + 3]}, v[k + 4], v[k + 5], v[k + 6], int(v[k + 7])});
  }

 private:
  void reset_open() {
    open_ = FlightPeriod{};
    open_.max_lift = -std::numeric_limits<double>::infinity();
  }
  int period_steps_;
  double open_start_y_ = 0;
  FlightPeriod open_;
  std::vector<FlightPeriod> done_;
};

}  // namespace winglbm
