#include "engine/dynamics/rigid_body.hpp"

#include <Eigen/Cholesky>

#include "engine/common/units.hpp"

namespace tkasim {
namespace {
constexpr double kNormPull = 10.0;  // [1/s]
}

BodyMotion calcRigidBodyMotion(const double* y, const RigidBodyInertia& body) {
  BodyMotion m;
  m.X_WB.R = Eigen::Quaterniond(y[3], y[4], y[5], y[6]).normalized().toRotationMatrix();
  const Vec3 p_WBcm(y[0], y[1], y[2]);
  const Vec3 v_WBcm(y[7], y[8], y[9]);
  m.w_WB = Vec3(y[10], y[11], y[12]);
  const Vec3 com_W = m.X_WB.R * body.com_B;
  m.X_WB.p = p_WBcm - com_W;
  m.v_WBo = v_WBcm - m.w_WB.cross(com_W);
  return m;
}

void calcRigidBodyDerivative(const double* y, double* ydot, const RigidBodyInertia& body,
                             const BodyMotion& motion, const BodyWrench& wrench, bool gravityOn) {
  const Vec3 com_W = motion.X_WB.R * body.com_B;
  Vec3 force = wrench.force_W;
  if (gravityOn) force += body.mass * Vec3(0, -units::kGravity, 0);
  const Vec3 torque = wrench.torque_W + (-com_W).cross(wrench.force_W);
  const Mat3 I_W = motion.X_WB.R * body.inertia_com_B * motion.X_WB.R.transpose();
  const Vec3& w = motion.w_WB;
  const Vec3 wdot = I_W.ldlt().solve(torque - w.cross(I_W * w));
  const Eigen::Quaterniond q(y[3], y[4], y[5], y[6]);
  const Eigen::Quaterniond qdot = Eigen::Quaterniond(0, w.x(), w.y(), w.z()) * q;
  const double normError = q.squaredNorm() - 1.0;
  for (int i = 0; i < 3; ++i) ydot[i] = y[7 + i];
  ydot[3] = 0.5 * qdot.w() - kNormPull * normError * y[3];
  ydot[4] = 0.5 * qdot.x() - kNormPull * normError * y[4];
  ydot[5] = 0.5 * qdot.y() - kNormPull * normError * y[5];
  ydot[6] = 0.5 * qdot.z() - kNormPull * normError * y[6];
  for (int i = 0; i < 3; ++i) ydot[7 + i] = force(i) / body.mass;
  for (int i = 0; i < 3; ++i) ydot[10 + i] = wdot(i);
}

void setRigidBodyAtRest(double* y, const Pose& X_WB, const RigidBodyInertia& body) {
  const Vec3 com = X_WB * body.com_B;
  const Eigen::Quaterniond q(X_WB.R);
  for (int i = 0; i < 3; ++i) y[i] = com(i);
  y[3] = q.w();
  y[4] = q.x();
  y[5] = q.y();
  y[6] = q.z();
  for (int i = 7; i < 13; ++i) y[i] = 0;
}

}  // namespace tkasim
