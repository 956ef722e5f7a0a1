#include "study/runner/simulate_case.hpp"

#include "engine/sim/simulate.hpp"

namespace tkasim::study {

CaseFunction makeSimulateFunction(double wall_time_limit_s) {
  RunOptions options;
  options.wall_time_limit_s = wall_time_limit_s > 0 ? wall_time_limit_s : 0.0;
  return [options](const ModelConfig& config) { return simulate(config, options); };
}

}  // namespace tkasim::study
