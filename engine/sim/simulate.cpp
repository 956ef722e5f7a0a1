#include "engine/sim/simulate.hpp"

#include <chrono>
#include <cmath>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "engine/dynamics/integrator.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_equilibrium.hpp"
#include "engine/sim/knee_measures.hpp"
#include "engine/sim/quasi_static.hpp"

namespace tkasim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kStartIterations = 300;  // Newton iterations for the start equilibrium
constexpr long kMaxHoldSteps = 10000;  // integrator steps allowed in the hold (see below)

// The knee's equations with a wall-clock deadline: once it has passed (checked every 64 calls),
// every evaluation fails, so that an integrator crawling inside one output interval stops too.
// Before the deadline it forwards unchanged: a run within its limit is not affected.
class DeadlineSystem : public OdeSystem {
 public:
  DeadlineSystem(KneeSystem& system, Clock::time_point start, double limit_s)
      : system_(system),
        deadline_(start + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(limit_s))),
        limited_(limit_s > 0) {}
  int size() const override { return system_.size(); }
  bool calcDerivative(double t, const double* y, double* ydot) override {
    if (limited_ && (expired_ || (++calls_ % 64 == 0 && Clock::now() > deadline_))) {
      expired_ = true;
      return false;
    }
    return system_.calcDerivative(t, y, ydot);
  }
  bool providesJacobian() const override { return system_.providesJacobian(); }
  bool calcJacobian(double t, const double* y, double* jacobian) override {
    if (limited_ && expired_) return false;
    return system_.calcJacobian(t, y, jacobian);
  }
  bool expired() const { return expired_; }

 private:
  KneeSystem& system_;
  Clock::time_point deadline_;
  bool limited_;
  bool expired_ = false;
  long calls_ = 0;
};

// Why the run cannot go on after this evaluation, or empty.
std::pair<RunStatus, std::string> checkEvaluation(const KneeModel& m, const KneeData& s,
                                                  const KneeMeasures& measures) {
  for (int side = 0; side < 2; ++side) {
    const ContactPairModel* tf =
        m.findPair(side == 0 ? ContactRole::MedialTibiofemoral : ContactRole::LateralTibiofemoral);
    if (!tf) continue;
    const Vec3 low = measures.calcLowestPoint_T(s, side);
    const HeightSurface* surface = tf->surface;
    const Vec3 p_S = surface->X_BS().inverse() * (s.tibia.X_WB.inverse() * s.insert.X_WB * low);
    // the insert frame is used directly for fixed bearings; mobile bearings rotate with it
    if (!surface->hull().contains(Vec2(p_S.x(), p_S.z()), 0.003))
      return {RunStatus::FemurOffInsert,
              std::string(side == 0 ? "medial" : "lateral") +
                  " condyle's lowest point left its plateau at t = " + std::to_string(s.t) + " s"};
    if (p_S.y() - surface->calcHeight(p_S.x(), p_S.z()) > 0.015)
      return {RunStatus::FemurOffInsert,
              "the femur separated from the insert by more than 15 mm at t = " +
                  std::to_string(s.t) + " s"};
  }
  return {RunStatus::Completed, {}};
}

// Absolute tolerances per state: positions and velocities as given; angles (quaternion
// components, rad) and angular velocities take the same numbers per metre; the controller's
// force integral 1 N per mm of position tolerance.
Eigen::VectorXd calcAbsoluteTolerances(const IntegratorParams& p) {
  const double pos = p.abs_tol_mm * units::kMm, vel = p.abs_tol_velocity_mm_s * units::kMm;
  Eigen::VectorXd tol(kStateSize);
  for (int body : {kFemurState, kPatellaState}) {
    tol.segment<3>(body).setConstant(pos);
    tol.segment<4>(body + 3).setConstant(pos);
    tol.segment<3>(body + 7).setConstant(vel);
    tol.segment<3>(body + 10).setConstant(vel);
  }
  tol(kInsertState) = pos;
  tol(kInsertState + 1) = vel;
  tol(kTibiaAxialState) = pos;
  tol(kTibiaAxialState + 1) = vel;
  tol(kControlState) = 1e3 * pos;  // N
  tol(kControlState + 1) = vel;    // rad/s
  tol(kControlState + 2) = pos;
  tol(kControlState + 3) = pos;  // m
  return tol;
}

}  // namespace

IntegratorOptions makeKneeIntegratorOptions(const IntegratorParams& p) {
  IntegratorOptions opts;
  opts.rel_tol = p.rel_tol;
  opts.abs_tol_per_state = calcAbsoluteTolerances(p);
  opts.max_step = p.max_step_s;
  opts.initial_step = 1e-5;
  opts.max_order = p.max_order;
  opts.jacobian = p.jacobian == "difference_quotient" ? CvodeJacobian::DifferenceQuotient
                                                      : CvodeJacobian::System;
  return opts;
}

RunResult simulate(const ModelConfig& config, const RunOptions& options) {
  const auto wallStart = Clock::now();
  RunResult result;
  KneeModel model;
  try {
    model = KneeModel::build(config);
  } catch (const InputError& e) {
    result.status = RunStatus::InputRejected;
    result.message = e.what();
    return result;
  }
  if (config.activity.solver == "quasi_static") return solveQuasiStatic(model, config, options);
  result.body_weight_N = model.body_weight;
  const Activity activity(config.activity, model.ankle_T);
  KneeSystem system(model, activity);
  InitialPose pose = findInitialPose(system);
  Eigen::VectorXd y = pose.y;
  const double t0 = activity.startTime(), t1 = activity.endTime();
  // activity.start_pose = "equilibrium" (issue 16): the static equilibrium at the start flexion
  // (Newton's last iterate: where the residual stalls at a kink of the contact, within a few N
  // of it), and the hold lets the dynamics settle what is left and the controller lock on; a hold
  // that needs more than kMaxHoldSteps plus its length at the largest step ends the run
  // (not_converged) instead of crawling.
  long startEvaluations = 0;   // the start equilibrium's residual evaluations (one RHS each)
  long maxHoldSteps = -1;      // -1: no limit (the seated start's settle)
  double startResidual = NAN;  // [N] max |R| left at the start pose
  if (config.activity.start_pose == "equilibrium") {
    KneeEquilibrium equilibrium(model, system.calibration());
    Eigen::VectorXd x;
    NewtonOptions startOptions;
    startOptions.tolerance = config.activity.quasi_static_tolerance_N;
    startOptions.max_iterations = kStartIterations;
    const NewtonResult start =
        solveStartEquilibrium(equilibrium, model, activity, t0, pose, startOptions, x);
    startEvaluations = start.residual_evaluations;
    startResidual = start.residual_norm;
    y = equilibrium.calcDynamicState(x);
    maxHoldSteps = kMaxHoldSteps + static_cast<long>((0 - t0) / config.integrator.max_step_s);
  }

  const IntegratorOptions opts = makeKneeIntegratorOptions(config.integrator);
  DeadlineSystem limited(system, wallStart, options.wall_time_limit_s);
  std::unique_ptr<Integrator> integrator = makeIntegrator(config.integrator.method, limited, opts);
  integrator->reset(t0, y);

  KneeMeasures measures(model);
  const KneeData& data = system.data();
  Eigen::VectorXd ydot(kStateSize);
  const double dt = 1.0 / config.output.sample_rate_Hz;
  const long nSamples = static_cast<long>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  double saturatedSince = NAN, contactSeconds = 0;
  long contactEvaluations = 0;
  for (long k = 0; k < nSamples; ++k) {
    const double t = std::min(t1, t0 + k * dt);
    if (k > 0) {
      const AdvanceResult r = integrator->advanceTo(t, y);
      if (!r.ok && limited.expired()) {
        result.status = RunStatus::WallTimeLimit;
        result.message = "wall-time limit of " + std::to_string(options.wall_time_limit_s) +
                         " s reached at t = " + std::to_string(integrator->time()) + " s";
        break;
      }
      if (!r.ok) {
        result.status = y.allFinite() ? RunStatus::Diverged : RunStatus::NotANumber;
        result.message =
            "integration stopped at t = " + std::to_string(integrator->time()) + " s: " + r.message;
        break;
      }
    }
    if (t <= 0 && maxHoldSteps >= 0 && integrator->stats().steps > maxHoldSteps) {
      result.status = RunStatus::NotConverged;
      result.message = "the start did not settle: " + std::to_string(integrator->stats().steps) +
                       " integrator steps in the hold by t = " + std::to_string(t) +
                       " s, from a start pose whose static residual was " +
                       std::to_string(startResidual) + " N";
      break;
    }
    if (!y.allFinite() || !system.evaluate(t, y.data(), ydot.data(), true)) {
      result.status = RunStatus::NotANumber;
      result.message =
          "the state or its derivative is not finite at t = " + std::to_string(t) + " s";
      break;
    }
    contactSeconds += data.contact_seconds;
    ++contactEvaluations;
    measures.record(data);
    result.end_time_s = t;
    const auto [status, why] = checkEvaluation(model, data, measures);
    if (status != RunStatus::Completed) {
      result.status = status;
      result.message = why;
      break;
    }
    if (data.control.saturated) {
      if (std::isnan(saturatedSince)) saturatedSince = t;
      if (t - saturatedSince > model.saturation_time_limit) {
        result.status = RunStatus::ControllerSaturated;
        result.message =
            "the quadriceps force stayed at its cap from t = " + std::to_string(saturatedSince) +
            " s";
        break;
      }
    } else {
      saturatedSince = NAN;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    if (options.wall_time_limit_s > 0 && wall > options.wall_time_limit_s) {
      result.status = RunStatus::WallTimeLimit;
      result.message = "wall-time limit of " + std::to_string(options.wall_time_limit_s) +
                       " s reached at t = " + std::to_string(t) + " s";
      break;
    }
  }
  result.channels = measures.takeChannels();
  const IntegratorStats& st = integrator->stats();
  result.stats.rhs_evaluations = st.rhs_evaluations + startEvaluations;
  result.stats.steps = st.steps;
  result.stats.rejected_steps = st.rejected_steps;
  result.stats.jacobian_evaluations = st.jacobian_evaluations;
  result.stats.lu_factorisations = st.lu_factorisations;
  result.stats.wall_time_s = std::chrono::duration<double>(Clock::now() - wallStart).count();
  // contact share: time per sampled evaluation's contact part times all evaluations
  if (contactEvaluations > 0 && result.stats.wall_time_s > 0)
    result.stats.contact_time_share =
        std::min(1.0, contactSeconds / contactEvaluations *
                          static_cast<double>(st.rhs_evaluations) / result.stats.wall_time_s);
  return result;
}

}  // namespace tkasim
