// Benchmark of one contact evaluation for a realistic tibiofemoral pair (issue 2): a condyle-like
// toroidal cloud (sagittal radius 38 mm, coronal 35 mm, 1.6 mm spacing, ~560 points) against a
// plateau dish (sphere of radius 58 mm fitted by a degree-6 polynomial over a 50 x 36 mm ellipse,
// hull of 20 vertices). Scenarios, by the condyle's lowest point relative to the dish bottom:
//   Far:         0.3 mm above: no point penetrates, most lie below the dish rim (the
//                realistic "almost touching" case that the early rejection must make cheap);
//   Resting:     0.1 mm into the dish: a small contact patch, most points far;
//   Penetrating: 5 mm into the dish: every point is inside the hull and penetrates.
// Counter "time_per_point" is the wall time of one evaluation divided by the number of cloud
// points (kIsIterationInvariantRate | kInvert), so for Far it is the cost per far point and for
// Penetrating the cost per penetrating point. Targets: < 5 ns and < 25 ns.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "engine/common/units.hpp"
#include "engine/contact/contact_pair.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace {
using namespace tkasim;
using units::degToRad;
using units::mmToM;

struct BenchPair {
  PointCloud cloud =
      test::makeToroidalPatchCloud(mmToM(38), mmToM(35), degToRad(34), degToRad(26), mmToM(1.6));
  HeightSurface surface = test::makeDishSurface(mmToM(58), mmToM(25), mmToM(18), 20);
  BodyMotion femur, tibia;
  ContactLaw law;

  explicit BenchPair(double penetration_mm, ContactLawKind kind, double exponent = 1.0) {
    femur.X_WB = Pose::translation(Vec3(0, mmToM(38 - penetration_mm), 0));
    femur.v_WBo = Vec3(0.01, -0.001, 0.0);  // sliding forward, slightly compressing [m/s]
    femur.w_WB = Vec3(0, 0, 0.5);           // flexing [rad/s]
    law.kind = kind;
    law.power_stiffness = 5e7;
    law.power_exponent = exponent;
  }
};

void runPair(benchmark::State& state, const BenchPair& pair) {
  ContactPairResult result;
  for (auto _ : state) {
    result = evaluateContactPair(pair.cloud, pair.surface, pair.law, pair.femur, pair.tibia);
    benchmark::DoNotOptimize(result);
  }
  const double n = static_cast<double>(pair.cloud.size());
  state.counters["points"] = n;
  state.counters["in_contact"] = result.summary.points_in_contact;
  state.counters["force_N"] = result.summary.force_W.norm();
  state.counters["time_per_point"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ContactFar(benchmark::State& state) {
  runPair(state, BenchPair(-0.3, ContactLawKind::ElasticFoundation));
}
void BM_ContactResting(benchmark::State& state) {
  runPair(state, BenchPair(0.1, ContactLawKind::ElasticFoundation));
}
void BM_ContactPenetrating(benchmark::State& state) {
  runPair(state, BenchPair(5.0, ContactLawKind::ElasticFoundation));
}
void BM_ContactPenetratingPowerLaw2(benchmark::State& state) {
  runPair(state, BenchPair(5.0, ContactLawKind::PowerLaw, 2.0));
}

// The kernel of the penetrating case: heights and gradients of the plateau polynomial (degree 6,
// 28 coefficients) for a batch of 64 points, as evaluateContactPair calls it.
void BM_PlateauHeightAndGradientBatch(benchmark::State& state) {
  const BenchPair pair(0.0, ContactLawKind::ElasticFoundation);
  std::vector<double> u(64), v(64), h(64), hu(64), hv(64);
  for (int k = 0; k < 64; ++k) {
    u[k] = mmToM(-20.0 + 0.6 * k);
    v[k] = mmToM(-12.0 + 0.37 * k);
  }
  for (auto _ : state) {
    pair.surface.height().calcValuesAndGradients(u, v, h, hu, hv);
    benchmark::DoNotOptimize(h.data());
    benchmark::ClobberMemory();
  }
  state.counters["time_per_point"] = benchmark::Counter(
      64, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// With --benchmark_repetitions=N, also report the fastest repetition: on a shared machine it is
// the least disturbed one.
double fastest(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

BENCHMARK(BM_ContactFar)->ComputeStatistics("min", fastest);
BENCHMARK(BM_ContactResting)->ComputeStatistics("min", fastest);
BENCHMARK(BM_ContactPenetrating)->ComputeStatistics("min", fastest);
BENCHMARK(BM_ContactPenetratingPowerLaw2)->ComputeStatistics("min", fastest);
BENCHMARK(BM_PlateauHeightAndGradientBatch)->ComputeStatistics("min", fastest);

}  // namespace
