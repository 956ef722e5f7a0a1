// The knee simulation: static settling, determinism, bad input, and the default deep knee bend
// against the plausibility envelope of engine/MODEL.md section 9.
#include "engine/sim/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/model/model_config.hpp"
#include "engine/sim/initial_pose.hpp"
#include "tests/support/passive_flexion.hpp"
#include "tests/support/run_series.hpp"

namespace tkasim {
namespace {

using test::series;

ModelConfig shortBend() {
  ModelConfig c = defaultModelConfig();
  c.activity.duration_s = 0.6;
  c.activity.settle_s = 0.2;
  c.activity.end_flexion_deg = 25;
  return c;
}

TEST(KneeSimulation, InitialPoseTouchesWithoutPenetration) {
  const ModelConfig c = defaultModelConfig();
  const KneeModel m = KneeModel::build(c);
  const Activity a(c.activity, m.ankle_T);
  KneeSystem s(m, a);
  const InitialPose p = findInitialPose(s);
  EXPECT_LT(std::abs(p.medial_gap_m), 1e-5);  // within 0.01 mm
  EXPECT_LT(std::abs(p.lateral_gap_m), 1e-5);
  EXPECT_LT(std::abs(p.patella_gap_m), 1e-5);
}

// Rest lengths after findInitialPose for a model, as a run would start it.
std::vector<double> restLengthsOf(const ModelConfig& c) {
  const KneeModel m = KneeModel::build(c);
  const Activity a(c.activity, m.ankle_T);
  KneeSystem s(m, a);
  findInitialPose(s);
  return s.calibration().bundle_rest_length;
}

TEST(KneeSimulation, LigamentRestLengthsComeFromTheReferencePose) {
  // Updated at the start: a rise from 55 deg takes them at 55 deg. Not updated (the default):
  // at the seated pose of the reference flexion, the same as a bend that starts there.
  ModelConfig bend = defaultModelConfig();  // starts at 5 deg
  // untwisted at its start, as the reference pose is (no tibial rotation coupled to the lean)
  bend.activity.tibial_rotation_per_dorsiflexion = 0;
  bend.ligament_lengths.update_initial = true;
  ModelConfig rise = defaultModelConfig();
  rise.activity.kind = "rise";
  rise.activity.start_flexion_deg = 55;
  rise.activity.end_flexion_deg = 5;
  rise.ligament_lengths.update_initial = true;
  const std::vector<double> atBend = restLengthsOf(bend), atRiseStart = restLengthsOf(rise);
  rise.ligament_lengths.update_initial = false;
  rise.ligament_lengths.reference_flexion_deg = bend.activity.start_flexion_deg;
  const std::vector<double> atReference = restLengthsOf(rise);
  ASSERT_EQ(atBend.size(), atReference.size());
  double largestChange = 0;
  for (std::size_t k = 0; k < atBend.size(); ++k) {
    EXPECT_NEAR(atReference[k], atBend[k], 1e-12) << "bundle " << k;
    largestChange = std::max(largestChange, std::abs(atRiseStart[k] - atBend[k]) / atBend[k]);
  }
  EXPECT_GT(largestChange, 0.05);  // some bundle is > 5 % longer or shorter at 55 deg
}

// Issue 18: every shipped activity runs with the built-in defaults. A rise from 90 deg ended
// femur_off_insert when the rest lengths were taken at its squat (update_initial true).
TEST(KneeSimulation, RisesCompleteWithTheDefaults) {
  for (double start : {90.0, 55.0}) {
    ModelConfig rise = defaultModelConfig();
    rise.activity.kind = "rise";
    rise.activity.start_flexion_deg = start;
    rise.activity.end_flexion_deg = 5;
    const RunResult r = simulate(rise);
    EXPECT_EQ(r.status, RunStatus::Completed) << start << ": " << r.message;
    EXPECT_LT(r.stats.steps, 40000) << start;  // 18-23k; 123k when they were taken at 55 deg
    EXPECT_NEAR(series(r, "flexion").back(), 5, 3) << start;
  }
}

// A passive flexion (engine/MODEL.md section 7b): the tibia stays where it is held, nothing
// loads the hip, the muscles stay at 2 % of their maxima, and the servo takes the femur to the
// end flexion; once the target stops (zero desired speed), the servo's torque is its static
// law, K (theta_d - theta) - C theta', with theta' the flexion's rate from the samples.
TEST(KneeSimulation, PassiveFlexionFollowsItsServoWithTheTibiaHeld) {
  ModelConfig c = test::passiveFlexion(60, 1);
  c.activity.settle_s = 0.2;
  const RunResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
  const auto &fl = series(r, "flexion"), &target = series(r, "flexion_desired");
  const auto& servo = series(r, "flexion_servo_moment");
  const std::size_t n = fl.size();
  EXPECT_NEAR(fl.back(), 60, 0.5);
  for (const char* held : {"pose.tibia.x", "pose.tibia.y", "pose.tibia.z", "pose.tibia.qx",
                           "pose.tibia.qy", "pose.tibia.qz"}) {
    const auto& v = series(r, held);
    EXPECT_EQ(*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())) << held;
  }
  for (const char* zero : {"hip_force_x", "hip_force_y", "hip_force_z", "hip_extension_moment"})
    EXPECT_EQ(series(r, zero).back(), 0.0) << zero;
  EXPECT_NEAR(series(r, "quadriceps_force").back(), 0.02 * (1444 + 2255 + 1873), 1e-9);
  // the servo's moment at the last sample from its law (rate by a backward difference)
  const double dt = series(r, "time")[n - 1] - series(r, "time")[n - 2];
  const double rate = (fl[n - 1] - fl[n - 2]) / dt;  // [deg/s]
  const double K = c.activity.flexion_servo_stiffness_Nm_per_deg,
               C = c.activity.flexion_servo_damping_Nm_s_per_deg;
  EXPECT_NEAR(servo.back(), K * (target.back() - fl.back()) - C * rate,
              0.05 * std::abs(servo.back()) + 0.2);
  EXPECT_GT(std::abs(servo.back()), 0.5);  // the passive knee needs a moment to stay flexed
}

TEST(KneeSimulation, TwoRunsAreBitIdentical) {
  const RunResult a = simulate(shortBend()), b = simulate(shortBend());
  ASSERT_EQ(a.status, RunStatus::Completed) << a.message;
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    ASSERT_EQ(a.channels[i].values.size(), b.channels[i].values.size());
    for (std::size_t k = 0; k < a.channels[i].values.size(); ++k) {
      const double x = a.channels[i].values[k], y = b.channels[i].values[k];
      ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << a.channels[i].name << " " << k;
    }
  }
}

TEST(KneeSimulation, StandingKneeSettlesToTheStaticLoad) {
  // Hold 5 deg: after settling, the vertical knee load balances the weight above the knee.
  ModelConfig c = defaultModelConfig();
  c.activity.settle_s = 1.5;
  c.activity.duration_s = 0.1;
  c.activity.end_flexion_deg = 5.1;
  const RunResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
  const KneeModel m = KneeModel::build(c);
  // ground reaction = knee load on the shank + shank weight = total weight above the ankle.
  const double weightAbove = (m.femur.mass + m.patella.mass + m.shank_foot_mass) * 9.80665;
  const double grf = series(r, "ground_reaction_y").back();
  EXPECT_NEAR(grf, weightAbove, 0.01 * weightAbove);
}

TEST(KneeSimulation, EquilibriumStartCarriesTheStaticLoadFromTheFirstSample) {
  // activity.start_pose = "equilibrium" (the default): the run starts at the static equilibrium
  // of the start flexion, so the ground reaction balances the weight above the ankle already at
  // the first sample and stays there through the hold; the seated start begins unloaded (the
  // bodies touch without penetrating) and needs the hold to settle.
  ModelConfig c = defaultModelConfig();
  c.activity.settle_s = 0.2;
  c.activity.duration_s = 0.1;
  c.activity.end_flexion_deg = 5.1;
  const KneeModel m = KneeModel::build(c);
  const double weightAbove = (m.femur.mass + m.patella.mass + m.shank_foot_mass) * 9.80665;
  const RunResult r = simulate(c);
  ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
  const std::vector<double>& grf = series(r, "ground_reaction_y");
  const std::vector<double>& time = series(r, "time");
  for (std::size_t k = 0; k < grf.size() && time[k] <= 0; ++k)
    EXPECT_NEAR(grf[k], weightAbove, 0.01 * weightAbove) << "t = " << time[k];
  c.activity.start_pose = "seated";
  const RunResult seated = simulate(c);
  ASSERT_EQ(seated.status, RunStatus::Completed) << seated.message;
  EXPECT_GT(std::abs(series(seated, "ground_reaction_y").front() - weightAbove), 0.1 * weightAbove);
}

TEST(KneeSimulation, EquilibriumStartAgreesWithTheSeatedSettleAfterTheHold) {
  // Bands stated before the comparison was first run (issue 16): after the 0.5 s hold, condyle
  // AP within 0.3 mm, knee rotations within 0.3 deg, flexion within 0.1 deg, tibiofemoral,
  // patellofemoral and quadriceps forces within 3 % of the seated run's peak.
  ModelConfig c = defaultModelConfig();
  c.activity.duration_s = 1.5;
  c.activity.end_flexion_deg = 40;
  const RunResult equilibrium = simulate(c);
  c.activity.start_pose = "seated";
  const RunResult seated = simulate(c);
  ASSERT_EQ(equilibrium.status, RunStatus::Completed) << equilibrium.message;
  ASSERT_EQ(seated.status, RunStatus::Completed) << seated.message;
  const std::vector<double>& time = series(seated, "time");
  ASSERT_EQ(time, series(equilibrium, "time"));
  auto expectWithin = [&](const std::string& name, double band) {
    const std::vector<double>& a = series(seated, name);
    const std::vector<double>& b = series(equilibrium, name);
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (time[k] < 0) continue;
      ASSERT_NEAR(a[k], b[k], band) << name << " at t = " << time[k];
    }
  };
  auto peakOf = [&](const std::string& name) {
    const std::vector<double>& a = series(seated, name);
    return *std::max_element(a.begin(), a.end());
  };
  for (const char* name : {"medial_ap", "lateral_ap"}) expectWithin(name, 0.3);  // mm
  for (const char* name : {"axial_rotation", "varus_valgus", "patella_tilt"})
    expectWithin(name, 0.3);  // deg
  expectWithin("flexion", 0.1);
  for (const char* name :
       {"force_tf_total", "force_tf_medial", "force_tf_lateral", "force_pf", "quadriceps_force"})
    expectWithin(name, 0.03 * peakOf(name));
  // and it costs less: no settling transient
  EXPECT_LT(equilibrium.stats.rhs_evaluations, seated.stats.rhs_evaluations);
}

TEST(KneeSimulation, BadModelIsRejectedWithAReason) {
  ModelConfig c = defaultModelConfig();
  c.contact["medial_tf"].surface = "insert.no_such_plateau";
  const RunResult r = simulate(c);
  EXPECT_EQ(r.status, RunStatus::InputRejected);
  EXPECT_NE(r.message.find("no_such_plateau"), std::string::npos) << r.message;
}

TEST(KneeSimulation, WallTimeLimitStopsTheRunAndKeepsItsSamples) {
  // Stiff contact and a very tight tolerance make the run slow, so that a 0.3 s limit falls
  // inside the integration; the status says so and the samples computed so far are kept.
  ModelConfig c = defaultModelConfig();
  c.integrator.rel_tol = 1e-9;
  c.integrator.abs_tol_mm = 1e-7;
  const RunResult r = simulate(c, RunOptions{0.3});
  EXPECT_EQ(r.status, RunStatus::WallTimeLimit) << r.message;
  EXPECT_NE(r.message.find("wall-time limit"), std::string::npos) << r.message;
  EXPECT_LT(r.stats.wall_time_s, 2.0);
  EXPECT_GT(r.sampleCount(), 0u);
  EXPECT_LT(r.end_time_s, 6.0);
}

class DefaultDeepKneeBend : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { result_ = new RunResult(simulate(defaultModelConfig())); }
  static void TearDownTestSuite() { delete result_; }
  static RunResult* result_;
  double peak(const std::string& name, double* atFlexion = nullptr) const {
    const auto& v = series(*result_, name);
    const auto it = std::max_element(v.begin(), v.end());
    if (atFlexion) *atFlexion = series(*result_, "flexion")[it - v.begin()];
    return *it / result_->body_weight_N;
  }
};
RunResult* DefaultDeepKneeBend::result_ = nullptr;

TEST_F(DefaultDeepKneeBend, CompletesAndReachesTheTargetFlexion) {
  ASSERT_EQ(result_->status, RunStatus::Completed) << result_->message;
  EXPECT_NEAR(series(*result_, "flexion").back(), 120.0, 6.0);
}

TEST_F(DefaultDeepKneeBend, TibiofemoralForceIsInTheTelemetricRange) {
  double at = 0;
  const double total = peak("force_tf_total", &at);
  EXPECT_GE(total, 2.5);
  EXPECT_LE(total, 5.0);
  EXPECT_GT(at, 60.0);
  EXPECT_GT(peak("force_tf_medial"), 0.5);  // both condyles loaded
  EXPECT_GT(peak("force_tf_lateral"), 0.5);
  // neither condyle lifts off in a symmetric bend
  const auto& lm = series(*result_, "liftoff_medial");
  const auto& ll = series(*result_, "liftoff_lateral");
  EXPECT_EQ(std::count(lm.begin(), lm.end(), 1.0) + std::count(ll.begin(), ll.end(), 1.0), 0);
}

TEST_F(DefaultDeepKneeBend, PatellofemoralForceIsInTheEnvelopeAndAboveTibiofemoral) {
  // engine/MODEL.md section 9: 3-7.6 BW in a deep squat, above the tibiofemoral force; the issue's
  // envelope is 2-8 BW.
  const double pf = peak("force_pf");
  EXPECT_GE(pf, 2.0);
  EXPECT_LE(pf, 8.0);
  EXPECT_GT(pf, peak("force_tf_total"));
}

TEST_F(DefaultDeepKneeBend, QuadricepsToPatellarTendonRatioFollowsTheLiterature) {
  // engine/MODEL.md section 9: about 0.86 at 10 deg and 1.55 at 70 deg of flexion. The ratio is set
  // by the patella's moment balance, so it checks the tendon lines and the quadriceps' wrap.
  const auto& flexion = series(*result_, "flexion");
  const auto& quad = series(*result_, "quadriceps_force");
  const auto& tendon = series(*result_, "patellar_ligament_force");
  auto ratioAt = [&](double f) {
    std::size_t k = 0;
    while (k + 1 < flexion.size() && flexion[k] < f) ++k;
    return quad[k] / tendon[k];
  };
  EXPECT_NEAR(ratioAt(10), 0.86, 0.2);
  EXPECT_NEAR(ratioAt(70), 1.55, 0.25);
}

TEST_F(DefaultDeepKneeBend, PatellaTracksTheGrooveWithoutSaturatingTheVastiSplit) {
  // The dome stays seated: tilt below 15 deg (a patella tilted further rides on one facet), and
  // the VM/VL controller corrects drift without sitting at its bounds (0.05, 0.95).
  const auto& tilt = series(*result_, "patella_tilt");
  const auto& share = series(*result_, "vm_share");
  for (std::size_t k = 0; k < tilt.size(); ++k) {
    ASSERT_LT(std::abs(tilt[k]), 15.0) << "sample " << k;
    ASSERT_GT(share[k], 0.06) << "sample " << k;
    ASSERT_LT(share[k], 0.94) << "sample " << k;
  }
}

TEST_F(DefaultDeepKneeBend, PosteriorStabilisingCamEngagesBetween60And100Deg) {
  const auto& cam = series(*result_, "force_cam_posterior");
  const auto& flexion = series(*result_, "flexion");
  const auto it = std::find_if(cam.begin(), cam.end(), [](double f) { return f > 10.0; });
  ASSERT_NE(it, cam.end());
  const double engage = flexion[it - cam.begin()];
  EXPECT_GT(engage, 60.0);
  EXPECT_LT(engage, 100.0);
}

TEST_F(DefaultDeepKneeBend, CondylesRollBackAfterCamEngagementAndStayOnThePlateaus) {
  const auto& flexion = series(*result_, "flexion");
  const auto& medial = series(*result_, "medial_ap");
  const auto& lateral = series(*result_, "lateral_ap");
  auto at = [&](const std::vector<double>& v, double f) {
    std::size_t k = 0;
    while (k + 1 < flexion.size() && flexion[k] < f) ++k;
    return v[k];
  };
  EXPECT_LT(at(lateral, 118), at(lateral, 80) - 2.0);  // PS: rollback after the cam engages
  EXPECT_LT(at(medial, 118), at(medial, 80) - 2.0);
  for (double v : medial) EXPECT_GT(v, -20.0);
  // smooth lowest points during the activity: no sample-to-sample jump larger than 0.5 mm
  const auto& time = series(*result_, "time");
  for (std::size_t k = 1; k < medial.size(); ++k)
    if (time[k - 1] >= 0) {
      EXPECT_LT(std::abs(medial[k] - medial[k - 1]), 0.5) << time[k];
    }
}

}  // namespace
}  // namespace tkasim
