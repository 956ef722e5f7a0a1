// Stage 4 of knee_stages.hpp: quadriceps heads and hamstrings (constant, or Hill heads).
#include "engine/sim/knee_stages.hpp"

namespace tkasim {

void calcMuscleForces(const KneeModel& m, const MuscleDrive& drive, KneeData& data) {
  const BodyMotion &femur = data.femur, &patella = data.patella, &tibia = data.tibia;
  BodyWrench& onFemur = data.wrenchOf(BodyId::Femur);
  BodyWrench& onPatella = data.wrenchOf(BodyId::Patella);
  data.drive = drive;
  data.quadriceps = splitQuadricepsForce(drive.quadriceps_force, drive.vm_share, m.rf_vi_share);
  const double wrapWeight =
      calcQuadricepsWrapWeight(data.knee.flexion, m.quad_wrap_onset, m.quad_wrap_blend);
  const Vec3 wrapCentre_W = femur.X_WB * m.quad_wrap_centre_F;
  const Vec3 wrapAxis_W = femur.X_WB.R * Vec3::UnitZ();
  auto pullQuad = [&](const MuscleLine& line, double force) {
    if (force <= 0) return;
    const Vec3 I = patella.X_WB * line.insertion_B, O = femur.X_WB * line.origin_F;
    const Vec3 dir =
        calcQuadricepsDirection(O, I, wrapCentre_W, wrapAxis_W, m.quad_wrap_radius, wrapWeight);
    onPatella.addForceAt(force * dir, I, patella.X_WB.p);
    onFemur.addForceAt(-force * dir, I, femur.X_WB.p);
  };
  pullQuad(m.vm, data.quadriceps.vm);
  pullQuad(m.vl, data.quadriceps.vl);
  pullQuad(m.rf_vi, data.quadriceps.rf_vi);
  data.hamstrings_force = m.hamstrings_force;
  if (m.hamstrings_force > 0) {
    const Vec3 O = femur.X_WB * m.hamstrings.origin_F, I = tibia.X_WB * m.hamstrings.insertion_B;
    const Vec3 dir = calcHamstringsDirection(O, I);
    onFemur.addForceAt(m.hamstrings_force * dir, O, femur.X_WB.p);
    data.wrenchOf(BodyId::Tibia).addForceAt(-m.hamstrings_force * dir, I, tibia.X_WB.p);
  }
  // Hill heads: a pelvic origin follows the femoral head with the ground's axes (the squat's
  // upright pelvis, which passes the pull to the femur at the hip centre; its moment goes to
  // the prescribed pelvis, as the hip extensors'), or in a passive flexion is rigid with the
  // femur (the locked hip of OpenSim-JAM's supine leg).
  const Vec3 hip_W = femur.X_WB * m.hip_F;
  for (const KneeModel::HillHead& head : m.hill_heads) {
    const bool pelvic = head.origin_on_pelvis && !m.passive_flexion;
    const Vec3 O = pelvic ? Vec3(hip_W + (head.line.origin_F - m.hip_F))
                          : Vec3(femur.X_WB * head.line.origin_F);
    const Vec3 I = tibia.X_WB * head.line.insertion_B;
    const double force =
        head.muscle.calcState((I - O).norm() + head.path_beyond_insertion, m.hill_activation).force;
    data.hamstrings_force += force;
    if (!(force > 0)) continue;
    const Vec3 dir = calcHamstringsDirection(O, I);
    onFemur.addForceAt(force * dir, pelvic ? hip_W : O, femur.X_WB.p);
    data.wrenchOf(BodyId::Tibia).addForceAt(-force * dir, I, tibia.X_WB.p);
  }
}

}  // namespace tkasim
