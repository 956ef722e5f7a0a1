#include "engine/sim/quasi_static.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "engine/common/units.hpp"
#include "engine/sim/knee_measures.hpp"

namespace tkasim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMaxHalvings = 4;         // a failed flexion step is retried in 2, 4, 8, 16 parts
constexpr int kStartIterations = 1000;  // Newton iterations allowed at the start pose
constexpr double kRelaxSeconds = 0.5;   // relaxation without a hold (activity.settle_s = 0)
constexpr double kRelaxChunk = 0.05;    // [s] between checks of the wall-time limit

struct Sample {
  double t, flexion;  // [s], [rad]
};

// The time in segment s at which the smooth step of activity.hpp reaches `flexion` (monotone in
// t on the segment; bisection to 1e-12 of its duration).
double calcTimeAtFlexion(const Activity::Segment& s, double flexion) {
  if (s.to == s.from) return s.t0;
  const double target = (flexion - s.from) / (s.to - s.from);
  double lo = 0, hi = 1;
  for (int i = 0; i < 42; ++i) {
    const double tau = 0.5 * (lo + hi);
    (tau - std::sin(2 * M_PI * tau) / (2 * M_PI) < target ? lo : hi) = tau;
  }
  return s.t0 + 0.5 * (lo + hi) * (s.t1 - s.t0);
}

// The output flexions of the activity's path (see the header).
std::vector<Sample> listSamples(const Activity& activity, double step) {
  const std::vector<Activity::Segment>& segments = activity.getSegments();
  std::vector<Sample> out{{0.0, activity.calcTarget(0).angle}};
  for (const Activity::Segment& s : segments) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(s.to - s.from) / step - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double flexion = s.from + (s.to - s.from) * k / n;
      out.push_back({k == n ? s.t1 : calcTimeAtFlexion(s, flexion), flexion});
    }
  }
  return out;
}

const Activity::Segment& findSegment(const Activity& activity, double t) {
  for (const Activity::Segment& s : activity.getSegments())
    if (t <= s.t1) return s;
  return activity.getSegments().back();
}

std::string formatDeg(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", units::radToDeg(rad));
  return text;
}

}  // namespace

bool relaxStartDynamically(KneeSystem& system, const ModelConfig& config, const InitialPose& seated,
                           const std::function<bool()>& expired, Eigen::VectorXd& y,
                           long& rhs_evaluations, std::string& message) {
  const double t0 =
      system.activity().startTime() < 0 ? system.activity().startTime() : -kRelaxSeconds;
  std::unique_ptr<Integrator> integrator = makeIntegrator(
      config.integrator.method, system, makeKneeIntegratorOptions(config.integrator));
  y = seated.y;
  integrator->reset(t0, y);
  bool ok = true;
  for (double t = t0; ok && t < 0;) {
    t = std::min(0.0, t + kRelaxChunk);
    const AdvanceResult r = integrator->advanceTo(t, y);
    ok = r.ok;
    if (!ok) message = "the dynamic relaxation of the start pose failed: " + r.message;
    if (ok && expired()) {
      ok = false;
      message = "the wall-time limit was reached in the dynamic relaxation of the start pose";
    }
  }
  rhs_evaluations = integrator->stats().rhs_evaluations;
  if (!ok) return false;
  Eigen::VectorXd ydot(y.size());
  ++rhs_evaluations;
  system.calcDerivative(0, y.data(), ydot.data());
  return true;
}

NewtonResult solveStartEquilibrium(KneeEquilibrium& equilibrium, const KneeModel& model,
                                   const Activity& activity, double t, const InitialPose& seated,
                                   const NewtonOptions& options, Eigen::VectorXd& x) {
  NewtonSolver newton(options);
  equilibrium.setVmShare(model.vm_share_initial);
  equilibrium.setFlexion(t, activity.calcTarget(t).angle, activity.calcTibiaMotion(t));
  x = equilibrium.calcUnknowns(seated.y, equilibrium.calcSeatedDrive(seated.y));
  return newton.solve(equilibrium, x);
}

RunResult solveQuasiStatic(const KneeModel& model, const ModelConfig& config,
                           const RunOptions& options) {
  const auto wallStart = Clock::now();
  RunResult result;
  result.body_weight_N = model.body_weight;
  const Activity activity(config.activity, model.ankle_T);
  KneeSystem system(model, activity);  // for the initial pose and the calibration
  const InitialPose pose = findInitialPose(system);
  const KneeCalibration& calibration = system.calibration();
  KneeEquilibrium equilibrium(model, calibration);
  NewtonOptions newtonOptions;
  newtonOptions.tolerance = config.activity.quasi_static_tolerance_N;
  // Along the path the kept Jacobian is recomputed only when a step fails or after 8 Broyden
  // updates (newton_solver.hpp): a pose that then fails is retried with a fresh one (below).
  newtonOptions.refresh_on_slow_progress = false;
  NewtonSolver newton(newtonOptions);
  NewtonOptions startOptions = newtonOptions;
  startOptions.max_iterations = kStartIterations;

  const std::vector<Sample> samples =
      listSamples(activity, config.activity.quasi_static_step_deg * units::kDeg);
  KneeMeasures measures(model);
  Channel iterations{
      "newton_iterations", "1", "Newton iterations of the equilibrium at this pose", {}};
  Channel residual{"equilibrium_residual",
                   "N",
                   "largest unbalanced force (torques / 50 mm) left at this pose",
                   {}};

  Eigen::VectorXd x;
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(x.size());  // last step's change of x
  double lastStep = 0;
  long evaluations = 0, newtonIterations = 0, jacobians = 0;

  // Solves at (t, flexion) from `start`; on success x, delta and lastStep move on.
  std::size_t k = 0;  // the sample being solved
  auto solveAt = [&](double t, double flexion, const Eigen::VectorXd& start, NewtonResult& out) {
    equilibrium.setFlexion(t, flexion, activity.calcTibiaMotion(t));
    Eigen::VectorXd trial = start;
    out = newton.solve(equilibrium, trial);
    evaluations += out.residual_evaluations;
    newtonIterations += out.iterations;
    jacobians += out.jacobian_evaluations;
    if (!out.converged) return false;
    delta = trial - x;
    x = trial;
    equilibrium.rebase(x);
    return true;
  };
  // The predictor along the path for a step of `step` [rad].
  auto predict = [&](double step) {
    return Eigen::VectorXd(lastStep != 0 ? x + delta * (step / lastStep) : x);
  };
  // Solves one sample, retrying from the previous equilibrium and over halved steps.
  auto solveSample = [&](const Sample& s, double previousFlexion, NewtonResult& out) {
    const double step = s.flexion - previousFlexion;
    if (solveAt(s.t, s.flexion, predict(step), out)) return true;
    newton.forgetJacobian();
    if (solveAt(s.t, s.flexion, x, out)) return true;
    const Activity::Segment& segment = findSegment(activity, s.t);
    const Eigen::VectorXd x0 = x;
    const Mat3 reference0 = equilibrium.getPatellaReference();
    for (int halvings = 1; halvings <= kMaxHalvings && step != 0; ++halvings) {
      const int parts = 1 << halvings;
      bool ok = true;
      for (int k = 1; k <= parts && ok; ++k) {
        const double flexion = previousFlexion + step * k / parts;
        const double t = k == parts ? s.t : calcTimeAtFlexion(segment, flexion);
        ok = solveAt(t, flexion, predict(step / parts), out);
        lastStep = step / parts;
      }
      if (ok) return true;
      x = x0;
      equilibrium.setPatellaReference(reference0);
      newton.forgetJacobian();
    }
    return false;
  };

  auto expired = [&] {
    return options.wall_time_limit_s > 0 &&
           std::chrono::duration<double>(Clock::now() - wallStart).count() >
               options.wall_time_limit_s;
  };
  for (k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    NewtonResult solved;
    const double previous = k > 0 ? samples[k - 1].flexion : s.flexion;
    bool ok;
    if (k == 0) {  // the first pose from the seated initial pose
      solved = solveStartEquilibrium(equilibrium, model, activity, s.t, pose, startOptions, x);
      evaluations += solved.residual_evaluations;
      newtonIterations += solved.iterations;
      jacobians += solved.jacobian_evaluations;
      ok = solved.converged;
      Eigen::VectorXd y;
      long relaxEvaluations = 0;
      std::string why;
      if (!ok && relaxStartDynamically(system, config, pose, expired, y, relaxEvaluations, why)) {
        // Newton from the relaxed pose, with a fresh Jacobian
        x = equilibrium.calcUnknowns(y, equilibrium.calcDriveOf(system.data().control));
        NewtonSolver fromRelaxed(startOptions);
        const NewtonResult again = fromRelaxed.solve(equilibrium, x);
        solved.residual_evaluations += again.residual_evaluations;
        evaluations += again.residual_evaluations;
        newtonIterations += again.iterations;
        jacobians += again.jacobian_evaluations;
        solved.iterations += again.iterations;
        solved.residual_norm = again.residual_norm;
        solved.message = again.message;
        ok = again.converged;
      } else if (!ok && !why.empty()) {
        solved.message += "; " + why;
      }
      evaluations += relaxEvaluations;
      if (ok) equilibrium.rebase(x);
      delta = Eigen::VectorXd::Zero(x.size());
    } else {
      ok = solveSample(s, previous, solved);
    }
    if (!ok) {
      result.status = RunStatus::NotConverged;
      result.message = "no equilibrium found at flexion " + formatDeg(s.flexion) +
                       " deg (t = " + std::to_string(s.t) + " s): residual " +
                       std::to_string(solved.residual_norm) + " N after " +
                       std::to_string(solved.iterations) + " Newton iterations (" + solved.message +
                       ")";
      break;
    }
    lastStep = s.flexion - previous;
    // The outputs of this pose (the last evaluation is not necessarily at x).
    Eigen::VectorXd r;
    equilibrium.calcResidual(x, r);
    ++evaluations;
    measures.record(equilibrium.data());
    iterations.values.push_back(solved.iterations);
    residual.values.push_back(r.cwiseAbs().maxCoeff());
    result.end_time_s = s.t;
    if (equilibrium.data().control.saturated) {
      result.status = RunStatus::ControllerSaturated;
      result.message = "the quadriceps force needed at flexion " + formatDeg(s.flexion) +
                       " deg exceeds its cap of " + std::to_string(model.quad_max_force) + " N";
      break;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    if (options.wall_time_limit_s > 0 && wall > options.wall_time_limit_s) {
      result.status = RunStatus::WallTimeLimit;
      result.message = "wall-time limit of " + std::to_string(options.wall_time_limit_s) +
                       " s reached at flexion " + formatDeg(s.flexion) + " deg";
      break;
    }
  }
  result.channels = measures.takeChannels();
  if (!result.channels.empty()) {
    result.channels.push_back(std::move(iterations));
    result.channels.push_back(std::move(residual));
  }
  result.stats.rhs_evaluations = evaluations;
  result.stats.steps = newtonIterations;
  result.stats.jacobian_evaluations = jacobians;
  result.stats.wall_time_s = std::chrono::duration<double>(Clock::now() - wallStart).count();
  return result;
}

}  // namespace tkasim
