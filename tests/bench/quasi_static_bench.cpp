// Benchmark: the quasi-static deep knee bend (engine/sim/quasi_static.hpp) of the default
// posterior-stabilised design at the default cloud spacing (1.6 mm), 5 to 120 deg in 1 deg steps
// (116 poses; from 0 deg the start has had no equilibrium since the squat boundary conditions of
// issue 11: Newton stalls at 34.9 N), and the same on the DM model (studies/models/dm_cr.toml).
// Counters: poses, newton_iterations (summed over the poses), start_iterations (the first pose's,
// from the seated pose), residual_evals (full evaluations of every stage; the Jacobians by stages
// need none), jacobians, ok (1: completed). Also one Jacobian by stages, one by forward
// differences and one residual at the default design's seated 5 deg pose (the Equilibrium*
// benchmarks). Run: build/tests/bench/quasi_static_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (medians are the figures to quote)
#include <benchmark/benchmark.h>

#include <numeric>
#include <string>

#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_equilibrium.hpp"
#include "engine/sim/simulate.hpp"

namespace tkasim {
namespace {

void runQuasiStatic(benchmark::State& state, ModelConfig config) {
  config.activity.solver = "quasi_static";
  config.activity.start_flexion_deg = 5;
  config.activity.end_flexion_deg = 120;
  RunResult result;
  for (auto _ : state) {
    result = simulate(config);
    benchmark::DoNotOptimize(result.channels.data());
  }
  const Channel* iterations = result.findChannel("newton_iterations");
  state.counters["poses"] = static_cast<double>(result.sampleCount());
  state.counters["start_iterations"] = iterations ? iterations->values.front() : 0;
  state.counters["newton_iterations"] =
      iterations ? std::accumulate(iterations->values.begin(), iterations->values.end(), 0.0) : 0;
  state.counters["residual_evals"] = static_cast<double>(result.stats.rhs_evaluations);
  state.counters["jacobians"] = static_cast<double>(result.stats.jacobian_evaluations);
  state.counters["end_flexion"] =
      result.sampleCount() > 0 ? result.findChannel("flexion")->values.back() : 0.0;
  state.counters["ok"] = result.status == RunStatus::Completed ? 1.0 : 0.0;
}

void BM_QuasiStaticBendDefault(benchmark::State& s) {
  runQuasiStatic(s, defaultModelConfig());
}
void BM_QuasiStaticBendDm(benchmark::State& s) {
  runQuasiStatic(s, loadModelFile(std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_cr.toml"));
}

// The default design's equilibrium (knee_equilibrium.hpp) at its seated start pose (5 deg).
struct SeatedEquilibrium {
  ModelConfig config = [] {
    ModelConfig c = defaultModelConfig();
    c.activity.start_flexion_deg = 5;
    return c;
  }();
  KneeModel model = KneeModel::build(config);
  Activity activity{config.activity, model.ankle_T};
  KneeSystem system{model, activity};
  InitialPose pose = findInitialPose(system);
  KneeEquilibrium eq{model, system.calibration()};
  Eigen::VectorXd x, r;
  SeatedEquilibrium() {
    eq.setFlexion(0, activity.calcTarget(0).angle, activity.calcTibiaMotion(0));
    x = eq.calcUnknowns(pose.y, eq.calcSeatedDrive(pose.y));
    eq.calcResidual(x, r);
  }
};

// One equilibrium Jacobian there: by stages (analytic contact) or by forward differences.
void runJacobian(benchmark::State& state, bool analytic) {
  SeatedEquilibrium s;
  Eigen::MatrixXd J;
  for (auto _ : state) {
    const bool ok =
        analytic ? s.eq.calcJacobian(s.x, s.r, J) : s.eq.calcDifferenceJacobian(s.x, s.r, J);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(J.data());
  }
}

void BM_EquilibriumJacobianByStages(benchmark::State& s) {
  runJacobian(s, true);
}
void BM_EquilibriumJacobianByDifferences(benchmark::State& s) {
  runJacobian(s, false);
}
// One residual evaluation there (every stage).
void BM_EquilibriumResidual(benchmark::State& state) {
  SeatedEquilibrium s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.eq.calcResidual(s.x, s.r));
    benchmark::DoNotOptimize(s.r.data());
  }
}

}  // namespace
}  // namespace tkasim

BENCHMARK(tkasim::BM_QuasiStaticBendDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(tkasim::BM_QuasiStaticBendDm)->Unit(benchmark::kMillisecond);
BENCHMARK(tkasim::BM_EquilibriumJacobianByStages)->Unit(benchmark::kMicrosecond);
BENCHMARK(tkasim::BM_EquilibriumJacobianByDifferences)->Unit(benchmark::kMicrosecond);
BENCHMARK(tkasim::BM_EquilibriumResidual)->Unit(benchmark::kMicrosecond);
