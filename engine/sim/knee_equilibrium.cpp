#include "engine/sim/knee_equilibrium.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "engine/common/units.hpp"
#include "engine/contact/contact_pair_jacobian.hpp"

namespace tkasim {
namespace {

Mat3 calcRotation(const Vec3& w) {
  const double angle = w.norm();
  if (angle == 0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// The left Jacobian of SO(3): exp([w + dw]x) = exp([J_l(w) dw]x) exp([w]x) to first order,
// J_l = I + (1 - cos t) / t^2 [w]x + (t - sin t) / t^3 [w]x^2, t = |w| (its series below 1e-4).
Mat3 calcLeftJacobian(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = skew(w);
  if (t < 1e-4) return Mat3::Identity() + 0.5 * W + W * W / 6.0;
  return Mat3::Identity() + (1 - std::cos(t)) / (t * t) * W +
         (t - std::sin(t)) / (t * t * t) * W * W;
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
    : model_(model),
      calibration_(calibration),
      data_(model),
      muscleData_(model),
      contactData_(model) {}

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

void KneeEquilibrium::setPose(const Eigen::VectorXd& x, KneeData& data) const {
  const Eigen::VectorXd y = calcState(x);
  calcBodyMotions(model_, t_, tibia_, y.data(), data);
  const MuscleDrive drive = calcDrive(x);
  KneeControl& control = data.control;
  control = KneeControl{};
  control.target = {flexion_, 0, 0};
  control.drive = drive;
  control.saturated = !model_.passive_flexion && drive.quadriceps_force >= model_.quad_max_force;
  if (model_.passive_flexion) control.flexion_servo_torque = x(driveIndex());
}

void KneeEquilibrium::calcResidualOf(const KneeData& data, Eigen::VectorXd& r) const {
  r.resize(size());
  r.segment<6>(0) = calcRestResidual(model_.femur, data.femur.X_WB, data.wrenchOf(BodyId::Femur));
  r.segment<6>(6) =
      calcRestResidual(model_.patella, data.patella.X_WB, data.wrenchOf(BodyId::Patella));
  if (model_.mobile_bearing) r(12) = calcInsertPivotTorque(model_, data) / kTorqueLength;
}

bool KneeEquilibrium::calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& r) {
  setPose(x, data_);
  calcKneeLoads(model_, calibration_, data_.control.drive, data_);
  calcResidualOf(data_, r);
  return r.allFinite();
}

bool KneeEquilibrium::calcResidualWithContact(const Eigen::VectorXd& x,
                                              const std::array<BodyWrench, kBodyCount>& contact,
                                              Eigen::VectorXd& r) {
  setPose(x, muscleData_);
  muscleData_.wrench = contact;
  calcLoadsAfterContact(model_, calibration_, muscleData_.control.drive, muscleData_);
  calcResidualOf(muscleData_, r);
  return r.allFinite();
}

bool KneeEquilibrium::calcDifferenceJacobian(const Eigen::VectorXd& x,
                                             const Eigen::VectorXd& residual,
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

bool KneeEquilibrium::calcJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd&,
                                   Eigen::MatrixXd& jacobian) {
  const int n = size();
  jacobian.resize(n, n);
  // The contact stage at x: its wrenches (held below) and the poses of the derivatives.
  KneeData& at = contactData_;
  setPose(x, at);
  calcContactForces(model_, at);
  const std::array<BodyWrench, kBodyCount> contact = at.wrench;

  // dX_b/dx per body: rows (dtheta, dp) of the body's origin in W (contact_pair_jacobian.hpp's
  // perturbation), columns the unknowns.
  using PoseJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  std::array<PoseJacobian, kBodyCount> dX;
  for (PoseJacobian& m : dX) m = PoseJacobian::Zero(6, n);
  PoseJacobian& femur = dX[static_cast<int>(BodyId::Femur)];
  PoseJacobian& patella = dX[static_cast<int>(BodyId::Patella)];
  const Mat3& R_WT = tibia_.X_WB.R;
  const Mat3& R_WF = at.femur.X_WB.R;
  // p_WF = p_WT + R_WT p_TF; R_TF = Ry(r) Rx(a) Rz(f): dR/da = [Ry(r) e_x] R, dR/dr = [e_y] R
  femur.block<3, 3>(3, 0) = R_WT;
  femur.block<3, 1>(0, 3) = R_WT * (rotY(x(4)) * Vec3::UnitX());
  femur.block<3, 1>(0, 4) = R_WT * Vec3::UnitY();
  // p_WP = p_WF + R_WF p_FP; R_WP = R_WF exp([w]x) R_FP,ref, d exp([w]x) = [J_l(w) dw]x exp([w]x)
  const Vec3 lever_W = R_WF * x.segment<3>(5);
  for (int j = 0; j < 5; ++j) {
    patella.block<3, 1>(0, j) = femur.block<3, 1>(0, j);
    patella.block<3, 1>(3, j) =
        femur.block<3, 1>(3, j) + Vec3(femur.block<3, 1>(0, j)).cross(lever_W);
  }
  patella.block<3, 3>(3, 5) = R_WF;
  patella.block<3, 3>(0, 8) = R_WF * calcLeftJacobian(x.segment<3>(8));
  if (model_.mobile_bearing) {  // the insert turns about the tibial y axis through the pivot
    const Vec3 axis_W = R_WT * Vec3::UnitY();
    PoseJacobian& insert = dX[static_cast<int>(BodyId::Insert)];
    insert.block<3, 1>(0, 11) = axis_W;
    insert.block<3, 1>(3, 11) = axis_W.cross(at.insert.X_WB.p - tibia_.X_WB * model_.pivot_T);
  }

  // The contact wrenches' derivatives per body, rows (torque, force).
  std::array<PoseJacobian, kBodyCount> dW;
  for (PoseJacobian& m : dW) m = PoseJacobian::Zero(6, n);
  for (const ContactPairModel& pair : model_.contact_pairs) {
    if (at.knee.flexion < pair.active_from_rad || at.knee.flexion > pair.active_to_rad) continue;
    const ContactPairJacobian Jp =
        calcContactPairJacobian(*pair.cloud, *pair.surface, pair.law, at.motionOf(pair.cloud_body),
                                at.motionOf(pair.surface_body), &pair.cloud_blocks);
    // the bodies are at rest: only the (dtheta, dp) columns of each body's perturbation
    const Eigen::Matrix<double, 12, Eigen::Dynamic> dPair =
        Jp.block<12, 6>(0, 0) * dX[static_cast<int>(pair.cloud_body)] +
        Jp.block<12, 6>(0, kBodyPerturbationSize) * dX[static_cast<int>(pair.surface_body)];
    dW[static_cast<int>(pair.cloud_body)] += dPair.topRows<6>();
    dW[static_cast<int>(pair.surface_body)] += dPair.bottomRows<6>();
  }

  // Everything but contact: forward differences of R with the contact wrenches held.
  Eigen::VectorXd r0, r1;
  if (!calcResidualWithContact(x, contact, r0)) return false;
  Eigen::VectorXd xi = x;
  for (int i = 0; i < n; ++i) {
    const double h = calcStepSize(i);
    xi(i) = x(i) + h;
    const bool ok = calcResidualWithContact(xi, contact, r1);
    xi(i) = x(i);
    if (!ok) return false;
    jacobian.col(i) = (r1 - r0) / h;
  }

  // Plus contact: R is affine in the wrenches at fixed poses (subtracting R of no wrench).
  const Eigen::Matrix<double, 6, 1> gravityFemur =
      calcRestResidual(model_.femur, at.femur.X_WB, BodyWrench{});
  const Eigen::Matrix<double, 6, 1> gravityPatella =
      calcRestResidual(model_.patella, at.patella.X_WB, BodyWrench{});
  at.wrench.fill(BodyWrench{});
  for (int i = 0; i < n; ++i) {
    auto derivativeOf = [&](BodyId b) {
      const PoseJacobian& m = dW[static_cast<int>(b)];
      return BodyWrench{m.block<3, 1>(0, i), m.block<3, 1>(3, i)};
    };
    jacobian.col(i).segment<6>(0) +=
        calcRestResidual(model_.femur, at.femur.X_WB, derivativeOf(BodyId::Femur)) - gravityFemur;
    jacobian.col(i).segment<6>(6) +=
        calcRestResidual(model_.patella, at.patella.X_WB, derivativeOf(BodyId::Patella)) -
        gravityPatella;
    if (model_.mobile_bearing) {
      at.wrenchOf(BodyId::Insert) = derivativeOf(BodyId::Insert);
      jacobian(12, i) += calcInsertPivotTorque(model_, at) / kTorqueLength;
    }
  }
  return jacobian.allFinite();
}

}  // namespace tkasim
