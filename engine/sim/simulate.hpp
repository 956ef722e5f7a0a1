// Runs one simulation of a resolved model (activity.solver = "quasi_static": solveQuasiStatic
// of quasi_static.hpp instead of what follows): builds the knee (geometry, ligaments, muscles,
// contact pairs), finds the initial pose, integrates the activity and samples the outputs.
// Never throws for a run that goes wrong: the status and message say why it stopped and the
// samples computed so far are kept. Deterministic: the same model gives bit-identical results.
#pragma once

#include "engine/dynamics/integrator.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/run_result.hpp"

namespace tkasim {

struct RunOptions {
  double wall_time_limit_s = 0.0;  // 0: no limit
};

RunResult simulate(const ModelConfig& config, const RunOptions& options = {});

// The integrator's options of a dynamic run of the knee (the model's integrator section; the
// absolute tolerances per state: positions and velocities as given, angles and angular
// velocities the same numbers per metre, the controller's force integral 1 N per mm of position
// tolerance; CVODE's Jacobian: the knee's own, knee_jacobian.hpp, or SUNDIALS' difference
// quotients, integrator.jacobian). Also the quasi-static solver's dynamic relaxation
// (quasi_static.hpp).
IntegratorOptions makeKneeIntegratorOptions(const IntegratorParams& params);

}  // namespace tkasim
