#include "winglbm/app/force_row.hpp"

namespace winglbm {

namespace {

using S = ForceSample;
constexpr ForceColumn kColumns[] = {
    {"step", false, [](const S& s) { return double(s.step.step); }},
    {"t_over_T", false, [](const S& s) { return double(s.step.step) / s.period_steps; }},
    {"Fx", false, [](const S& s) { return s.step.force.x(); }},
    {"Fy", false, [](const S& s) { return s.step.force.y(); }},
    {"Fz", false, [](const S& s) { return s.step.force.z(); }},
    {"P", false, [](const S& s) { return s.step.power; }},
    {"CL", false, [](const S& s) { return s.coefficients.CL; }},
    {"CT", false, [](const S& s) { return s.coefficients.CT; }},
    {"CP", false, [](const S& s) { return s.coefficients.CP; }},
    {"rms_slip", false, [](const S& s) { return s.step.rms_slip; }},
    {"P_rel", true, [](const S& s) { return s.step.power_rel; }},
    {"body_x", true, [](const S& s) { return s.step.body.centre.x(); }},
    {"body_y", true, [](const S& s) { return s.step.body.centre.y(); }},
    {"body_z", true, [](const S& s) { return s.step.body.centre.z(); }},
    {"body_vx", true, [](const S& s) { return s.step.body.velocity.x(); }},
    {"body_vy", true, [](const S& s) { return s.step.body.velocity.y(); }},
    {"body_vz", true, [](const S& s) { return s.step.body.velocity.z(); }},
};

}  // namespace

std::vector<std::string> force_columns(bool moving) {
  std::vector<std::string> names;
  for (const ForceColumn& c : kColumns)
    if (moving || !c.moving_only) names.emplace_back(c.name);
  return names;
}

std::vector<double> force_row(const ForceSample& sample, bool moving) {
  std::vector<double> row;
  for (const ForceColumn& c : kColumns)
    if (moving || !c.moving_only) row.push_back(c.value(sample));
  return row;
}

}  // namespace winglbm
