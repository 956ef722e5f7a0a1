// Benchmark: dopri45 vs cvode_bdf on a stiff penalty-contact problem like the knee's, a mass
// dropped under a load onto a stiff damped penalty floor, integrated through impact, bounces
// and settling with an output every millisecond (as the simulation loop calls advanceTo).
//   y = [z (m, height of the contact point above the floor, up), v (m/s)],
//   m z'' = -m g - F_load + f_c,  f_c = max(0, k d - c v) for penetration d = -z > 0, else 0,
//   k = 1e7 N/m, m = 0.05 kg, F_load = 50 N, c = 2 zeta sqrt(k m) with zeta = 0.5.
// Contact frequency sqrt(k/m) = 1.4e4 rad/s, so the explicit method is held to h <~ 2e-4 s by
// stability even once the mass rests at d = (F_load + m g) / k = 5.05 um.
// Counters: rhs_evals (derivative calls incl. Jacobians), steps, rejected, jac_evals,
// d_final_um (final penetration, should equal the static value).
// Run: build/tests/engine/integrator_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#include "engine/dynamics/integrator.hpp"

namespace tkasim {
namespace {

class PenaltyContactMass : public OdeSystem {
 public:
  int size() const override { return 2; }
  bool calcDerivative(double /*t*/, const double* y, double* ydot) override {
    const double d = -y[0];                                                    // penetration [m]
    const double contact = d > 0.0 ? std::max(0.0, k_ * d - c_ * y[1]) : 0.0;  // [N]
    ydot[0] = y[1];
    ydot[1] = (contact - F_load_) / m_ - g_;
    return true;
  }
  double calcStaticPenetration() const { return (F_load_ + m_ * g_) / k_; }  // [m]

 private:
  double m_ = 0.05;                               // [kg]
  double k_ = 1e7;                                // [N/m]
  double c_ = 2.0 * 0.5 * std::sqrt(1e7 * 0.05);  // [N s/m], zeta = 0.5
  double F_load_ = 50.0;                          // [N]
  double g_ = 9.81;                               // [m/s^2]
};

void benchmarkSettling(benchmark::State& state, IntegratorKind kind) {
  PenaltyContactMass system;
  IntegratorOptions options;
  options.rel_tol = 1e-6;
  options.abs_tol_per_state = Eigen::Vector2d(1e-9, 1e-6);  // [m], [m/s]
  const std::unique_ptr<Integrator> integrator = makeIntegrator(kind, system, options);
  const Eigen::Vector2d y0(1e-3, 0.0);  // dropped from 1 mm at rest
  Eigen::VectorXd y;
  for (auto _ : state) {
    integrator->reset(0.0, y0);
    for (int64_t i = 1; i <= state.range(0); ++i) {  // output every 1 ms
      const AdvanceResult result = integrator->advanceTo(1e-3 * i, y);
      if (!result.ok) {
        state.SkipWithError(result.message.c_str());
        return;
      }
    }
    benchmark::DoNotOptimize(y.data());
  }
  const IntegratorStats& stats = integrator->stats();
  state.counters["rhs_evals"] = static_cast<double>(stats.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["rejected"] = static_cast<double>(stats.rejected_steps);
  state.counters["jac_evals"] = static_cast<double>(stats.jacobian_evaluations);
  state.counters["d_final_um"] = -y[0] * 1e6;
  state.counters["d_static_um"] = system.calcStaticPenetration() * 1e6;
}

// Argument: simulated time in ms (0.1 s: impact and settling; 1 s: mostly resting).
BENCHMARK_CAPTURE(benchmarkSettling, dopri45, IntegratorKind::DormandPrince45)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(benchmarkSettling, cvode_bdf, IntegratorKind::CvodeBdf)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tkasim
