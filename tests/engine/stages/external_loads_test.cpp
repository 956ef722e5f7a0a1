// Stage 5 (knee_stages.hpp): the hip spring-damper, the hip extensors and the hip and ground
// loads.
#include <cmath>

#include "engine/common/units.hpp"
#include "tests/engine/stages/seated_knee.hpp"

namespace tkasim {
namespace {

TEST(ExternalLoads, HipSpringIsMinusTheGradientOfItsEnergy) {
  ModelConfig c = defaultModelConfig();
  c.activity.upper_body_over_foot = false;  // the spring alone (the extensors: the test below)
  test::SeatedKnee knee(c);
  const Eigen::VectorXd y =
      test::moveBody(knee.model, knee.pose.y, kFemurState, Vec3(0, 0, 4e-3), Vec3(0, 0.02, 0));
  KneeData& d = knee.calcMotions(y);
  calcExternalLoads(knee.model, knee.calibration(), d);
  const KneeModel& m = knee.model;
  auto U = [&](const Eigen::VectorXd& x) {  // 1/2 k (z - z_rest)^2
    const double z = (calcFemurMotion(m, x.data()).X_WB * m.hip_F).z();
    const double dz = z - knee.calibration().hip_rest_z;
    return 0.5 * m.hip_ml_stiffness * dz * dz;
  };
  const auto [dp, dtheta] = test::calcBodyGradient(m, y, kFemurState, U);
  const BodyWrench& w = d.wrenchOf(BodyId::Femur);
  EXPECT_GT(w.force_W.norm(), 1.0);
  EXPECT_LT((w.force_W + dp).norm(), 1e-6 * w.force_W.norm());
  EXPECT_LT((w.torque_W + dtheta).norm(), 1e-6 * w.force_W.norm());
  EXPECT_EQ(d.wrenchOf(BodyId::Tibia).force_W, Vec3::Zero());  // a load from outside the knee
}

// With upper_body_over_foot the femur takes the extensors' pure torque -W_HAT (x_COM - x_hip)
// about ground z on top of the spring's force (its reaction is on the prescribed pelvis).
TEST(ExternalLoads, HipExtensorsAddTheirTorqueToTheFemur) {
  ModelConfig c = defaultModelConfig();
  c.activity.com_ahead_of_ankle_mm = 40;
  test::SeatedKnee knee(c);
  const KneeModel& m = knee.model;
  KneeData& d = knee.calcMotions();
  calcExternalLoads(m, knee.calibration(), d);
  const Vec3 hip_W = d.femur.X_WB * m.hip_F;
  const double expected = -m.upper_body_mass * units::kGravity * (0.040 - hip_W.x());
  EXPECT_GT(std::abs(expected), 1.0);
  EXPECT_NEAR(d.hip_torque_W.z(), expected, 1e-9);
  EXPECT_EQ(d.hip_torque_W.x(), 0.0);
  EXPECT_EQ(d.hip_torque_W.y(), 0.0);
  // the femur's torque: the extensors' plus the spring's moment about the femur's origin
  const Vec3 spring = d.hip_force_W + Vec3(0, m.upper_body_mass * units::kGravity, 0);
  const Vec3 springMoment = (hip_W - d.femur.X_WB.p).cross(spring);
  EXPECT_LT((d.wrenchOf(BodyId::Femur).torque_W - springMoment - d.hip_torque_W).norm(), 1e-9);
}

TEST(ExternalLoads, HipDamperOpposesTheHipsMlVelocity) {
  test::SeatedKnee knee;
  Eigen::VectorXd y = knee.pose.y;
  y(kFemurState + 9) = 0.1;  // the femur's COM moves laterally at 0.1 m/s
  KneeData& d = knee.calcMotions(y);
  calcExternalLoads(knee.model, knee.calibration(), d);
  EXPECT_NEAR(d.wrenchOf(BodyId::Femur).force_W.z(), -knee.model.hip_ml_damping * 0.1, 1e-9);
}

TEST(ExternalLoads, HipAndGroundLoadsBalanceWhatActsOnTheShank) {
  test::SeatedKnee knee;
  KneeData& d = knee.calcMotions();
  calcKneeLoads(knee.model, knee.calibration(), MuscleDrive{800, 0.4}, d);
  const KneeModel& m = knee.model;
  const Vec3 onShank = d.wrenchOf(BodyId::Tibia).force_W + d.wrenchOf(BodyId::Insert).force_W;
  EXPECT_EQ(d.knee_force_on_tibia_W, onShank);
  const Vec3 weight(0, -m.shank_foot_mass * units::kGravity, 0);
  EXPECT_LT((d.ground_reaction_W + onShank + weight).norm(), 1e-9);  // quasi-static shank
  EXPECT_NEAR(d.hip_force_W.y(), -m.upper_body_mass * units::kGravity, 1e-12);
}

// A passive flexion (engine/MODEL.md section 7b): the servo torque is K (theta_d - theta) +
// C (theta_d' - theta') about the femur's ML axis, its reaction on the tibia; the femur's weight
// is cancelled, the shank's supine weight m_s g x_F acts on the femur at the shank's COM (a point
// of T), the patella's weight acts along -x_F.
ModelConfig passiveConfig() {
  ModelConfig c = defaultModelConfig();
  c.activity.kind = "passive_flexion";
  c.activity.start_pose = "seated";
  c.activity.start_flexion_deg = 20;
  c.activity.end_flexion_deg = 90;
  return c;
}

TEST(ExternalLoads, PassiveFlexionServoIsAStiffnessAndADamperOnTheFlexionError) {
  test::SeatedKnee knee(passiveConfig());
  const KneeModel& m = knee.model;
  EXPECT_NEAR(m.flexion_servo_stiffness, 100 / units::kDeg, 1e-9);
  Eigen::VectorXd y = knee.pose.y;
  KneeData& d = knee.calcMotions(y);
  const FlexionTarget target{d.knee.flexion + 2 * units::kDeg, 0.3, 0};
  calcControl(m, 0.1, target, y.data(), d);
  const double expected = m.flexion_servo_stiffness * 2 * units::kDeg +
                          m.flexion_servo_damping * (0.3 - d.flexion_rate);
  EXPECT_NEAR(d.control.flexion_servo_torque, expected, 1e-9 * std::abs(expected));
  EXPECT_GT(expected, 100.0);
  // the muscles at 2 % of their maxima, no controller states moving
  const MusclesParams& mu = knee.config.muscles;
  EXPECT_NEAR(d.control.drive.quadriceps_force,
              0.02 * (mu.vm.max_force_N + mu.vl.max_force_N + mu.rf_vi.max_force_N), 1e-9);
  EXPECT_NEAR(d.control.drive.vm_share, mu.vm.max_force_N / (mu.vm.max_force_N + mu.vl.max_force_N),
              1e-12);
  EXPECT_NEAR(m.hamstrings_force, 0.02 * mu.hamstrings.max_force_N, 1e-9);
  EXPECT_EQ(d.control.integral_rate, 0.0);
  EXPECT_EQ(d.control.vm_share_rate, 0.0);
}

TEST(ExternalLoads, PassiveFlexionLoadsAreTheSupineLegsThroughTheKnee) {
  test::SeatedKnee knee(passiveConfig());
  const KneeModel& m = knee.model;
  EXPECT_EQ(m.upper_body_mass, 0.0);  // supine: no upper body on the hip
  KneeData& d = knee.calcMotions();
  d.control.flexion_servo_torque = 7.5;
  calcExternalLoads(m, knee.calibration(), d);
  const double g = units::kGravity;
  const Vec3 xF = d.femur.X_WB.R * Vec3::UnitX(), zF = d.femur.X_WB.R * Vec3::UnitZ();
  const Vec3 up(0, g, 0);
  const Vec3 shank = m.shank_foot_mass * g * xF;
  const Vec3 shankCom_W = d.tibia.X_WB * m.shank_com_T;
  const Vec3 femurCom_W = d.femur.X_WB * m.femur.com_B;
  const BodyWrench& onFemur = d.wrenchOf(BodyId::Femur);
  EXPECT_LT((onFemur.force_W - m.femur.mass * up - shank).norm(), 1e-9);
  const Vec3 torque = (femurCom_W - d.femur.X_WB.p).cross(m.femur.mass * up) +
                      (shankCom_W - d.femur.X_WB.p).cross(shank) + 7.5 * zF;
  EXPECT_LT((onFemur.torque_W - torque).norm(), 1e-9);
  // the shank's COM: de Leva's shank (44.59 % of its length from the knee) and foot (at the ankle)
  EXPECT_NEAR(m.shank_com_T.y(), (0.0433 * 0.4459 + 0.0137) / 0.057 * m.ankle_T.y(), 1e-12);
  const BodyWrench& onPatella = d.wrenchOf(BodyId::Patella);
  EXPECT_LT((onPatella.force_W - m.patella.mass * (up - g * xF)).norm(), 1e-12);
  // the servo is a couple between femur and tibia; nothing else acts on the tibia here
  EXPECT_LT((d.wrenchOf(BodyId::Tibia).torque_W + 7.5 * zF).norm(), 1e-12);
  EXPECT_EQ(d.wrenchOf(BodyId::Tibia).force_W, Vec3::Zero());
  EXPECT_EQ(d.hip_force_W, Vec3::Zero());
  // the femur's weight cancelled: gravity in the state derivative plus this load is the shank's
  EXPECT_LT((onFemur.force_W + m.femur.mass * Vec3(0, -g, 0) - shank).norm(), 1e-9);
}

}  // namespace
}  // namespace tkasim
