// The quasi-static solver (engine/sim/quasi_static.hpp, knee_equilibrium.hpp) on the default
// design: a deep knee bend solved pose by pose completes with every channel of a dynamic run
// plus the Newton counts, each pose balanced to the tolerance at exactly its flexion (the knee's
// Jacobian: knee_equilibrium_jacobian_test.cpp); friction off (the same equilibria
// for any friction coefficient); statuses (not converged, input rejected) instead of crashes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/common/units.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_equilibrium.hpp"
#include "engine/sim/output_channels.hpp"
#include "engine/sim/quasi_static.hpp"
#include "engine/statics/newton_solver.hpp"
#include "tests/support/passive_flexion.hpp"
#include "tests/support/run_series.hpp"

namespace tkasim {
namespace {

using test::series;

const std::string kSourceDir = TKASIM_SOURCE_DIR;

ModelConfig quasiStatic(ModelConfig c) {
  c.activity.solver = "quasi_static";
  return c;
}

TEST(QuasiStatic, DeepKneeBendBalancesEveryPoseAtItsFlexion) {
  const ModelConfig config = quasiStatic(defaultModelConfig());
  const RunResult run = simulate(config);
  ASSERT_EQ(run.status, RunStatus::Completed) << run.message;
  // 5 to 120 deg in 1 deg steps
  ASSERT_EQ(run.sampleCount(), 116u);
  const std::vector<ChannelInfo> listed = listOutputChannels(KneeModel::build(config));
  ASSERT_EQ(run.channels.size(), listed.size() + 2);
  for (std::size_t k = 0; k < listed.size(); ++k) EXPECT_EQ(run.channels[k].name, listed[k].name);
  EXPECT_EQ(run.channels[listed.size()].name, "newton_iterations");
  EXPECT_EQ(run.channels[listed.size() + 1].name, "equilibrium_residual");
  const auto& flexion = series(run, "flexion");
  const auto& desired = series(run, "flexion_desired");
  const auto& time = series(run, "time");
  const auto& residual = series(run, "equilibrium_residual");
  const auto& iterations = series(run, "newton_iterations");
  for (std::size_t i = 0; i < flexion.size(); ++i) {
    EXPECT_NEAR(flexion[i], 5.0 + i, 1e-9);
    EXPECT_NEAR(desired[i], 5.0 + i, 1e-9);
    EXPECT_LE(residual[i], config.activity.quasi_static_tolerance_N);
    EXPECT_LE(iterations[i], i == 0 ? 1000 : 100);
    if (i > 0) {
      EXPECT_GT(time[i], time[i - 1]);
    }
  }
  EXPECT_DOUBLE_EQ(time.front(), 0.0);
  EXPECT_DOUBLE_EQ(time.back(), config.activity.duration_s);
  // The quadriceps carry the flexion moment: more force deeper in the bend.
  const auto& quad = series(run, "quadriceps_force");
  EXPECT_GT(quad.back(), 3 * quad[10]);
  for (double f : series(run, "force_tf_total")) EXPECT_GT(f, 0.5 * run.body_weight_N);
}

TEST(QuasiStatic, FrictionDoesNotChangeTheEquilibria) {
  // Every body is at rest in a quasi-static pose, so the regularised Coulomb friction (and the
  // Hunt-Crossley damping) give zero: the same poses for any friction coefficient.
  ModelConfig rough = quasiStatic(defaultModelConfig()), smooth = rough;
  rough.activity.end_flexion_deg = smooth.activity.end_flexion_deg = 60;
  for (auto& [name, pair] : rough.contact) pair.friction = 0.3;
  for (auto& [name, pair] : smooth.contact) pair.friction = 0;
  const RunResult a = simulate(rough), b = simulate(smooth);
  ASSERT_EQ(a.status, RunStatus::Completed) << a.message;
  ASSERT_EQ(b.status, RunStatus::Completed) << b.message;
  for (const char* name : {"medial_ap", "lateral_ap", "axial_rotation", "force_tf_total",
                           "force_pf", "quadriceps_force"})
    EXPECT_EQ(series(a, name), series(b, name)) << name;
}

TEST(QuasiStatic, ABendThatCannotBeBalancedEndsNotConvergedWithItsFlexion) {
  // A tolerance below the round-off of kN-sized contact sums (1e-13 N, relative 1e-16; model
  // files cannot ask for it, the C++ configuration can): Newton cannot reach it, and the run
  // ends with a status naming the flexion and the residual, keeping no sample.
  ModelConfig config = quasiStatic(defaultModelConfig());
  config.activity.quasi_static_tolerance_N = 1e-13;
  const RunResult run = simulate(config);
  EXPECT_EQ(run.status, RunStatus::NotConverged);
  EXPECT_EQ(run.sampleCount(), 0u);
  EXPECT_NE(run.message.find("flexion"), std::string::npos) << run.message;
  EXPECT_NE(run.message.find("residual"), std::string::npos) << run.message;
}

TEST(QuasiStatic, DmStartPoseIsBalancedAfterTheDynamicRelaxation) {
  // On DM, Newton from the seated pose stalls at 18 N in a false minimum of |R| (quasi_static.hpp,
  // relaxStartDynamically); the dynamic relaxation of the hold puts it in the equilibrium's basin.
  ModelConfig config = quasiStatic(loadModelFile(kSourceDir + "/studies/models/dm_cr.toml"));
  config.activity.end_flexion_deg = 15;
  const RunResult run = simulate(config);
  ASSERT_EQ(run.status, RunStatus::Completed) << run.message;
  ASSERT_EQ(run.sampleCount(), 11u);  // 5 to 15 deg
  for (double r : series(run, "equilibrium_residual"))
    EXPECT_LE(r, config.activity.quasi_static_tolerance_N);
  // The relaxation's equilibrium, not the stalled one (139 N): the quadriceps hold the flexion
  // moment of half the body weight at 5 deg with about 189 N (the dynamic hold's 189.1 N; 245 N
  // with the constant 100 N hamstrings before dm.osim's Hill heads, 49.6 N there).
  EXPECT_GT(series(run, "quadriceps_force").front(), 170);
}

// The value of a dynamic run's channel at `flexion`, interpolated at its first crossing in the
// activity (t >= 0).
double valueAtFlexion(const RunResult& run, const std::string& name, double flexion) {
  const auto& t = series(run, "time");
  const auto& f = series(run, "flexion");
  const auto& v = series(run, name);
  for (std::size_t j = 1; j < f.size(); ++j)
    if (t[j - 1] >= 0 && f[j - 1] <= flexion && f[j] >= flexion) {
      const double w = (flexion - f[j - 1]) / (f[j] - f[j - 1]);
      return v[j - 1] * (1 - w) + v[j] * w;
    }
  throw std::runtime_error("the dynamic run never reaches " + std::to_string(flexion) + " deg");
}

// One channel's agreement band: |quasi-static - dynamic| <= absolute + relative x the dynamic
// run's peak |value| over the compared range (mm or deg; a fraction).
struct Band {
  const char* name;
  double absolute, relative;
};

// Issue 13's bands (condyle AP 0.5 mm, rotations 0.5 deg, TF and PF forces 5 % of their peak)
// and the `extra` ones at every quasi-static pose of q with flexion in [from_deg, to_deg],
// against the dynamic run d interpolated at the same flexion; records each channel's largest
// difference.
void expectAgreement(const RunResult& d, const RunResult& q, std::vector<Band> extra,
                     double from_deg, double to_deg) {
  std::vector<Band> bands = {{"medial_ap", 0.5, 0},       {"lateral_ap", 0.5, 0},
                             {"axial_rotation", 0.5, 0},  {"varus_valgus", 0.5, 0},
                             {"force_tf_total", 0, 0.05}, {"force_pf", 0, 0.05}};
  bands.insert(bands.end(), extra.begin(), extra.end());
  const auto& flexion = series(q, "flexion");
  const auto compared = [&](double f) { return f >= from_deg && f <= to_deg; };
  for (const Band& band : bands) {
    double peak = 0, worst = 0;
    for (double f : flexion)
      if (compared(f)) peak = std::max(peak, std::abs(valueAtFlexion(d, band.name, f)));
    const double tolerance = band.absolute + band.relative * peak;
    const auto& value = series(q, band.name);
    for (std::size_t k = 0; k < flexion.size(); ++k) {
      if (!compared(flexion[k])) continue;
      const double dynamicValue = valueAtFlexion(d, band.name, flexion[k]);
      worst = std::max(worst, std::abs(value[k] - dynamicValue));
      EXPECT_NEAR(value[k], dynamicValue, tolerance) << band.name << " at " << flexion[k] << " deg";
    }
    ::testing::Test::RecordProperty(std::string(band.name) + "_largest_difference",
                                    std::to_string(worst));
  }
}

TEST(QuasiStatic, DmAgreesWithASlowDynamicBendOfTheSamePhysics) {
  // Bands (issue 13, stated before the comparison): condyle AP 0.5 mm, rotations 0.5 deg, TF and
  // PF forces 5 % of their peak, over 10-120 deg (issue 13's range; until the trust region was
  // carried along the path, newton_solver.hpp, the DM bend stopped not_converged at 74 deg and
  // this test ran to 70). The dynamic bend is 30 s long and has the quasi-static solver's
  // physics: friction off (zero at rest) and the VM share held at its initial value (the VM/VL
  // drift controller has no static counterpart, quasi_static.hpp). With them on (friction 0.04,
  // the drift to a share of 0.22) the figures to 70 deg were: medial AP 0.50 mm, patellar spin
  // 5.1 deg.
  const ModelConfig dm = loadModelFile(kSourceDir + "/studies/models/dm_cr.toml");
  ModelConfig dynamic = dm;
  dynamic.activity.end_flexion_deg = 120;
  dynamic.activity.duration_s = 30;
  dynamic.output.sample_rate_Hz = 20;
  dynamic.controller.vm_share_gain_per_mm_s = 0;
  for (auto& [name, pair] : dynamic.contact) pair.friction = 0;
  ModelConfig statics = quasiStatic(dm);
  statics.activity.end_flexion_deg = 120;
  const RunResult d = simulate(dynamic), q = simulate(statics);
  ASSERT_EQ(d.status, RunStatus::Completed) << d.message;
  ASSERT_EQ(q.status, RunStatus::Completed) << q.message;
  expectAgreement(d, q, {}, 10, 120);
}

TEST(QuasiStatic, DefaultDesignAgreesWithASlowDynamicBend) {
  // Bands (issue 13, stated before the comparison): condyle AP 0.5 mm, rotations 0.5 deg, TF, PF
  // and posterior cam forces 5 % of their peak, over 10-120 deg. The dynamic bend is 30 s long,
  // friction off (zero at rest) and its VM/VL drift controller on (knee_control.cpp; the static
  // share stays at its initial value). Largest differences measured: medial AP 0.14 mm, lateral
  // 0.12 mm, axial rotation 0.19 deg, TF 29 N, PF 44 N, cam 5 N. With the dynamic run's friction
  // on (0.04) instead: medial AP 0.65 mm, lateral 0.45 mm, PF 124 N, cam 25 N (of a 27 N band):
  // the 0.65 mm of the issue is friction, not the VM/VL controller: the regularised friction,
  // mu |F_n| v_t / sqrt(v_t^2 + v_reg^2) (contact_law.hpp), still carries a part of mu |F_n| at
  // the slow bend's sliding speeds, which the frictionless equilibrium leaves out.
  // The dynamic run starts seated and settles in the hold: frictionless, its equilibrium start
  // does not settle (not_converged, 10,381 steps in the hold, on main too: the near-neutral ML
  // mode of engine/MODEL.md 8a is undamped without friction).
  ModelConfig dynamic = defaultModelConfig();
  dynamic.activity.duration_s = 30;
  dynamic.activity.start_pose = "seated";
  dynamic.output.sample_rate_Hz = 20;
  for (auto& [name, pair] : dynamic.contact) pair.friction = 0;
  ModelConfig statics = quasiStatic(dynamic);
  const RunResult d = simulate(dynamic), q = simulate(statics);
  ASSERT_EQ(d.status, RunStatus::Completed) << d.message;
  ASSERT_EQ(q.status, RunStatus::Completed) << q.message;
  expectAgreement(d, q, {{"force_cam_posterior", 0, 0.05}}, 10, 120);
}

TEST(QuasiStatic, PassiveFlexionBalancesTheServoAndAgreesWithASlowDynamicOne) {
  // A passive flexion (engine/MODEL.md 7b) solved pose by pose: the flexion servo's torque is the
  // unknown that balances the flexion moment. Bands (issue 13's, stated before the comparison):
  // condyle AP 0.5 mm, rotations 0.5 deg, TF and PF forces and the servo's moment 5 % of their
  // peak, over 10-89 deg (the servo's lag, moment / K, keeps the dynamic run a few hundredths of
  // a degree short of 90), against a 20 s dynamic passive flexion with the quasi-static solver's
  // physics (friction off; the muscles' drive is constant in a passive flexion).
  ModelConfig dynamic = test::passiveFlexion(90, 20);
  dynamic.output.sample_rate_Hz = 20;
  ModelConfig statics = quasiStatic(dynamic);
  for (auto& [name, pair] : dynamic.contact) pair.friction = 0;
  const RunResult d = simulate(dynamic), q = simulate(statics);
  ASSERT_EQ(d.status, RunStatus::Completed) << d.message;
  ASSERT_EQ(q.status, RunStatus::Completed) << q.message;
  const auto& flexion = series(q, "flexion");
  EXPECT_NEAR(flexion.back(), 90, 1e-9);  // every pose at exactly its flexion
  for (double r : series(q, "equilibrium_residual"))
    EXPECT_LE(r, statics.activity.quasi_static_tolerance_N);
  for (double f : series(q, "quadriceps_force")) EXPECT_NEAR(f, 0.02 * (1444 + 2255 + 1873), 1e-9);
  expectAgreement(d, q, {{"flexion_servo_moment", 0, 0.05}}, 10, 89);
}

TEST(QuasiStatic, BadInputIsRejectedNotThrown) {
  ModelConfig config = quasiStatic(defaultModelConfig());
  config.contact["medial_tf"].surface = "insert.no_such_plateau";
  const RunResult run = simulate(config);
  EXPECT_EQ(run.status, RunStatus::InputRejected);
  EXPECT_NE(run.message.find("no_such_plateau"), std::string::npos) << run.message;
}

}  // namespace
}  // namespace tkasim
