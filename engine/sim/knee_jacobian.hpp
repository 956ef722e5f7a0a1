// The Jacobian J = df/dy of the knee's right-hand side (KneeSystem, knee_system.hpp) for the
// implicit integrator, assembled by stages (knee_stages.hpp) instead of one difference quotient
// of the whole right-hand side per column:
//   - contact (the costly stage): analytic, calcContactPairJacobian per active pair
//     (contact_pair_jacobian.hpp) on the bodies' motion derivatives, through Newton-Euler as
//     the linear map from wrenches to accelerations (calcStateDerivative's, evaluated on the
//     wrench derivative minus its value at zero wrench: exact, the map being affine);
//   - everything else (body motions, controllers, ligaments, muscles, external loads,
//     Newton-Euler with the contact wrench held at its value at y, the insert's and tibia's
//     rotations): forward differences of that reduced right-hand side, column by column
//     (steps 1e-8 max(|y_j|, s_j), s_j a typical size of state j), skipping the states a model
//     does not move (a fixed insert, a prescribed tibia);
//   - the kinematic rows, x' = v and q' = 1/2 (0, w) (x) q - k_n (|q|^2 - 1) q
//     (rigid_body.hpp), analytic.
// Motion derivatives: femur and patella analytically from their 13 states (origin = COM - R c,
// v_o = v_cm - w x R c, dtheta = 2 vec(dq (x) q*) / |q|); the insert's and tibia's rotation
// states by central differences of calcInsertMotion / calcTibiaMotion.
// Not differentiated: a contact pair switching on or off at its flexion range (J is the
// derivative on the side of y).
#pragma once

#include <Eigen/Core>

#include "engine/sim/activity.hpp"
#include "engine/sim/knee_stages.hpp"

namespace tkasim {

using KneeJacobianMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;

class KneeJacobian {
 public:
  KneeJacobian(const KneeModel& model, const Activity& activity);

  // J at (t, y) with the run's calibration, into J (column-major kStateSize^2). Returns false
  // when an evaluation is not finite.
  bool calc(double t, const double* y, const KneeCalibration& calibration, KneeJacobianMatrix& J);

 private:
  // The right-hand side with the contact wrenches fixed to contact_wrench_.
  bool calcReducedDerivative(double t, const BodyMotion& tibia, const double* y,
                             const KneeCalibration& calibration, double* ydot);

  const KneeModel& model_;
  const Activity& activity_;
  KneeData data_;  // scratch of the evaluations
  KneeData at_y_;  // the contact stage at y
  std::array<BodyWrench, kBodyCount> contact_wrench_;
};

}  // namespace tkasim
