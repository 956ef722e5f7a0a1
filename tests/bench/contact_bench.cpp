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

BENCHMARK(BM_ContactFar);
BENCHMARK(BM_ContactResting);
BENCHMARK(BM_ContactPenetrating);
BENCHMARK(BM_ContactPenetratingPowerLaw2);

}  // namespace

BENCHMARK_MAIN();
