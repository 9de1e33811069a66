#include "winglbm/analysis/coefficients.hpp"

namespace winglbm {

void PeriodAverager::add(long long step, const Coefficients& c) {
  open_.CL += c.CL;
  open_.CT += c.CT;
  open_.CP += c.CP;
  ++open_.samples;
  if (step % period_steps_ == 0) {
    PeriodMean m = open_;
    m.period = int(step / period_steps_);
    m.CL /= m.samples;
    m.CT /= m.samples;
    m.CP /= m.samples;
    done_.push_back(m);
    open_ = PeriodMean{};
  }
}

}  // namespace winglbm
