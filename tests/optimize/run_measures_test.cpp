// Measures of a run against flexion and the objective built on them, on runs with known
// channels: interpolation at a flexion angle, phases of a flex-extend activity, scalar
// measures, target bands, and failures for a flexion never reached or a channel missing.
#include <cmath>

#include <gtest/gtest.h>

#include "optimize_test_util.hpp"
#include "study/optimize/objective.hpp"
#include "study/optimize/run_measures.hpp"

namespace tkasim::study {
namespace {

// 0 -> 60 -> 0 deg over 2 s after a 0.2 s hold (time from -0.2 s); y = flexion on the way down
// and 2 * flexion on the way up, so the phase decides the value at a given flexion.
RunResult makeFlexExtendRun() {
  RunResult run;
  run.body_weight_N = 500;
  Channel time{"time", "s", "", {}}, flexion{"flexion", "deg", "", {}},
      desired{"flexion_desired", "deg", "", {}}, y{"y", "mm", "", {}},
      force{"force_cam_anterior", "N", "", {}};
  for (int k = -20; k <= 200; ++k) {
    const double t = k * 0.01;
    const double f = t < 0 ? 0 : (t <= 1 ? 60 * t : 60 * (2 - t));
    time.values.push_back(t);
    flexion.values.push_back(f);
    desired.values.push_back(f);
    y.values.push_back(t <= 1 ? 2 * f : f);
    force.values.push_back(t < 0 ? 9999 : 100 + f);  // the settling hold is never measured
  }
  run.channels = {time, flexion, desired, y, force};
  return run;
}

TEST(RunMeasuresTest, ValueAtFlexionFollowsThePhase) {
  const RunResult run = makeFlexExtendRun();
  EXPECT_NEAR(calcValueAtFlexion(run, "y", Phase::Flexion, 30), 60, 1e-9);
  EXPECT_NEAR(calcValueAtFlexion(run, "y", Phase::Extension, 30), 30, 1e-9);
  EXPECT_NEAR(calcValueAtFlexion(run, "y", Phase::All, 30), 60, 1e-9);  // the first crossing
  EXPECT_NEAR(calcValueAtFlexion(run, "y", Phase::Extension, 12.3), 12.3, 1e-9);
  EXPECT_NEAR(calcValueAtFlexion(run, "y", Phase::All, 60.5), 120, 1e-9);  // within 1 deg
  EXPECT_THROW(calcValueAtFlexion(run, "y", Phase::All, 75), MeasureError);
  try {
    calcValueAtFlexion(run, "x", Phase::All, 10);
    ADD_FAILURE();
  } catch (const MeasureError& error) {
    EXPECT_TRUE(error.missingChannel());
  }
}

TEST(RunMeasuresTest, ScalarMeasures) {
  const RunResult run = makeFlexExtendRun();
  Quantity q;
  q.channel = "force_cam_anterior";
  EXPECT_NEAR(calcQuantity(run, q), 160, 1e-9);  // peak, not the 9999 N of the hold
  q.per_body_weight = true;
  EXPECT_NEAR(calcQuantity(run, q), 160.0 / 500, 1e-12);
  q.per_body_weight = false;
  q.window_lower_deg = 10;
  q.window_upper_deg = 20;
  q.kind = MeasureKind::Range;  // samples every 0.6 deg: 10.2 ... 19.8 deg in the window
  EXPECT_NEAR(calcQuantity(run, q), 9.6, 1e-9);
  q.kind = MeasureKind::Min;
  EXPECT_NEAR(calcQuantity(run, q), 110.2, 1e-9);
  Quantity change;
  change.channel = "y";
  change.kind = MeasureKind::Change;
  change.phase = Phase::Extension;
  change.from_flexion_deg = 20;
  change.to_flexion_deg = 0;
  change.scale = -1;
  EXPECT_NEAR(calcQuantity(run, change), 20, 1e-9);
}

TEST(ObjectiveTest, TermsBandsAndPenalties) {
  const RunResult run = testing::makeAnalyticRun(15, 1.5);  // lateral_ap 1 u above its target
  OptimizationSpec spec = parseOptimizationText(
      testing::makeAnalyticProblem(
          "max_evaluations = 10",
          "[[constraint]]\nname = \"cam\"\nchannel = \"force_cam_anterior\"\nlimit = 300\n"
          "penalty_weight = 0.01\n"),
      "analytic.toml", ".");
  spec.targets[0].metric = ProfileMetric::Rms;
  ObjectiveValue value = calcObjective(spec, run);
  // u at 50, 40, 30, 20, 10 deg: 0.1, 0.3, 0.5, 0.7, 0.9; the error is u.
  const double rms = std::sqrt((0.01 + 0.09 + 0.25 + 0.49 + 0.81) / 5);
  EXPECT_NEAR(value.terms[0], rms, 1e-12);
  EXPECT_NEAR(value.terms[1], 0, 1e-12);
  EXPECT_NEAR(value.constraints[0], 500, 1e-9);
  EXPECT_FALSE(value.feasible);
  EXPECT_NEAR(value.objective, rms + 0.01 * 200, 1e-12);
  // A band of +-0.5 mm: only the excess counts.
  for (std::size_t i = 0; i < spec.targets[0].value.size(); ++i) {
    spec.targets[0].lower[i] = spec.targets[0].value[i] - 0.5;
    spec.targets[0].upper[i] = spec.targets[0].value[i] + 0.5;
  }
  value = calcObjective(spec, run);
  EXPECT_NEAR(value.terms[0], std::sqrt((0.0 + 0 + 0 + 0.04 + 0.16) / 5), 1e-12);
  // A channel the run does not have fails the evaluation with a finite penalty.
  spec.targets[1].channel = "patella_tilt";
  value = calcObjective(spec, run);
  EXPECT_TRUE(value.missing_channel);
  EXPECT_EQ(value.objective, spec.optimizer.failure_penalty);
  EXPECT_TRUE(std::isnan(value.terms[0]));
}

}  // namespace
}  // namespace tkasim::study
