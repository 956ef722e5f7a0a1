// Stage 5 of knee_stages.hpp: the hip spring, the hip extensors, the hip and ground loads.
#include "engine/common/units.hpp"
#include "engine/sim/knee_stages.hpp"

namespace tkasim {

Vec3 calcHipExtensorTorque_W(const KneeModel& m, const Vec3& hip_W) {
  if (!m.upper_body_over_foot) return Vec3::Zero();
  return Vec3(0, 0, -m.upper_body_mass * units::kGravity * (m.com_ahead_of_ankle - hip_W.x()));
}

namespace {

// passive_flexion (engine/MODEL.md section 7b): a supine leg, as OpenSim-JAM's passive flexion
// (femur fixed in ground with its anterior axis up, gravity g = -g x_F, the tibia flexed by a
// prescribed knee_flex). Here the tibia is held and the femur free, so the loads are those
// that give each body the same load through the knee: the femur's own weight is cancelled (the
// hip holds the thigh), the shank's weight reaches the femur through the knee as
// +m_s g x_F at the shank's COM (a point of T), the patella's weight acts along -x_F, and the
// flexion servo's torque acts about the femur's ML axis (on the tibia opposite).
void calcSupineLoads(const KneeModel& m, KneeData& data) {
  const BodyMotion &femur = data.femur, &patella = data.patella;
  const Vec3 xF_W = femur.X_WB.R * Vec3::UnitX(), zF_W = femur.X_WB.R * Vec3::UnitZ();
  const Vec3 up_W(0, units::kGravity, 0);
  BodyWrench& onFemur = data.wrenchOf(BodyId::Femur);
  onFemur.addForceAt(m.femur.mass * up_W, femur.X_WB * m.femur.com_B, femur.X_WB.p);
  const Vec3 shankLoad_W = m.shank_foot_mass * units::kGravity * xF_W;
  onFemur.addForceAt(shankLoad_W, data.tibia.X_WB * m.shank_com_T, femur.X_WB.p);
  const Vec3 patellaCom_W = patella.X_WB * m.patella.com_B;
  data.wrenchOf(BodyId::Patella)
      .addForceAt(m.patella.mass * (up_W - units::kGravity * xF_W), patellaCom_W, patella.X_WB.p);
  const double servo = data.control.flexion_servo_torque;
  onFemur.torque_W += servo * zF_W;
  data.wrenchOf(BodyId::Tibia).torque_W -= servo * zF_W;
  data.hip_force_W = Vec3::Zero();
  data.hip_torque_W = Vec3::Zero();
  data.knee_force_on_tibia_W =
      data.wrenchOf(BodyId::Tibia).force_W + data.wrenchOf(BodyId::Insert).force_W;
  // The tibia's holder carries the knee's load on it and the shank's supine weight.
  data.ground_reaction_W = -data.knee_force_on_tibia_W + shankLoad_W;
}

}  // namespace

void calcExternalLoads(const KneeModel& m, const KneeCalibration& calibration, KneeData& data) {
  if (m.passive_flexion) {
    calcSupineLoads(m, data);
    return;
  }
  const BodyMotion& femur = data.femur;
  const Vec3 hip_W = femur.X_WB * m.hip_F;
  const Vec3 hipVel = femur.calcPointVelocity(hip_W);
  const Vec3 hipSpring(
      0, 0,
      -m.hip_ml_stiffness * (hip_W.z() - calibration.hip_rest_z) - m.hip_ml_damping * hipVel.z());
  data.wrenchOf(BodyId::Femur).addForceAt(hipSpring, hip_W, femur.X_WB.p);
  data.hip_torque_W = calcHipExtensorTorque_W(m, hip_W);
  data.wrenchOf(BodyId::Femur).torque_W += data.hip_torque_W;
  data.hip_force_W = hipSpring + Vec3(0, -m.upper_body_mass * units::kGravity, 0);
  data.knee_force_on_tibia_W =
      data.wrenchOf(BodyId::Tibia).force_W + data.wrenchOf(BodyId::Insert).force_W;
  data.ground_reaction_W =
      -data.knee_force_on_tibia_W + Vec3(0, m.shank_foot_mass * units::kGravity, 0);
}

}  // namespace tkasim
