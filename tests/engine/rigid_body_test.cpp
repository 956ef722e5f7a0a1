// Free rigid body: angular momentum and kinetic energy are conserved without external forces.
#include "engine/dynamics/rigid_body.hpp"

#include <gtest/gtest.h>

#include "engine/dynamics/integrator.hpp"

namespace tkasim {
namespace {

class FreeBody : public OdeSystem {
 public:
  explicit FreeBody(RigidBodyInertia b) : body_(b) {}
  int size() const override { return kRigidBodyStateSize; }
  bool calcDerivative(double, const double* y, double* ydot) override {
    const BodyMotion m = calcRigidBodyMotion(y, body_);
    calcRigidBodyDerivative(y, ydot, body_, m, BodyWrench{}, false);
    return true;
  }
  Vec3 calcAngularMomentum(const double* y) const {
    const BodyMotion m = calcRigidBodyMotion(y, body_);
    return m.X_WB.R * body_.inertia_com_B * m.X_WB.R.transpose() * m.w_WB;
  }
  double calcKineticEnergy(const double* y) const {
    const Vec3 w(y[10], y[11], y[12]), v(y[7], y[8], y[9]);
    const BodyMotion m = calcRigidBodyMotion(y, body_);
    return 0.5 * body_.mass * v.squaredNorm() +
           0.5 * w.dot(m.X_WB.R * body_.inertia_com_B * m.X_WB.R.transpose() * w);
  }
  RigidBodyInertia body_;
};

TEST(RigidBody, FreeBodyKeepsItsAngularMomentumAndEnergy) {
  RigidBodyInertia b{2.0, Vec3(0.01, 0.02, -0.03), Mat3(Vec3(0.01, 0.02, 0.03).asDiagonal())};
  FreeBody system(b);
  Eigen::VectorXd y(kRigidBodyStateSize);
  setRigidBodyAtRest(y.data(), Pose{rotBodyXYZ(0.3, -0.2, 0.5), Vec3(0.1, 0.2, 0.3)}, b);
  y.segment<3>(7) = Vec3(0.5, -0.2, 0.1);
  y.segment<3>(10) = Vec3(3.0, 0.2, -1.0);  // near the unstable middle axis: a real test
  const Vec3 H0 = system.calcAngularMomentum(y.data());
  const double E0 = system.calcKineticEnergy(y.data());
  IntegratorOptions opts;
  opts.rel_tol = 1e-10;
  opts.abs_tol = 1e-12;
  auto integrator = makeIntegrator(IntegratorKind::DormandPrince45, system, opts);
  integrator->reset(0, y);
  ASSERT_TRUE(integrator->advanceTo(5.0, y).ok);
  EXPECT_LT((system.calcAngularMomentum(y.data()) - H0).norm(), 1e-7 * H0.norm());
  EXPECT_NEAR(system.calcKineticEnergy(y.data()), E0, 1e-7 * E0);
  EXPECT_NEAR(Eigen::Vector4d(y.segment<4>(3)).norm(), 1.0, 1e-9);
  // the centre of mass moves in a straight line
  EXPECT_NEAR(y(0), 0.1 + (rotBodyXYZ(0.3, -0.2, 0.5) * b.com_B).x() + 0.5 * 5.0, 1e-7);
}

}  // namespace
}  // namespace tkasim
