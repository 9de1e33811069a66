#include "winglbm/io/progress.hpp"

#include <cstdio>

namespace winglbm {

Progress::Progress(std::int64_t first_step, std::int64_t total_steps, int period_steps,
                   double cells_per_step, double seconds, bool enabled)
    : total_steps_(total_steps),
      period_steps_(period_steps),
      cells_per_step_(cells_per_step),
      seconds_(seconds),
      enabled_(enabled),
      start_(clock::now()),
      last_(start_),
      last_step_(first_step) {}

bool Progress::due() const {
  return enabled_ && std::chrono::duration<double>(clock::now() - last_).count() >= seconds_;
}

void Progress::report(std::int64_t step, const std::string& extra) {
  if (!enabled_) return;
  const auto now = clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  const double rate = dt > 0 ? double(step - last_step_) / dt : 0.0;
  const double eta = rate > 0 ? double(total_steps_ - step) / rate : 0.0;
  std::printf("step %lld/%lld  t/T %.4f  %.1f steps/s  %.1f MLUPS  ETA %s  %s\n",
              static_cast<long long>(step), static_cast<long long>(total_steps_),
              double(step) / period_steps_, rate, rate * cells_per_step_ / 1e6,
              format_duration(eta).c_str(), extra.c_str());
  std::fflush(stdout);
  last_ = now;
  last_step_ = step;
}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(clock::now() - start_).count();
}

double Progress::mean_mlups(std::int64_t steps_done) const {
  const double t = elapsed_seconds();
  return t > 0 ? double(steps_done) * cells_per_step_ / t / 1e6 : 0.0;
}

std::string format_duration(double seconds) {
  const long long s = static_cast<long long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace winglbm
