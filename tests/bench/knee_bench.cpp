// Benchmark: the whole simulation, the default deep knee bend (6 s of activity after 0.5 s of
// settling, 100 Hz output) of the default posterior-stabilised design, at the default cloud
// spacing (1.6 mm: ~630 points per condyle), a sparse one (3.2 mm) and a dense one (0.75 mm:
// ~2,700 per condyle), with CVODE BDF; the default with the explicit Dormand-Prince method; and
// the DM model (studies/models/dm_cr.toml: CAD-derived surfaces, 1.6 mm clouds) with CVODE BDF;
// *DQ: Default, Dense and DM with CVODE's difference-quotient Jacobian instead of the analytic
// one (integrator.jacobian), for comparison.
// Counters: rhs_evals (right-hand-side evaluations, difference-quotient Jacobian columns
// included), steps, rejected (step attempts retried),
// jacobians and lu_factorisations (of CVODE's Newton matrix),
// contact_share (share of the wall time spent in contact evaluation), condyle_points,
// tf_peak_bw (peak total tibiofemoral force, to see the runs agree) and ok (1: completed).
// Run: build/tests/bench/knee_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (medians are the figures to quote)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "engine/design/implant_generator.hpp"
#include "engine/sim/simulate.hpp"

namespace tkasim {
namespace {

ModelConfig benchModel(double spacing_mm, const std::string& method,
                       const std::string& jacobian = "analytic") {
  return parseModelText("[design.femur]\ncloud_spacing_mm = " + std::to_string(spacing_mm) +
                            "\n[integrator]\nmethod = \"" + method + "\"\njacobian = \"" +
                            jacobian + "\"\n",
                        "knee_bench");
}

double peakOf(const RunResult& r, const std::string& channel) {
  const Channel* c = r.findChannel(channel);
  return c && !c->values.empty() ? *std::max_element(c->values.begin(), c->values.end()) : 0.0;
}

// Runs `config` once per iteration; `condyle_points` is the medial condyle's cloud size.
void runModel(benchmark::State& state, const ModelConfig& config, std::size_t condyle_points) {
  RunResult result;
  for (auto _ : state) {
    result = simulate(config);
    benchmark::DoNotOptimize(result.channels.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(result.stats.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(result.stats.steps);
  state.counters["rejected"] = static_cast<double>(result.stats.rejected_steps);
  state.counters["jacobians"] = static_cast<double>(result.stats.jacobian_evaluations);
  state.counters["lu_factorisations"] = static_cast<double>(result.stats.lu_factorisations);
  state.counters["contact_share"] = result.stats.contact_time_share;
  state.counters["condyle_points"] = static_cast<double>(condyle_points);
  state.counters["tf_peak_bw"] = peakOf(result, "force_tf_total") / result.body_weight_N;
  state.counters["ok"] = result.status == RunStatus::Completed ? 1.0 : 0.0;
}

void runBend(benchmark::State& state, double spacing_mm, const std::string& method,
             const std::string& jacobian = "analytic") {
  const ModelConfig config = benchModel(spacing_mm, method, jacobian);
  const ContactGeometry geometry = generateImplant(config.design);
  runModel(state, config, geometry.findCloud("femur.medial_condyle")->size());
}

void BM_DeepKneeBendDefault(benchmark::State& s) {
  runBend(s, 1.6, "cvode_bdf");
}
void BM_DeepKneeBendSparse(benchmark::State& s) {
  runBend(s, 3.2, "cvode_bdf");
}
void BM_DeepKneeBendDense(benchmark::State& s) {
  runBend(s, 0.75, "cvode_bdf");
}
void BM_DeepKneeBendDopri(benchmark::State& s) {
  runBend(s, 1.6, "dopri45");
}
void runDM(benchmark::State& s, const std::string& jacobian) {
  ModelConfig config = loadModelFile(std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_cr.toml");
  config.integrator.jacobian = jacobian;
  const auto medial = config.geometry.clouds.find("femur.medial_condyle");
  runModel(s, config, medial != config.geometry.clouds.end() ? medial->second.points_mm.size() : 0);
}
void BM_DeepKneeBendDM(benchmark::State& s) {
  runDM(s, "analytic");
}
// The same with CVODE's difference-quotient Jacobian (integrator.jacobian), for comparison.
void BM_DeepKneeBendDefaultDQ(benchmark::State& s) {
  runBend(s, 1.6, "cvode_bdf", "difference_quotient");
}
void BM_DeepKneeBendDenseDQ(benchmark::State& s) {
  runBend(s, 0.75, "cvode_bdf", "difference_quotient");
}
void BM_DeepKneeBendDMDQ(benchmark::State& s) {
  runDM(s, "difference_quotient");
}
BENCHMARK(BM_DeepKneeBendDefault)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendSparse)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDense)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDopri)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDM)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDefaultDQ)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDenseDQ)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DeepKneeBendDMDQ)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace tkasim
