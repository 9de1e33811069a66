// Aerodynamic performance (paper section 5): lift, thrust and power coefficients from the
// force (A.20) and power (A.21), per-period means, the power-loading coefficient, and the
// dimensional values for air and a small butterfly (DESIGN.md section 1).
#pragma once

#include <array>
#include <vector>

namespace winglbm {

struct CoefficientScales {
  double U_ref = 0;  // lattice units (fine)
  double L = 0;      // wing side in fine cells
  // 1 / (0.5 rho U^2 2 L^2) and 1 / (0.5 rho U^3 2 L^2), rho = 1: eqs. (10), (11)
  double force() const { return 1.0 / (U_ref * U_ref * L * L); }
  double power() const { return 1.0 / (U_ref * U_ref * U_ref * L * L); }
};

struct Coefficients {
  double CL = 0, CT = 0, CP = 0;
};

// C_L = F.e_y / (...) (eqs. 7, 10), C_T = F.e_x / (...), C_P = P / (...) (eq. 11). F is the
// force on the model (A.20) and x is forward, so thrust, the forward force (eq. 14, figure 13),
// is positive when the model is pushed forward.
inline Coefficients coefficients(const std::array<double, 3>& F, double P,
                                 const CoefficientScales& s) {
  return {F[1] * s.force(), F[0] * s.force(), P * s.power()};
}

// Air at 20 C and the wing of Janatella leucodesma, the paper's section 3.1.
struct Dimensional {
  double rho = 1.205;    // kg/m^3
  double nu = 1.512e-5;  // m^2/s
  double L = 18.1e-3;    // m
  double G = 9.80665;    // m/s^2
  double U(double Re) const { return Re * nu / L; }
  double lift_N(double CL, double Re) const { return CL * rho * U(Re) * U(Re) * L * L; }
  double power_W(double CP, double Re) const { return CP * rho * U(Re) * U(Re) * U(Re) * L * L; }
};

struct PeriodMean {
  int period = 0;  // k: the means are over (k - 1) T < t <= k T
  double CL = 0, CT = 0, CP = 0;
  double CPL() const { return CP != 0 ? CL / CP : 0.0; }  // eq. (12)
  int samples = 0;
};

// Accumulates one sample per fine step and closes a period when t reaches k T.
class PeriodAverager {
 public:
  explicit PeriodAverager(int period_steps) : period_steps_(period_steps) {}
  // `step`: the fine step the sample belongs to (t = step). Steps must increase by one.
  void add(long long step, const Coefficients& c);
  const std::vector<PeriodMean>& periods() const { return done_; }
  // The period still open: sums (not means) of CL, CT, CP over its samples so far.
  const PeriodMean& open_sums() const { return open_; }
  // Restores the closed periods and the open period's sums (restart), so a run stopped in
  // mid-period averages over the whole period once continued.
  void restore(const std::vector<PeriodMean>& done, const PeriodMean& open_sums) {
    done_ = done;
    open_ = open_sums;
  }

 private:
  int period_steps_;
  PeriodMean open_;
  std::vector<PeriodMean> done_;
};

}  // namespace winglbm
