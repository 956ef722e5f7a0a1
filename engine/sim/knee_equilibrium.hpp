// The knee's static equilibrium at one flexion (engine/MODEL.md sections 2-5; issue 13): the
// quasi-static solver's EquilibriumSystem (engine/statics/equilibrium_system.hpp), driving the
// stages of knee_stages.hpp at a pose with every velocity zero:
//   calcBodyMotions (the tibia at rest where the activity puts it at this flexion)
//   -> calcKneeLoads (contact, ligaments, muscles with the quadriceps force an unknown, hip)
//   -> residuals: each free body at rest, F + m g = 0 and tau_cm = 0 (Newton-Euler with zero
//      velocities and accelerations, rigid_body.hpp), the insert's pivot torque a . tau = 0.
// Unknowns x (SI; the flexion f is given, not solved for):
//   [0..2]  p_TF, femur origin in the tibia frame [m]
//   [3, 4]  adduction a and axial rotation r of F in T [rad], joint coordinates (Grood & Suntay):
//           R_TF = Ry(r) Rx(a) Rz(f)
//   [5..7]  p_FP, patella origin in the femur frame [m]
//   [8..10] rotation vector w of the patella: R_FP = exp([w]x) R_FP,ref [rad]
//   [11]    insert rotation about the pivot axis [rad] (mobile bearing only)
//   last    the flexion drive d, balancing the flexion moment: the quadriceps force F_q >= 1 N
//           (the dynamic solver's flexion controller's job; the VM share of VM + VL is given,
//           setVmShare), or in a passive flexion (engine/MODEL.md section 7b) the flexion servo's
//           torque tau_s [N m] on the femur about its ML axis, the muscles at their passive force
// Residuals R (all in N, so that max |R_i| is one measure), L = 50 mm:
//   femur:   F + m_F g (3), tau_cm / L (3);   patella: the same (6);   insert: a . tau_pivot / L
// Friction: off. Every body is at rest, so the regularised Coulomb friction of the contact law
// (F_t ~ v_t / sqrt(v_t^2 + v_reg^2), contact_law.hpp), the Hunt-Crossley damping and the hip
// damper give zero: the equilibrium is the frictionless one.
#pragma once

#include <Eigen/Core>

#include "engine/sim/knee_stages.hpp"
#include "engine/statics/equilibrium_system.hpp"

namespace tkasim {

class KneeEquilibrium : public EquilibriumSystem {
 public:
  static constexpr double kTorqueLength = 0.05;  // L [m]

  KneeEquilibrium(const KneeModel& model, const KneeCalibration& calibration);

  // The pose to solve: time t [s], flexion [rad] and the tibia there (its velocities are
  // ignored: every body is at rest).
  void setFlexion(double t, double flexion, const BodyMotion& tibia);
  void setVmShare(double vm_share) { vm_share_ = vm_share; }

  int size() const override;
  bool calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& residual) override;
  double calcStepSize(int i) const override;
  double calcStepLimit(int i) const override;
  // The quadriceps force stays at or above 1 N: a slack muscle applies nothing (muscle.hpp),
  // and the residual would not depend on it (the servo torque has no bound).
  double calcLowerBound(int i) const override;
  // By stages (as knee_jacobian.hpp for the dynamic run): the contact wrenches' derivative
  // analytic, calcContactPairJacobian per active pair (contact_pair_jacobian.hpp) on the bodies'
  // pose derivatives dX_b/dx (analytic: femur from (p_TF, a, r), patella from the femur's and
  // (p_FP, w) through the left Jacobian of exp, the insert's turn about the pivot axis), mapped
  // linearly into R at x's poses; everything else (ligaments, muscles with the drive, hip and
  // gravity, the COM lever arms of R) by forward differences of R with the contact wrenches held
  // at their values at x (steps calcStepSize(i)): J = dR/dx|_W + dR/dW dW/dx. No full evaluation
  // of the stages; the contact's part is exact off the points entering or leaving contact.
  bool calcJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                    Eigen::MatrixXd& jacobian) override;
  // Its finite-difference counterpart (the previous Jacobian, for the tests and the benchmark's
  // comparison): forward differences of R, the drive's column from the muscle stage alone.
  bool calcDifferenceJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                              Eigen::MatrixXd& jacobian);
  long calcJacobianResidualEvaluations() const override { return 0; }

  // The unknowns of the state y (knee_state.hpp) with the flexion drive d, at the current
  // flexion (R_FP,ref becomes the patella's orientation in F, w = 0).
  Eigen::VectorXd calcUnknowns(const Eigen::VectorXd& y, double drive);
  // The flexion drive of an evaluation's controls (the quadriceps force, or the servo torque).
  double calcDriveOf(const KneeControl& control) const;
  // The flexion drive of a seated initial pose: its quadriceps force, or no servo torque.
  double calcSeatedDrive(const Eigen::VectorXd& y) const;
  // Makes the patella's current rotation its reference (w = 0 in x), keeping the pose.
  void rebase(Eigen::VectorXd& x);
  const Mat3& getPatellaReference() const { return R_FP_ref_; }
  void setPatellaReference(const Mat3& R_FP_ref) { R_FP_ref_ = R_FP_ref; }
  // The state y (bodies at rest) and the muscle drive of x.
  Eigen::VectorXd calcState(const Eigen::VectorXd& x) const;
  // The dynamic solver's start state at x (issue 16): calcState(x) with the flexion
  // controller's integral term F_I = the quadriceps force of x (the controller's output at rest
  // on its target, flexion_controller.hpp), its filtered speed 0, and the seated ML position of
  // the patellar dome centre in F where x puts it (so that the VM/VL share starts without drift).
  Eigen::VectorXd calcDynamicState(const Eigen::VectorXd& x) const;
  MuscleDrive calcDrive(const Eigen::VectorXd& x) const;
  int driveIndex() const { return model_.mobile_bearing ? 12 : 11; }
  // data() holds the last evaluation (for the outputs).
  const KneeData& data() const { return data_; }

 private:
  // Stage 1 at x with the drive's controls into data (wrenches cleared).
  void setPose(const Eigen::VectorXd& x, KneeData& data) const;
  // R of data's wrenches at its poses.
  void calcResidualOf(const KneeData& data, Eigen::VectorXd& r) const;
  // R at x with the contact wrenches held at `contact` (stages 3-5 only).
  bool calcResidualWithContact(const Eigen::VectorXd& x,
                               const std::array<BodyWrench, kBodyCount>& contact,
                               Eigen::VectorXd& r);

  const KneeModel& model_;
  const KneeCalibration& calibration_;
  KneeData data_;
  KneeData muscleData_;   // scratch: the Jacobian's reduced evaluations
  KneeData contactData_;  // scratch: the Jacobian's contact stage at x
  double t_ = 0, flexion_ = 0;
  BodyMotion tibia_;
  Mat3 R_FP_ref_ = Mat3::Identity();
  double vm_share_ = 0.5;
};

}  // namespace tkasim
