#include <cstdio>

#include "winglbm/app/commands.hpp"
#include "winglbm/app/plan.hpp"

namespace winglbm {

int check_command(const CheckOptions& options, MPI_Comm world) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world, &rank);
  MPI_Comm_size(world, &size);
  try {
    const Config config = load_config(options.config_path, options.overrides);
    const RunPlan plan = plan_run(config, options.ranks > 0 ? options.ranks : size);
    const EstimateRate rate = estimate_rate(plan);  // a malformed calibration file: exit 2
    if (rank == 0 && options.json)
      std::printf("%s", describe_json(plan, rate).c_str());
    else if (rank == 0)
      std::printf("%s%s: ok\n", describe(plan, rate).c_str(), options.config_path.c_str());
    return 0;
  } catch (const ConfigError& e) {
    if (rank == 0) std::fprintf(stderr, "winglbm: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace winglbm
