// The quasi-static solver (issue 13; force-dependent kinematics in AnyBody's words): the knee's
// static equilibrium (knee_equilibrium.hpp) at each output flexion of the activity instead of
// its forward dynamics, on the same model, stages and output channels.
// Flexion path: the activity's moves (activity.hpp) in order, sampled every
// activity.quasi_static_step_deg (the last sample of a move at its end flexion); a sample's time
// is the time at which the activity's desired flexion passes it (no settling: the first sample
// is the start flexion at t = 0), and the tibia is where the activity puts it then, at rest.
// At each sample Newton (engine/statics/newton_solver.hpp, tolerance
// activity.quasi_static_tolerance_N on the residual, Broyden-updated Jacobian by stages)
// starts from the previous equilibrium extrapolated along the path (then, if that fails, from
// the previous equilibrium itself, then over halved flexion steps). The first pose starts from
// the seated initial pose (initial_pose.hpp), which also sets the ligaments' rest lengths and the
// hip's rest position. The VM share of VM + VL stays at controller.vm_share_initial: the dynamic
// solver's VM/VL controller is a slow drift corrector (it moves the share by the ML drift of the
// patellar dome over seconds), with no static counterpart that the sparse patellofemoral contact
// keeps well posed (solving for the share that holds the dome at its seat stalls at kinks of
// that contact); a dynamic bend's share drifts from 0.40 to about 0.22 by 120 deg, which moves
// the condyles by less than 0.15 mm (quasi_static_test: a slow frictionless dynamic bend with the
// controller on agrees within 0.14 mm; the larger offsets of a frictional one are friction's).
// Outputs: every channel of a dynamic run (output_channels.hpp) plus "newton_iterations" and
// "equilibrium_residual" [N] per sample. Statuses: not_converged (with the flexion and the
// residual) when no equilibrium is found, controller_saturated when the quadriceps force needed
// exceeds its cap, wall_time_limit; the samples before are kept.
#pragma once

#include <functional>
#include <string>

#include "engine/model/knee_model.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/activity.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_equilibrium.hpp"
#include "engine/sim/run_result.hpp"
#include "engine/sim/simulate.hpp"
#include "engine/statics/newton_solver.hpp"

namespace tkasim {

// The static equilibrium at time t of the hold at the activity's start flexion (the tibia where
// the activity puts it then, at rest): Newton with `options` (allow many iterations: the seated
// pose is far from it, the femur sinks into the insert and the patella turns into its groove)
// from the seated initial pose `seated` (initial_pose.hpp) with the quadriceps force of its
// static estimate. The quasi-static solver's first pose and the dynamic solver's
// start (activity.start_pose = "equilibrium", issue 16). x returns the last accepted iterate's
// unknowns (knee_equilibrium.hpp), converged or not: every accepted step lowers |R|, so it is
// never further from equilibrium than the seated pose.
NewtonResult solveStartEquilibrium(KneeEquilibrium& equilibrium, const KneeModel& model,
                                   const Activity& activity, double t, const InitialPose& seated,
                                   const NewtonOptions& options, Eigen::VectorXd& x);

// The dynamic relaxation of the start (the fallback of the quasi-static solver's first pose when
// Newton from the seated pose stalls; dynamic relaxation in the sense of Day 1965, here with the
// knee's own damped dynamics): the dynamic solver's hold at the start flexion from the seated
// pose `seated`, over [activity.startTime(), 0] (the activity's settle_s) or, without a hold,
// over [-0.5 s, 0], integrated as a dynamic run (system's model, config's integrator). Returns
// false with `message` when the integration fails or `expired` (checked every 0.05 s of
// simulated time) says the wall-time limit has passed. On success y is the state at t = 0 and
// system.data() its evaluation (the flexion drive there: KneeEquilibrium::calcDriveOf).
// rhs_evaluations: the integrator's.
// Why: on the DM model (studies/models/dm_cr.toml) Newton from the seated pose stalls in a local
// minimum of |R| at 18 N (a patella 2 mm low, 0.06 rad mis-flexed, quadriceps 139 N instead of
// 245 N: the patella's flexion with the quadriceps force is the system's softest direction and
// its sparse patellofemoral contact (10 points) makes it piecewise linear); from the relaxed state
// Newton converges in a few iterations.
bool relaxStartDynamically(KneeSystem& system, const ModelConfig& config, const InitialPose& seated,
                           const std::function<bool()>& expired, Eigen::VectorXd& y,
                           long& rhs_evaluations, std::string& message);

// Solves config's activity on `model` (built from config) quasi-statically (simulate() calls it
// for activity.solver = "quasi_static"; config.activity.solver is not read). The wall time
// counts from this call.
RunResult solveQuasiStatic(const KneeModel& model, const ModelConfig& config,
                           const RunOptions& options = {});

}  // namespace tkasim
