// Activities (engine/MODEL.md section 7): the desired flexion theta_d(t) with its speed and
// acceleration, and the prescribed tibia motion. Time t runs from -settle_s (a hold at the start
// flexion) through 0 (the activity starts) to duration_s.
// Each move between two flexion angles over a time T uses the smooth step
//   theta = theta0 + (theta1 - theta0) s(tau),  s = tau - sin(2 pi tau) / (2 pi),  tau = t / T,
// whose speed is zero at both ends. Loops: a settling loop to loop_flexion_deg and back, then
// `loops` full bends to end_flexion_deg and back, each segment taking an equal share of time in
// proportion to its angle.
// Tibia (rotation about the ankle centre at the ground origin): forward lean about the ankle
// axis (z), then the subtalar rotation about x and the axial rotation about the tibial axis y:
// R_WT = Rz(-lean) Rx(subtalar) Ry(axial), p_WT = -R_WT p_TA. With the foot flat the lean is the
// ankle's dorsiflexion: lean = sat(shank_lean_ratio * theta_d), where sat is the identity up to
// max - w, the constant max beyond max + w, and x - (x - max + w)^2 / (4 w) between (C1;
// max = ankle_dorsiflexion_max_deg, w = 5 deg). Axial rotation (+ internal) =
// tibial_rotation_deg + tibial_rotation_per_dorsiflexion * lean: with the foot fixed, dorsiflexion
// about the oblique ankle axes turns the tibia internally (engine/MODEL.md section 7).
// A passive flexion (engine/MODEL.md section 7b) holds the tibia (no lean, constant subtalar and
// axial rotations) and flexes the femur by the flexion servo along the same smooth step.
// The squat's balance (upper_body_over_foot, com_ahead_of_ankle_mm) is a load on the femur:
// KneeModel's upper_body_over_foot, applied by stage 5 (knee_stages.hpp).
#pragma once

#include <utility>
#include <vector>

#include "engine/common/body_motion.hpp"
#include "engine/model/model_params.hpp"

namespace tkasim {

struct FlexionTarget {
  double angle = 0, speed = 0, acceleration = 0;  // [rad], [rad/s], [rad/s^2]
};

class Activity {
 public:
  // One move of the flexion path: from `from` to `to` over [t0, t1].
  struct Segment {
    double t0, t1, from, to;  // [s], [rad]
  };

  Activity(const ActivityParams& params, const Vec3& ankle_T);
  FlexionTarget calcTarget(double t) const;
  BodyMotion calcTibiaMotion(double t) const;
  // Shank lean (ankle dorsiflexion) [rad] and d(lean)/d(theta_d) at a desired flexion.
  std::pair<double, double> calcLean(double desired_flexion) const;
  // The tibia's internal rotation coupled to the lean at a desired flexion [rad].
  double calcCoupledRotation(double desired_flexion) const {
    return axialPerLean_ * calcLean(desired_flexion).first;
  }
  double startTime() const { return -settle_; }
  double endTime() const { return end_; }
  const std::vector<Segment>& getSegments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
  double settle_ = 0, end_ = 0, start_ = 0, leanRatio_ = 0, leanMax_ = 0, subtalar_ = 0, axial_ = 0,
         axialPerLean_ = 0;
  Vec3 ankle_T_;
};

}  // namespace tkasim
