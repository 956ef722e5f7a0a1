// The outcome of one simulation: its status, sampled output channels with units, and statistics.
// Channels all have the same length (one value per output sample); "time" [s] comes first.
// Channel names, units and meanings are listed in results/README.md.
#pragma once

#include <string>
#include <vector>

namespace tkasim {

enum class RunStatus {
  Completed,            // the activity ran to its end
  NotANumber,           // a state or force became NaN/Inf
  Diverged,             // the integrator could not continue (step too small, too many failures)
  FemurOffInsert,       // a condyle left its plateau's hull or the femur separated from the tibia
  ControllerSaturated,  // the quadriceps force stayed at its cap for too long
  WallTimeLimit,        // the run exceeded its wall-time limit
  InputRejected,        // the model could not be built (bad input); message says why
  NotConverged,  // quasi-static: no equilibrium found at a flexion (message: flexion, residual)
};

std::string toString(RunStatus status);
RunStatus parseRunStatus(const std::string& name);  // inverse of toString; throws InputError

struct Channel {
  std::string name;
  std::string unit;         // "s", "deg", "mm", "N", "mm^2", "1", ...
  std::string description;  // one line
  std::vector<double> values;
};

struct RunStats {
  double wall_time_s = 0.0;
  long rhs_evaluations = 0;
  long steps = 0;
  long rejected_steps = 0;
  double contact_time_share = 0.0;  // share of the wall time spent in contact evaluation
  long jacobian_evaluations = 0;    // Jacobians computed
  long lu_factorisations = 0;       // dynamic (cvode_bdf): Newton-matrix factorisations
};

struct RunResult {
  RunStatus status = RunStatus::Completed;
  std::string message;      // empty when completed; otherwise why the run stopped
  double end_time_s = 0.0;  // simulated time reached
  double body_weight_N = 0.0;
  std::vector<Channel> channels;  // partial when status != Completed (kept, marked by status)
  RunStats stats;

  const Channel* findChannel(const std::string& name) const;
  std::size_t sampleCount() const { return channels.empty() ? 0 : channels.front().values.size(); }
};

}  // namespace tkasim
