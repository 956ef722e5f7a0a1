// The default case function of studies: tkasim::simulate with a per-case wall-time limit.
#pragma once

#include "study/runner/study_runner.hpp"

namespace tkasim::study {

// wall_time_limit_s <= 0: no limit. A run over the limit ends with status wall_time_limit.
CaseFunction makeSimulateFunction(double wall_time_limit_s);

}  // namespace tkasim::study
