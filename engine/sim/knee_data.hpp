// KneeData: what one evaluation of the knee's equations computes, stage by stage
// (knee_stages.hpp), for the next stage, the outputs and the run checks. Per run (or per
// solver), never shared: the model stays const (engine/STYLE.md 1). Sized for its model once;
// an evaluation allocates nothing.
// KneeCalibration: what a run fixes at its initial pose (initial_pose.hpp) and every later
// evaluation reads: the ligaments' rest lengths and the hip spring's rest position.
#pragma once

#include <array>
#include <vector>

#include "engine/common/body_motion.hpp"
#include "engine/contact/contact_pair.hpp"
#include "engine/model/knee_model.hpp"
#include "engine/sim/activity.hpp"
#include "engine/sim/knee_state.hpp"

namespace tkasim {

struct KneeCalibration {
  std::vector<double> bundle_rest_length;  // L0 per bundle, in ligament order [m]
  double hip_rest_z = 0;                   // ML position the hip spring holds, ground z [m]
};

// What drives the muscles: the total quadriceps force [N] (the dynamic solver's controller
// output; an unknown of a static equilibrium) and the VM share of VM + VL [-].
struct MuscleDrive {
  double quadriceps_force = 0;
  double vm_share = 0.5;
};

// The dynamic solver's controllers (flexion_controller.hpp and the VM/VL share controller):
// the drive they set and the rates of their states y[28..31].
struct KneeControl {
  FlexionTarget target;
  MuscleDrive drive;
  bool saturated = false;  // the quadriceps force is at its cap
  double integral_rate = 0, filter_rate = 0, vm_share_rate = 0, seat_rate = 0;
  // passive_flexion: the flexion servo's torque on the femur about its ML axis (+ flexing; the
  // tibia takes the reaction) [N m].
  double flexion_servo_torque = 0;
};

struct KneeData {
  explicit KneeData(const KneeModel& model);

  double t = 0;  // [s]
  // Stage 1, body motions.
  BodyMotion tibia, insert, femur, patella;
  JointAngles knee;         // F relative to T
  double flexion_rate = 0;  // [rad/s]
  // The loads of every force stage on each body, about its origin, in W (index: BodyId).
  std::array<BodyWrench, kBodyCount> wrench;
  // Stage 2, contact: per KneeModel::contact_pairs (zeros for a pair inactive at this flexion).
  std::vector<ContactPairResult> contacts;
  // Stage 3, ligaments: per bundle, in ligament order.
  std::vector<double> bundle_force;   // [N]
  std::vector<double> bundle_strain;  // [-]
  // Stage 4, muscles.
  MuscleDrive drive;
  QuadricepsSplit quadriceps;  // the heads' forces [N]
  double hamstrings_force = 0;
  // Stage 5, external loads.
  Vec3 hip_force_W = Vec3::Zero();            // load on the femur at the hip (upper body + spring)
  Vec3 hip_torque_W = Vec3::Zero();           // hip extensors' torque on the femur [N m]
  Vec3 knee_force_on_tibia_W = Vec3::Zero();  // everything the knee applies to tibia + insert
  Vec3 ground_reaction_W = Vec3::Zero();      // from the ankle reaction, quasi-static shank
  // The dynamic solver's controllers (KneeSystem).
  KneeControl control;
  double contact_seconds = 0;  // wall time of stage 2, when the caller timed it

  const BodyMotion& motionOf(BodyId body) const;
  BodyWrench& wrenchOf(BodyId body) { return wrench[static_cast<int>(body)]; }
  const BodyWrench& wrenchOf(BodyId body) const { return wrench[static_cast<int>(body)]; }
};

}  // namespace tkasim
