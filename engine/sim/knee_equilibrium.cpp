#include "engine/sim/knee_equilibrium.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "engine/common/units.hpp"

namespace tkasim {
namespace {

Mat3 calcRotation(const Vec3& w) {
  const double angle = w.norm();
  if (angle == 0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// F + m g and tau_cm / L of a body at rest under `wrench` (about its origin, in W).
Eigen::Matrix<double, 6, 1> calcRestResidual(const RigidBodyInertia& body, const Pose& X_WB,
                                             const BodyWrench& wrench) {
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = wrench.force_W + body.mass * Vec3(0, -units::kGravity, 0);
  const Vec3 com_W = X_WB.R * body.com_B;  // from the origin
  r.tail<3>() = (wrench.torque_W - com_W.cross(wrench.force_W)) / KneeEquilibrium::kTorqueLength;
  return r;
}

}  // namespace

KneeEquilibrium::KneeEquilibrium(const KneeModel& model, const KneeCalibration& calibration)
    : model_(model), calibration_(calibration), data_(model), muscleData_(model) {}

void KneeEquilibrium::setFlexion(double t, double flexion, const BodyMotion& tibia) {
  t_ = t;
  flexion_ = flexion;
  tibia_ = tibia;
  tibia_.v_WBo = tibia_.w_WB = Vec3::Zero();
}

int KneeEquilibrium::size() const {
  return driveIndex() + 1;
}

double KneeEquilibrium::calcStepSize(int i) const {
  if (i == driveIndex()) return model_.passive_flexion ? 1e-4 : 1e-2;  // N m, N
  if (i < 3 || (i >= 5 && i < 8)) return 1e-7;                         // m
  return 1e-6;                                                         // rad
}

double KneeEquilibrium::calcStepLimit(int i) const {
  if (i == driveIndex()) return model_.passive_flexion ? 5 : 500;  // N m, N
  if (i < 3 || (i >= 5 && i < 8)) return 1e-3;                     // m
  return 0.02;                                                     // rad
}

double KneeEquilibrium::calcLowerBound(int i) const {
  return i == driveIndex() && !model_.passive_flexion ? 1.0 : -INFINITY;
}

Eigen::VectorXd KneeEquilibrium::calcState(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(kStateSize);
  // The knee's joint coordinates (Grood & Suntay, knee_state.hpp): R_TF = Ry(axial) Rx(add)
  // Rz(flex).
  const Pose X_TF{rotY(x(4)) * rotX(x(3)) * rotZ(flexion_), x.segment<3>(0)};
  const Pose X_WF = tibia_.X_WB * X_TF;
  const Pose X_FP{calcRotation(x.segment<3>(8)) * R_FP_ref_, x.segment<3>(5)};
  setRigidBodyAtRest(y.data() + kFemurState, X_WF, model_.femur);
  setRigidBodyAtRest(y.data() + kPatellaState, X_WF * X_FP, model_.patella);
  if (model_.mobile_bearing) y(kInsertState) = x(11);
  const MuscleDrive drive = calcDrive(x);
  y(kControlState) = drive.quadriceps_force;
  y(kControlState + 2) = drive.vm_share;
  return y;
}

Eigen::VectorXd KneeEquilibrium::calcDynamicState(const Eigen::VectorXd& x) const {
  Eigen::VectorXd y = calcState(x);
  const Pose X_WF = calcFemurMotion(model_, y.data()).X_WB;
  const Pose X_WP = calcPatellaMotion(model_, y.data()).X_WB;
  y(kControlState + 1) = 0;
  y(kControlState + 3) = (X_WF.inverse() * (X_WP * model_.dome_centre_P)).z();
  return y;
}

MuscleDrive KneeEquilibrium::calcDrive(const Eigen::VectorXd& x) const {
  if (model_.passive_flexion) return {model_.passive_quadriceps_force, model_.passive_vm_share};
  return {x(driveIndex()), vm_share_};
}

double KneeEquilibrium::calcDriveOf(const KneeControl& control) const {
  return model_.passive_flexion ? control.flexion_servo_torque : control.drive.quadriceps_force;
}

double KneeEquilibrium::calcSeatedDrive(const Eigen::VectorXd& y) const {
  return model_.passive_flexion ? 0.0 : y(kControlState);
}

Eigen::VectorXd KneeEquilibrium::calcUnknowns(const Eigen::VectorXd& y, double drive) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  const Pose X_WF = calcFemurMotion(model_, y.data()).X_WB;
  const Pose X_TF = tibia_.X_WB.inverse() * X_WF;
  const JointAngles angles = decomposeJCS(X_TF.R);
  x.segment<3>(0) = X_TF.p;
  x(3) = angles.adduction;
  x(4) = angles.axial;
  const Pose X_FP = X_WF.inverse() * calcPatellaMotion(model_, y.data()).X_WB;
  x.segment<3>(5) = X_FP.p;
  R_FP_ref_ = X_FP.R;
  if (model_.mobile_bearing) x(11) = y(kInsertState);
  x(driveIndex()) = drive;
  return x;
}

void KneeEquilibrium::rebase(Eigen::VectorXd& x) {
  R_FP_ref_ = calcRotation(x.segment<3>(8)) * R_FP_ref_;
  x.segment<3>(8).setZero();
}

bool KneeEquilibrium::calcJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                                   Eigen::MatrixXd& jacobian) {
  const int n = size(), q = driveIndex();
  jacobian.resize(n, n);
  for (int i = 0; i < n; ++i)
    if ((i != q || model_.passive_flexion) &&
        !calcFiniteDifferenceColumn(*this, x, residual, i, jacobian))
      return false;
  if (model_.passive_flexion) return jacobian.allFinite();  // the servo's column is differenced
  // the muscle stage's part of R at F_q + h and at F_q (the hamstrings' constant force cancels)
  const double h = calcStepSize(q);
  const Eigen::VectorXd y = calcState(x);
  Eigen::Matrix<double, 12, 1> part[2];
  for (int k = 0; k < 2; ++k) {
    calcBodyMotions(model_, t_, tibia_, y.data(), muscleData_);  // clears the wrenches
    calcMuscleForces(model_, {x(q) + k * h, vm_share_}, muscleData_);
    part[k].head<6>() =
        calcRestResidual(model_.femur, muscleData_.femur.X_WB, muscleData_.wrenchOf(BodyId::Femur));
    part[k].tail<6>() = calcRestResidual(model_.patella, muscleData_.patella.X_WB,
                                         muscleData_.wrenchOf(BodyId::Patella));
  }
  jacobian.col(q).setZero();  // the insert's pivot torque (mobile bearing) does not see muscles
  jacobian.col(q).head<12>() = (part[1] - part[0]) / h;
  return jacobian.allFinite();
}

bool KneeEquilibrium::calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& r) {
  const Eigen::VectorXd y = calcState(x);
  calcBodyMotions(model_, t_, tibia_, y.data(), data_);
  const MuscleDrive drive = calcDrive(x);
  KneeControl& control = data_.control;
  control = KneeControl{};
  control.target = {flexion_, 0, 0};
  control.drive = drive;
  control.saturated = !model_.passive_flexion && drive.quadriceps_force >= model_.quad_max_force;
  if (model_.passive_flexion) control.flexion_servo_torque = x(driveIndex());
  calcKneeLoads(model_, calibration_, drive, data_);
  r.resize(size());
  r.segment<6>(0) = calcRestResidual(model_.femur, data_.femur.X_WB, data_.wrenchOf(BodyId::Femur));
  r.segment<6>(6) =
      calcRestResidual(model_.patella, data_.patella.X_WB, data_.wrenchOf(BodyId::Patella));
  if (model_.mobile_bearing) r(12) = calcInsertPivotTorque(model_, data_) / kTorqueLength;
  return r.allFinite();
}

}  // namespace tkasim
