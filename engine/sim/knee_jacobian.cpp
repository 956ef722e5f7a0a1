#include "engine/sim/knee_jacobian.hpp"

#include <cmath>

#include "engine/contact/contact_pair_jacobian.hpp"

namespace tkasim {
namespace {
using MotionJacobian = Eigen::Matrix<double, kBodyPerturbationSize, kStateSize>;  // dx / dy
using Vec12 = Eigen::Matrix<double, kBodyPerturbationSize, 1>;

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Typical size s_j of each state, for the difference steps 1e-8 max(|y_j|, s_j).
double typicalSize(int j) {
  if (j < kInsertState) {
    const int k = j % kRigidBodyStateSize;
    if (k < 3) return 0.1;   // COM position [m]
    if (k < 7) return 1.0;   // quaternion
    if (k < 10) return 0.1;  // COM velocity [m/s]
    return 1.0;              // angular velocity [rad/s]
  }
  if (j == kControlState) return 100.0;     // force integral [N]
  if (j == kControlState + 3) return 0.01;  // seated ML position [m]
  return 1.0;                               // angles [rad], rates [rad/s], shares [-]
}

// d(dtheta, dp_o, dw, dv_o) / d(13 states) of a free body (rigid_body.hpp's motion).
void setRigidBodyMotionJacobian(const double* y, const RigidBodyInertia& body,
                                const BodyMotion& motion, int first_state, MotionJacobian& M) {
  const double qw = y[3];
  const Vec3 qv(y[4], y[5], y[6]);
  const double qn = std::sqrt(qw * qw + qv.squaredNorm());
  const double w = qw / qn;
  const Vec3 v = qv / qn;
  // dtheta = 2 vec(dq^ (x) q^*) = 2 (-v ds + (w I + [v]x) dv) for dq^ = (ds, dv), and
  // dq^ = (I - q^ q^T) dq / |q|, whose q^-component the map annihilates.
  Eigen::Matrix<double, 3, 4> Q;
  Q.col(0) = -2.0 * v;
  Q.rightCols<3>() = 2.0 * (w * Mat3::Identity() + skew(v));
  Q /= qn;
  const Vec3 com_W = motion.X_WB.R * body.com_B;
  const Mat3 Sc = skew(com_W);
  const int c = first_state;
  M.block<3, 4>(0, c + 3) = Q;            // dtheta
  M.block<3, 3>(3, c + 0).setIdentity();  // dp_o = dp_cm + [c]x dtheta
  M.block<3, 4>(3, c + 3) = Sc * Q;
  M.block<3, 3>(6, c + 10).setIdentity();  // dw
  M.block<3, 3>(9, c + 7).setIdentity();   // dv_o = dv_cm + [c]x dw
  M.block<3, 3>(9, c + 10) = Sc;           //   + [w]x [c]x dtheta
  M.block<3, 4>(9, c + 3) = skew(motion.w_WB) * Sc * Q;
}

// (m+ - m-) / (2 h) as a perturbation x (contact_pair_jacobian.hpp).
Vec12 differenceOf(const BodyMotion& plus, const BodyMotion& minus, double h) {
  const Mat3 A = (plus.X_WB.R - minus.X_WB.R) * (0.5 * (plus.X_WB.R + minus.X_WB.R)).transpose();
  const Mat3 W = 0.5 * (A - A.transpose()) / (2 * h);
  Vec12 x;
  x << W(2, 1), W(0, 2), W(1, 0), (plus.X_WB.p - minus.X_WB.p) / (2 * h),
      (plus.w_WB - minus.w_WB) / (2 * h), (plus.v_WBo - minus.v_WBo) / (2 * h);
  return x;
}

// The kinematic rows of a free body (rigid_body.hpp): p' = v, q' = 1/2 (0, w) (x) q - k (|q|^2
// - 1) q with k = 10 /s.
void setKinematicRows(const double* y, int c, KneeJacobianMatrix& J) {
  constexpr double kNormPull = 10.0;  // rigid_body.cpp's [1/s]
  J.block<7, kStateSize>(c, 0).setZero();
  J.block<3, 3>(c, c + 7).setIdentity();
  const double qw = y[c + 3];
  const Vec3 qv(y[c + 4], y[c + 5], y[c + 6]);
  const Vec3 w(y[c + 10], y[c + 11], y[c + 12]);
  const Eigen::Vector4d q(qw, qv.x(), qv.y(), qv.z());
  // (0, w) (x) q = (-w . qv, qw w + w x qv)
  Eigen::Matrix4d dq = Eigen::Matrix4d::Zero();
  dq.block<1, 3>(0, 1) = -w.transpose();
  dq.block<3, 1>(1, 0) = w;
  dq.block<3, 3>(1, 1) = skew(w);
  Eigen::Matrix<double, 4, 3> dw;
  dw.row(0) = -qv.transpose();
  dw.bottomRows<3>() = qw * Mat3::Identity() - skew(qv);
  const double normError = q.squaredNorm() - 1.0;
  J.block<4, 4>(c + 3, c + 3) =
      0.5 * dq - kNormPull * (normError * Eigen::Matrix4d::Identity() + 2.0 * q * q.transpose());
  J.block<4, 3>(c + 3, c + 10) = 0.5 * dw;
}
}  // namespace

KneeJacobian::KneeJacobian(const KneeModel& model, const Activity& activity)
    : model_(model), activity_(activity), data_(model), at_y_(model) {}

bool KneeJacobian::calcReducedDerivative(double t, const BodyMotion& tibia, const double* y,
                                         const KneeCalibration& calibration, double* ydot) {
  calcBodyMotions(model_, t, tibia, y, data_);
  calcControl(model_, t, activity_.calcTarget(t), y, data_);
  data_.wrench = contact_wrench_;
  calcLoadsAfterContact(model_, calibration, data_.control.drive, data_);
  return calcStateDerivative(model_, y, data_, ydot);
}

bool KneeJacobian::calc(double t, const double* y, const KneeCalibration& calibration,
                        KneeJacobianMatrix& J) {
  const BodyMotion prescribed = activity_.calcTibiaMotion(t);
  // The contact stage at y: its wrenches (held in the reduced right-hand side) and derivatives.
  calcBodyMotions(model_, t, prescribed, y, data_);
  calcContactForces(model_, data_);
  contact_wrench_ = data_.wrench;
  at_y_ = data_;  // the motions at y, for the motion and wrench derivatives
  const KneeData& atY = at_y_;

  std::array<MotionJacobian, kBodyCount> motion;  // per BodyId: d(x) / dy
  for (MotionJacobian& m : motion) m.setZero();
  auto motionOf = [&](BodyId b) -> MotionJacobian& { return motion[static_cast<int>(b)]; };
  setRigidBodyMotionJacobian(y + kFemurState, model_.femur, atY.femur, kFemurState,
                             motionOf(BodyId::Femur));
  setRigidBodyMotionJacobian(y + kPatellaState, model_.patella, atY.patella, kPatellaState,
                             motionOf(BodyId::Patella));
  double yp[kStateSize];
  std::copy(y, y + kStateSize, yp);
  const auto centralMotion = [&](int j) {  // the insert's and tibia's rotation states
    const double h = 1e-6 * std::max(std::abs(y[j]), 1.0);
    yp[j] = y[j] + h;
    const BodyMotion tibiaPlus = calcTibiaMotion(model_, prescribed, yp);
    const BodyMotion insertPlus = calcInsertMotion(model_, tibiaPlus, yp);
    yp[j] = y[j] - h;
    const BodyMotion tibiaMinus = calcTibiaMotion(model_, prescribed, yp);
    const BodyMotion insertMinus = calcInsertMotion(model_, tibiaMinus, yp);
    yp[j] = y[j];
    motionOf(BodyId::Tibia).col(j) = differenceOf(tibiaPlus, tibiaMinus, h);
    motionOf(BodyId::Insert).col(j) = differenceOf(insertPlus, insertMinus, h);
  };
  if (model_.mobile_bearing) {
    centralMotion(kInsertState);
    centralMotion(kInsertState + 1);
  }
  if (model_.tibia_axial_free) {
    centralMotion(kTibiaAxialState);
    centralMotion(kTibiaAxialState + 1);
  }

  // Contact wrench derivatives per body: 6 x kStateSize (torque, force) each.
  std::array<Eigen::Matrix<double, 6, kStateSize>, kBodyCount> dWrench;
  for (auto& w : dWrench) w.setZero();
  for (std::size_t k = 0; k < model_.contact_pairs.size(); ++k) {
    const ContactPairModel& pair = model_.contact_pairs[k];
    const double flexion = atY.knee.flexion;
    if (flexion < pair.active_from_rad || flexion > pair.active_to_rad) continue;
    const ContactPairJacobian Jp =
        calcContactPairJacobian(*pair.cloud, *pair.surface, pair.law, atY.motionOf(pair.cloud_body),
                                atY.motionOf(pair.surface_body), &pair.cloud_blocks);
    const MotionJacobian& mC = motionOf(pair.cloud_body);
    const MotionJacobian& mB = motionOf(pair.surface_body);
    const Eigen::Matrix<double, 12, kStateSize> dW =
        Jp.leftCols<kBodyPerturbationSize>() * mC + Jp.rightCols<kBodyPerturbationSize>() * mB;
    dWrench[static_cast<int>(pair.cloud_body)] += dW.topRows<6>();
    dWrench[static_cast<int>(pair.surface_body)] += dW.bottomRows<6>();
  }

  // Reduced right-hand side by forward differences.
  double f0[kStateSize], f1[kStateSize];
  if (!calcReducedDerivative(t, prescribed, y, calibration, f0)) return false;
  for (int j = 0; j < kStateSize; ++j) {
    const bool still =
        (!model_.mobile_bearing && (j == kInsertState || j == kInsertState + 1)) ||
        (!model_.tibia_axial_free && (j == kTibiaAxialState || j == kTibiaAxialState + 1));
    if (still) {
      J.col(j).setZero();
      continue;
    }
    const double h = 1e-8 * std::max(std::abs(y[j]), typicalSize(j));
    yp[j] = y[j] + h;
    const double step = yp[j] - y[j];  // the step as represented
    const bool ok = calcReducedDerivative(t, prescribed, yp, calibration, f1);
    yp[j] = y[j];
    if (!ok) return false;
    for (int i = 0; i < kStateSize; ++i) J(i, j) = (f1[i] - f0[i]) / step;
  }

  // Contact through Newton-Euler: ydot is affine in the wrenches, so the derivative of ydot
  // along a wrench derivative dW is SD(dW) - SD(0) at y's motions.
  KneeData& d = data_;
  d.tibia = atY.tibia;
  d.insert = atY.insert;
  d.femur = atY.femur;
  d.patella = atY.patella;
  d.wrench.fill(BodyWrench{});
  double base[kStateSize];
  calcStateDerivative(model_, y, d, base);
  for (int j = 0; j < kStateSize; ++j) {
    bool any = false;
    for (int b = 0; b < kBodyCount; ++b) {
      d.wrench[b].torque_W = dWrench[b].block<3, 1>(0, j);
      d.wrench[b].force_W = dWrench[b].block<3, 1>(3, j);
      any = any || !dWrench[b].col(j).isZero(0.0);
    }
    if (!any) continue;
    calcStateDerivative(model_, y, d, f1);
    for (int i = 0; i < kStateSize; ++i) J(i, j) += f1[i] - base[i];
  }
  setKinematicRows(y, kFemurState, J);
  setKinematicRows(y, kPatellaState, J);
  return J.allFinite();
}

}  // namespace tkasim
