// Tests of engine/dynamics/integrator.hpp: both integrators against the analytic systems of
// analytic_systems.hpp (accuracy vs closed forms, energy invariants, dissipation sign), exact
// landing on output times, determinism, failure reporting, statistics, and the stiff-problem
// cost ratio between CVODE BDF and Dormand-Prince.
#include "engine/dynamics/integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/common/input_error.hpp"
#include "tests/engine/analytic_systems.hpp"

namespace tkasim {
namespace {

using test::FreeFall;
using test::FreeFallAboveFloor;
using test::Pendulum;
using test::SpringMass;
using test::StiffLinear;
using test::ThrowingDecay;

constexpr double kPi = 3.14159265358979323846;

IntegratorOptions makeOptions(double rel_tol, double abs_tol) {
  IntegratorOptions options;
  options.rel_tol = rel_tol;
  options.abs_tol = abs_tol;
  return options;
}

struct Trajectory {
  std::vector<double> times;            // time() after each advanceTo
  std::vector<Eigen::VectorXd> states;  // y after each advanceTo
  IntegratorStats stats;
  bool ok = true;
  std::string message;
};

// Resets `integrator` to (t0, y0) and advances it through `output_times`, stopping at the first
// failure.
Trajectory integrate(Integrator& integrator, double t0, const Eigen::VectorXd& y0,
                     const std::vector<double>& output_times) {
  Trajectory out;
  integrator.reset(t0, y0);
  Eigen::VectorXd y;
  for (double t_out : output_times) {
    const AdvanceResult result = integrator.advanceTo(t_out, y);
    out.times.push_back(integrator.time());
    out.states.push_back(y);
    if (!result.ok) {
      out.ok = false;
      out.message = result.message;
      break;
    }
  }
  out.stats = integrator.stats();
  return out;
}

Trajectory integrate(IntegratorKind kind, OdeSystem& system, const IntegratorOptions& options,
                     double t0, const Eigen::VectorXd& y0,
                     const std::vector<double>& output_times) {
  const std::unique_ptr<Integrator> integrator = makeIntegrator(kind, system, options);
  return integrate(*integrator, t0, y0, output_times);
}

std::vector<double> makeUniformTimes(double t_end, int count) {
  std::vector<double> times;
  for (int i = 1; i <= count; ++i) times.push_back(t_end * i / count);
  return times;
}

bool isBitIdentical(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

class IntegratorTest : public ::testing::TestWithParam<IntegratorKind> {
 protected:
  IntegratorKind kind() const { return GetParam(); }
  // The tolerances bound the local error per step; the global error over a few periods of an
  // oscillation is a multiple of them. Measured (5 periods of a spring-mass, tol 1e-4..1e-8):
  // dopri45 <= 1.4 tol, cvode_bdf <= 290 tol (BDF's larger error constants and its numerical
  // damping of undamped oscillations). The bounds leave a margin above those.
  double getGlobalErrorFactor() const { return kind() == IntegratorKind::CvodeBdf ? 1000.0 : 20.0; }
  // Same for the relative energy drift over 10 periods / 5 s (measured 32 tol and 1420 tol).
  double getEnergyDriftFactor() const {
    return kind() == IntegratorKind::CvodeBdf ? 5000.0 : 150.0;
  }
};

INSTANTIATE_TEST_SUITE_P(BothIntegrators, IntegratorTest,
                         ::testing::Values(IntegratorKind::DormandPrince45,
                                           IntegratorKind::CvodeBdf),
                         [](const ::testing::TestParamInfo<IntegratorKind>& info) {
                           return toString(info.param);
                         });

// --- accuracy against closed forms --------------------------------------------------------------

TEST_P(IntegratorTest, FreeFallMatchesClosedForm) {
  FreeFall system;
  const Eigen::Vector2d y0(10.0, 3.0);  // [m], [m/s]
  const double tol = 1e-8;
  const Trajectory run =
      integrate(kind(), system, makeOptions(tol, tol), 0.0, y0, makeUniformTimes(1.5, 30));
  ASSERT_TRUE(run.ok) << run.message;
  for (size_t i = 0; i < run.times.size(); ++i) {
    const Eigen::Vector2d exact = system.calcExactState(run.times[i], y0);
    // Errors relative to the 10 m / 15 m/s scale of the motion.
    EXPECT_NEAR(run.states[i][0], exact[0], getGlobalErrorFactor() * tol * 10.0)
        << "t = " << run.times[i];
    EXPECT_NEAR(run.states[i][1], exact[1], getGlobalErrorFactor() * tol * 15.0)
        << "t = " << run.times[i];
  }
}

// Max over output times of |y - y_exact|_inf for the spring-mass over `periods` periods.
double calcSpringMassMaxError(IntegratorKind kind, double damping, double tol, int periods) {
  SpringMass system(2.0, 800.0, damping);  // w0 = 20 rad/s
  const Eigen::Vector2d y0(0.01, 0.0);     // 10 mm, at rest
  const double period = 2.0 * kPi / system.calcNaturalFrequency();
  // abs_tol scaled to the amplitude of each state: 0.01 m and 0.2 m/s.
  IntegratorOptions options = makeOptions(tol, tol);
  options.abs_tol_per_state = Eigen::Vector2d(0.01 * tol, 0.2 * tol);
  const Trajectory run =
      integrate(kind, system, options, 0.0, y0, makeUniformTimes(periods * period, 40 * periods));
  EXPECT_TRUE(run.ok) << run.message;
  double max_error = 0.0;
  for (size_t i = 0; i < run.times.size(); ++i) {
    const Eigen::Vector2d exact = system.calcExactState(run.times[i], y0);
    max_error = std::max(max_error, std::abs(run.states[i][0] - exact[0]) / 0.01);
    max_error = std::max(max_error, std::abs(run.states[i][1] - exact[1]) / 0.2);
  }
  return max_error;  // relative to the amplitudes
}

TEST_P(IntegratorTest, SpringMassErrorScalesWithTolerance) {
  for (double damping : {0.0, 8.0}) {  // undamped, and zeta = 0.1
    double previous = std::numeric_limits<double>::infinity();
    for (double tol : {1e-4, 1e-6, 1e-8}) {
      const double error = calcSpringMassMaxError(kind(), damping, tol, 5);
      SCOPED_TRACE("damping " + std::to_string(damping) + ", tol " + std::to_string(tol));
      EXPECT_LT(error, getGlobalErrorFactor() * tol);
      EXPECT_LT(error, previous);  // tightening the tolerance reduces the error
      previous = error;
    }
  }
}

TEST_P(IntegratorTest, EstimatedInitialStepIsAccurate) {
  SpringMass system(2.0, 800.0, 0.0);
  const Eigen::Vector2d y0(0.01, 0.0);
  const double tol = 1e-7;
  IntegratorOptions options = makeOptions(tol, 1e-3 * tol);
  options.initial_step = 0.0;  // estimated by the integrator
  const Trajectory run = integrate(kind(), system, options, 0.0, y0, {1e-3, 0.05, 0.3});
  ASSERT_TRUE(run.ok) << run.message;
  for (size_t i = 0; i < run.times.size(); ++i) {
    const Eigen::Vector2d exact = system.calcExactState(run.times[i], y0);
    EXPECT_NEAR(run.states[i][0], exact[0], getGlobalErrorFactor() * tol * 0.01);
  }
}

TEST_P(IntegratorTest, StiffLinearMatchesClosedForm) {
  StiffLinear system(1.0, 1e4);
  const Eigen::Vector2d y0(1.0, 3.0);
  const double tol = 1e-6;
  const Trajectory run = integrate(kind(), system, makeOptions(tol, tol), 0.0, y0,
                                   {1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 2.0});
  ASSERT_TRUE(run.ok) << run.message;
  for (size_t i = 0; i < run.times.size(); ++i) {
    const Eigen::Vector2d exact = system.calcExactState(run.times[i], y0);
    EXPECT_LT((run.states[i] - exact).lpNorm<Eigen::Infinity>(), getGlobalErrorFactor() * tol)
        << "t = " << run.times[i];
  }
}

// --- invariants ---------------------------------------------------------------------------------

// Max relative energy drift |E(t) - E(0)| / E(0) over the output times. max_step is lifted so
// that the tolerance, not max_step, sets the step.
template <class System>
double calcEnergyDrift(IntegratorKind kind, System& system, const Eigen::VectorXd& y0, double t_end,
                       double tol, const Eigen::VectorXd& abs_tol) {
  IntegratorOptions options = makeOptions(tol, tol);
  options.abs_tol_per_state = tol * abs_tol;
  options.max_step = 1.0;
  const Trajectory run = integrate(kind, system, options, 0.0, y0, makeUniformTimes(t_end, 50));
  EXPECT_TRUE(run.ok) << run.message;
  const double e0 = system.calcEnergy(y0);
  double drift = 0.0;
  for (const Eigen::VectorXd& y : run.states) {
    drift = std::max(drift, std::abs(system.calcEnergy(y) - e0) / e0);
  }
  return drift;
}

TEST_P(IntegratorTest, UndampedSpringMassConservesEnergy) {
  SpringMass system(2.0, 800.0, 0.0);
  const Eigen::Vector2d y0(0.01, 0.1);
  const double t_end = 10.0 * 2.0 * kPi / system.calcNaturalFrequency();  // 10 periods
  const Eigen::Vector2d scale(0.01, 0.2);
  const double loose = calcEnergyDrift(kind(), system, y0, t_end, 1e-5, scale);
  const double tight = calcEnergyDrift(kind(), system, y0, t_end, 1e-8, scale);
  EXPECT_LT(loose, getEnergyDriftFactor() * 1e-5);
  EXPECT_LT(tight, getEnergyDriftFactor() * 1e-8);
  EXPECT_LT(tight, loose);
}

TEST_P(IntegratorTest, PendulumConservesEnergy) {
  Pendulum system(0.5, 0.3);
  const Eigen::Vector2d y0(2.5, 0.0);  // 143 degrees: far from the linear regime
  const Eigen::Vector2d scale(2.5, 10.0);
  const double loose = calcEnergyDrift(kind(), system, y0, 5.0, 1e-5, scale);
  const double tight = calcEnergyDrift(kind(), system, y0, 5.0, 1e-8, scale);
  EXPECT_LT(loose, getEnergyDriftFactor() * 1e-5);
  EXPECT_LT(tight, getEnergyDriftFactor() * 1e-8);
  EXPECT_LT(tight, loose);
}

TEST_P(IntegratorTest, DampedSpringMassNeverGainsEnergy) {
  SpringMass system(2.0, 800.0, 8.0);  // zeta = 0.1
  const Eigen::Vector2d y0(0.01, 0.0);
  const Trajectory run =
      integrate(kind(), system, makeOptions(1e-6, 1e-9), 0.0, y0, makeUniformTimes(3.0, 300));
  ASSERT_TRUE(run.ok) << run.message;
  double previous = system.calcEnergy(y0);
  for (size_t i = 0; i < run.states.size(); ++i) {
    const double energy = system.calcEnergy(run.states[i]);
    EXPECT_LT(energy, previous) << "t = " << run.times[i];  // dE/dt = -c v^2
    previous = energy;
  }
  EXPECT_LT(previous, 1e-3 * system.calcEnergy(y0));  // e^{-2 zeta w0 t} = e^{-12}
}

// --- output times, determinism, bookkeeping -----------------------------------------------------

TEST_P(IntegratorTest, LandsExactlyOnOutputTimesWithoutEvaluatingPastThem) {
  SpringMass system(2.0, 800.0, 0.0);
  const Eigen::Vector2d y0(0.01, 0.0);
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-7, 1e-10));
  // Irregular times: a first output shorter than initial_step, a tiny gap, a repeated time, 1/3
  // (not representable), one long gap.
  const std::vector<double> times = {3e-7,           1e-3,        0.0123,      0.0123 + 1e-13,
                                     0.0123 + 1e-13, 1.0 / 3.0,   0.5,         0.5 + 1e-9,
                                     0.73,           2.0 + 1e-10, 2.000000002, 3.3};
  integrator->reset(0.0, y0);
  system.resetCounters();
  Eigen::VectorXd y;
  for (double t_out : times) {
    const AdvanceResult result = integrator->advanceTo(t_out, y);
    ASSERT_TRUE(result.ok) << result.message;
    EXPECT_EQ(integrator->time(), t_out);  // exactly, not approximately
    EXPECT_LE(system.getMaxTimeSeen(), t_out) << "evaluated f past t_out";
    const Eigen::Vector2d exact = system.calcExactState(t_out, y0);
    EXPECT_NEAR(y[0], exact[0], 1e-4 * 0.01) << "t = " << t_out;
  }
}

TEST_P(IntegratorTest, RepeatedRunsAreBitIdentical) {
  Pendulum system(0.5, 0.3);
  const Eigen::Vector2d y0(2.0, 1.0);
  const IntegratorOptions options = makeOptions(1e-6, 1e-9);
  const std::vector<double> times = makeUniformTimes(2.0, 97);
  const Trajectory first = integrate(kind(), system, options, 0.0, y0, times);
  const Trajectory second = integrate(kind(), system, options, 0.0, y0, times);
  // The same integrator object again after reset(), following an unrelated run.
  const std::unique_ptr<Integrator> reused = makeIntegrator(kind(), system, options);
  integrate(*reused, 0.5, Eigen::Vector2d(-1.0, 3.0), {0.6, 0.9, 1.3});
  const Trajectory third = integrate(*reused, 0.0, y0, times);
  ASSERT_TRUE(first.ok && second.ok && third.ok);
  for (const Trajectory* other : {&second, &third}) {
    ASSERT_EQ(other->states.size(), first.states.size());
    for (size_t i = 0; i < first.states.size(); ++i) {
      EXPECT_TRUE(isBitIdentical(first.states[i], other->states[i])) << "output " << i;
    }
    EXPECT_EQ(other->stats.steps, first.stats.steps);
    EXPECT_EQ(other->stats.rejected_steps, first.stats.rejected_steps);
    EXPECT_EQ(other->stats.rhs_evaluations, first.stats.rhs_evaluations);
    EXPECT_EQ(other->stats.jacobian_evaluations, first.stats.jacobian_evaluations);
  }
}

// Each simulation of a study runs in its own TBB task: integrators must share no hidden state.
TEST_P(IntegratorTest, ConcurrentRunsMatchSerialRunBitForBit) {
  const IntegratorOptions options = makeOptions(1e-7, 1e-10);
  const Eigen::Vector2d y0(2.0, 1.0);
  const std::vector<double> times = makeUniformTimes(3.0, 60);
  Pendulum serial_system(0.5, 0.3);
  const Trajectory serial = integrate(kind(), serial_system, options, 0.0, y0, times);
  ASSERT_TRUE(serial.ok) << serial.message;
  constexpr int kThreads = 4;
  std::vector<Trajectory> results(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      Pendulum system(0.5, 0.3);
      results[i] = integrate(kind(), system, options, 0.0, y0, times);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const Trajectory& result : results) {
    ASSERT_EQ(result.states.size(), serial.states.size());
    EXPECT_TRUE(isBitIdentical(result.states.back(), serial.states.back()));
    EXPECT_EQ(result.stats.rhs_evaluations, serial.stats.rhs_evaluations);
  }
}

TEST_P(IntegratorTest, StatsCountEveryDerivativeEvaluation) {
  Pendulum system(0.5, 0.3);
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-6, 1e-9));
  system.resetCounters();
  const Trajectory run = integrate(*integrator, 0.0, Eigen::Vector2d(2.0, 0.0), {0.7, 1.9});
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_EQ(run.stats.rhs_evaluations, system.calls());
  EXPECT_GT(run.stats.steps, 10);
  if (kind() == IntegratorKind::CvodeBdf) {
    EXPECT_GT(run.stats.jacobian_evaluations, 0);
  } else {
    EXPECT_EQ(run.stats.jacobian_evaluations, 0);
    // FSAL: 6 evaluations per attempted step, plus the first and the starting-step estimate.
    EXPECT_LE(run.stats.rhs_evaluations, 6 * (run.stats.steps + run.stats.rejected_steps) + 2);
  }
}

TEST_P(IntegratorTest, RespectsMaxStep) {
  StiffLinear system(0.0, 0.0);  // y' = 0: any step is exact, only max_step limits it
  IntegratorOptions options = makeOptions(1e-6, 1e-9);
  options.max_step = 1e-2;
  const Trajectory run = integrate(kind(), system, options, 0.0, Eigen::Vector2d(1.0, 2.0), {1.0});
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_GE(run.stats.steps, 100);
  EXPECT_LE(run.stats.steps, 130);
}

// --- failures -----------------------------------------------------------------------------------

TEST_P(IntegratorTest, DerivativeFailingInARegionReturnsStatus) {
  FreeFallAboveFloor system;
  const double z0 = 1.0, t_floor = std::sqrt(2.0 * z0 / 9.81);  // 0.4515 s
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-6, 1e-9));
  integrator->reset(0.0, Eigen::Vector2d(z0, 0.0));
  Eigen::VectorXd y;
  const AdvanceResult result = integrator->advanceTo(2.0, y);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("derivative"), std::string::npos) << result.message;
  // y is the last good state, at time(), before the floor.
  EXPECT_LE(integrator->time(), t_floor + 1e-9);
  EXPECT_GT(integrator->time(), 0.5 * t_floor);
  EXPECT_GE(y[0], 0.0);
  EXPECT_NEAR(y[0], z0 - 0.5 * 9.81 * integrator->time() * integrator->time(), 1e-5);
  EXPECT_LT(integrator->stats().rhs_evaluations, 100'000);  // gave up, did not grind
  // Stays failed until reset; then works again.
  EXPECT_FALSE(integrator->advanceTo(2.0, y).ok);
  integrator->reset(0.0, Eigen::Vector2d(z0, 0.0));
  EXPECT_TRUE(integrator->advanceTo(0.3, y).ok);
  EXPECT_EQ(integrator->time(), 0.3);
}

TEST_P(IntegratorTest, DerivativeFailingAtTheInitialStateReturnsStatus) {
  FreeFallAboveFloor system;
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-6, 1e-9));
  integrator->reset(0.0, Eigen::Vector2d(-0.1, 0.0));
  Eigen::VectorXd y;
  const AdvanceResult result = integrator->advanceTo(1.0, y);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("initial state"), std::string::npos) << result.message;
  EXPECT_EQ(integrator->time(), 0.0);
  EXPECT_EQ(y[0], -0.1);
}

TEST_P(IntegratorTest, MaxStepsExceededReturnsStatus) {
  SpringMass system(2.0, 800.0, 0.0);
  IntegratorOptions options = makeOptions(1e-8, 1e-11);
  options.max_steps = 20;
  const Trajectory run = integrate(kind(), system, options, 0.0, Eigen::Vector2d(0.01, 0.0), {5.0});
  EXPECT_FALSE(run.ok);
  EXPECT_NE(run.message.find("max_steps = 20"), std::string::npos) << run.message;
  EXPECT_GT(run.times.back(), 0.0);
  EXPECT_LT(run.times.back(), 5.0);
}

TEST_P(IntegratorTest, ExceptionFromTheSystemPropagates) {
  ThrowingDecay system(0.5);
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-6, 1e-9));
  integrator->reset(0.0, Eigen::VectorXd::Ones(1));
  Eigen::VectorXd y;
  EXPECT_TRUE(integrator->advanceTo(0.4, y).ok);
  EXPECT_THROW(integrator->advanceTo(1.0, y), std::runtime_error);
  EXPECT_FALSE(integrator->advanceTo(1.0, y).ok);
}

TEST_P(IntegratorTest, CallerBugsAreDemands) {
  FreeFall system;
  const std::unique_ptr<Integrator> integrator =
      makeIntegrator(kind(), system, makeOptions(1e-6, 1e-9));
  Eigen::VectorXd y;
  EXPECT_THROW(integrator->advanceTo(1.0, y), std::logic_error);  // before reset
  EXPECT_THROW(integrator->reset(0.0, Eigen::VectorXd::Zero(3)), std::logic_error);
  integrator->reset(1.0, Eigen::Vector2d(1.0, 0.0));
  EXPECT_THROW(integrator->advanceTo(0.5, y), std::logic_error);  // backwards
}

TEST_P(IntegratorTest, InvalidOptionsThrowInputError) {
  FreeFall system;
  const auto expectInputError = [&](IntegratorOptions options, const std::string& key) {
    try {
      makeIntegrator(kind(), system, options);
      ADD_FAILURE() << "no InputError for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  IntegratorOptions options;
  options.rel_tol = -1e-6;
  expectInputError(options, "rel_tol");
  options = {};
  options.abs_tol = 0.0;
  expectInputError(options, "abs_tol");
  options = {};
  options.abs_tol_per_state = Eigen::Vector3d::Constant(1e-6);
  expectInputError(options, "abs_tol_per_state");
  options = {};
  options.max_step = 0.0;
  expectInputError(options, "max_step");
  options = {};
  options.min_step = 1.0;  // > max_step
  expectInputError(options, "min_step");
  options = {};
  options.max_steps = 0;
  expectInputError(options, "max_steps");
  options = {};
  options.max_order = 6;
  expectInputError(options, "max_order");
}

// Error per step of the order-4 estimate ~ C h^5, so at fixed err <= 1 the number of steps goes
// as tol^(-1/5): 1e5 times tighter means 10 times more steps. Checks the order of the error
// estimator (a tableau typo that leaves an O(h) term in it fails this, not the accuracy tests).
TEST(DormandPrince45, StepCountScalesAsFifthRootOfTolerance) {
  const auto countSteps = [](double tol) {
    SpringMass system(2.0, 800.0, 0.0);
    IntegratorOptions options = makeOptions(tol, tol);
    options.abs_tol_per_state = tol * Eigen::Vector2d(0.01, 0.2);
    options.max_step = 1.0;
    const Trajectory run = integrate(IntegratorKind::DormandPrince45, system, options, 0.0,
                                     Eigen::Vector2d(0.01, 0.0), {10.0 * 2.0 * kPi / 20.0});
    EXPECT_TRUE(run.ok) << run.message;
    return static_cast<double>(run.stats.steps);
  };
  const double ratio = countSteps(1e-11) / countSteps(1e-6);  // measured 9.97
  EXPECT_GT(ratio, 7.0);
  EXPECT_LT(ratio, 14.0);
}

// --- stiffness ----------------------------------------------------------------------------------

// On y' = A y with eigenvalues -1 and -1e4 the explicit method is held to |h| <~ 3.3e-4 s by
// stability long after the fast mode has decayed, while BDF steps by accuracy of the slow mode.
TEST(IntegratorStiffness, CvodeNeedsFarFewerDerivativeEvaluationsThanDopri) {
  StiffLinear system(1.0, 1e4);
  const Eigen::Vector2d y0(1.0, 3.0);
  IntegratorOptions options = makeOptions(1e-6, 1e-9);
  options.max_step = 1.0;
  const std::vector<double> times = {2.0};
  const Trajectory dopri =
      integrate(IntegratorKind::DormandPrince45, system, options, 0.0, y0, times);
  const Trajectory cvode = integrate(IntegratorKind::CvodeBdf, system, options, 0.0, y0, times);
  ASSERT_TRUE(dopri.ok) << dopri.message;
  ASSERT_TRUE(cvode.ok) << cvode.message;
  // Stability bound: at least 2 s / (3.3 / 1e4) steps of 6 evaluations.
  EXPECT_GT(dopri.stats.rhs_evaluations, 6 * 2.0 / 3.3e-4);
  // Measured: 36427 vs 202 evaluations (ratio 180).
  EXPECT_GT(dopri.stats.rhs_evaluations, 50 * cvode.stats.rhs_evaluations)
      << "dopri " << dopri.stats.rhs_evaluations << ", cvode " << cvode.stats.rhs_evaluations;
}

// --- the system's own Jacobian (CvodeJacobian::System) -------------------------------------------

// StiffLinear with its exact Jacobian A (column-major), or one that fails (mode = Fail) or
// throws (mode = Throw) from calcJacobian.
class StiffLinearWithJacobian : public test::StiffLinear {
 public:
  enum Mode { Exact, Fail, Throw };
  StiffLinearWithJacobian(double l1, double l2, Mode mode)
      : StiffLinear(l1, l2), l1_(l1), l2_(l2), mode_(mode) {}
  bool providesJacobian() const override { return true; }
  bool calcJacobian(double, const double*, double* J) override {
    ++jacobians;
    if (mode_ == Throw) throw std::runtime_error("jacobian bug");
    const double p = 0.5 * (l1_ + l2_), q = 0.5 * (l1_ - l2_);
    J[0] = -p;  // (0, 0)
    J[1] = -q;  // (1, 0)
    J[2] = -q;  // (0, 1)
    J[3] = -p;  // (1, 1)
    return mode_ == Exact;
  }
  long jacobians = 0;

 private:
  double l1_, l2_;
  Mode mode_;
};

TEST(CvodeJacobian, SystemJacobianReplacesTheDifferenceQuotientsWithTheSameSolution) {
  const Eigen::Vector2d y0(1.0, 3.0);
  IntegratorOptions options = makeOptions(1e-6, 1e-9);
  options.max_step = 1.0;
  const std::vector<double> times = {0.01, 0.5, 2.0};
  StiffLinearWithJacobian exact(1.0, 1e4, StiffLinearWithJacobian::Exact);
  const Trajectory withJ = integrate(IntegratorKind::CvodeBdf, exact, options, 0.0, y0, times);
  options.jacobian = CvodeJacobian::DifferenceQuotient;
  StiffLinearWithJacobian unused(1.0, 1e4, StiffLinearWithJacobian::Exact);
  const Trajectory dq = integrate(IntegratorKind::CvodeBdf, unused, options, 0.0, y0, times);
  ASSERT_TRUE(withJ.ok) << withJ.message;
  ASSERT_TRUE(dq.ok) << dq.message;
  EXPECT_EQ(unused.jacobians, 0);  // the option turns the system's Jacobian off
  EXPECT_EQ(exact.jacobians, withJ.stats.jacobian_evaluations);
  EXPECT_GT(withJ.stats.jacobian_evaluations, 0);
  // Difference quotients cost n = 2 right-hand sides per Jacobian (counted in the statistics);
  // the system's Jacobian none.
  EXPECT_EQ(dq.stats.rhs_evaluations, unused.calls());
  EXPECT_LT(withJ.stats.rhs_evaluations, dq.stats.rhs_evaluations);
  EXPECT_EQ(withJ.stats.rhs_evaluations, exact.calls());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Eigen::Vector2d ref = exact.calcExactState(times[k], y0);
    // the same accuracy as the difference-quotient run: within 1e-5 of the exact solution
    EXPECT_LT((withJ.states[k] - ref).norm(), 1e-5 * (1 + ref.norm())) << "t = " << times[k];
    EXPECT_LT((dq.states[k] - ref).norm(), 1e-5 * (1 + ref.norm())) << "t = " << times[k];
  }
}

TEST(CvodeJacobian, AFailingJacobianIsAReportedFailureAndAThrowingOneIsRethrown) {
  const Eigen::Vector2d y0(1.0, 3.0);
  IntegratorOptions options = makeOptions(1e-6, 1e-9);
  StiffLinearWithJacobian failing(1.0, 1e4, StiffLinearWithJacobian::Fail);
  const Trajectory r = integrate(IntegratorKind::CvodeBdf, failing, options, 0.0, y0, {1.0});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("cvode_bdf failed"), std::string::npos) << r.message;
  EXPECT_GT(failing.jacobians, 0);
  StiffLinearWithJacobian throwing(1.0, 1e4, StiffLinearWithJacobian::Throw);
  EXPECT_THROW(integrate(IntegratorKind::CvodeBdf, throwing, options, 0.0, y0, {1.0}),
               std::runtime_error);
}

// --- names --------------------------------------------------------------------------------------

TEST(IntegratorKindNames, RoundTripAndRejectUnknown) {
  for (IntegratorKind kind : {IntegratorKind::DormandPrince45, IntegratorKind::CvodeBdf}) {
    EXPECT_EQ(parseIntegratorKind(toString(kind)), kind);
  }
  EXPECT_EQ(toString(IntegratorKind::DormandPrince45), "dopri45");
  EXPECT_EQ(toString(IntegratorKind::CvodeBdf), "cvode_bdf");
  try {
    parseIntegratorKind("rk4");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rk4"), std::string::npos) << what;
    EXPECT_NE(what.find("dopri45"), std::string::npos) << what;
    EXPECT_NE(what.find("cvode_bdf"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tkasim
