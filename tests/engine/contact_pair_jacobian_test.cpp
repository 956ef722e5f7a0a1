// calcContactPairJacobian (contact_pair_jacobian.hpp) against central finite differences of
// evaluateContactPair, and Newton's third law of the derivative.
// Fixture: a sphere cap (R = 20 mm, 0.4 mm spacing) in a tibial-plateau-like dish (sphere of
// 58 mm fitted by a degree-6 polynomial, so the Hessian of h matters; a 20-gon hull, so points
// near the hull edge are in the area taper), with damping and friction on, random poses and
// velocities of both bodies, for the elastic foundation and the m = 2 power law (whose
// pressure slope varies with depth), in three classes: grazing (d_max 5-30 um, few points),
// deep (1.5-2 mm) and at the hull edge (centre near the rim, tapered points in contact).
// Bound (set before the first run): per column, |J - J_fd| <= 1e-5 |J_fd| + 1e-9 s, s the
// largest column norm of the same kind (rotation, translation, angular or linear velocity) in
// that case. Central differences with steps 1e-8 rad, 1e-9 m, 1e-5 rad/s and 1e-7 m/s: the
// pose steps are that small so that no point crosses d = 0 (where the elastic foundation's slope
// jumps) within a step (with 1e-8 m one grazing case in 36 did, 1e-3 off); smaller ones
// (1e-9 rad, 1e-10 m) make the rounding of the wrench sums ~1e-4 of the smallest columns. Dropping
// any one term of the derivative (the Hessian of h, the taper's slope, the pressure slope, the
// damping or friction chain, the frame rotation of S with B, the moving origins) fails this test
// (checked by editing each out once).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/contact/contact_pair.hpp"
#include "engine/contact/contact_pair_jacobian.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {
using Vec12 = Eigen::Matrix<double, 12, 1>;
constexpr double kPi = std::numbers::pi;

Vec3 randomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> U(-scale, scale);
  return {U(rng), U(rng), U(rng)};
}
Mat3 randomRotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> U(-max_angle, max_angle);
  return rotBodyXYZ(U(rng), U(rng), U(rng));
}
Vec12 wrenchVector(const ContactPairResult& r) {
  Vec12 w;
  w << r.on_cloud_body.torque_W, r.on_cloud_body.force_W, r.on_surface_body.torque_W,
      r.on_surface_body.force_W;
  return w;
}

struct Case {
  BodyMotion cloud, surface;
};

class ContactPairJacobianTest : public ::testing::Test {
 protected:
  const HeightSurface plateau =
      test::makeDishSurface(0.058, 0.025, 0.018, 20, Pose{rotX(0.2), Vec3(0.01, -0.02, 0.005)});
  static constexpr double kRadius = 0.02;
  const Vec3 p_CCentre{0.002, 0.035, -0.004};
  const PointCloud cloud = test::makeSphereCapCloud(kRadius, p_CCentre, 0.8, 0.4e-3);
  const CloudBlocks blocks = calcCloudBlocks(cloud);

  // A random case with the sphere's lowest point at (u, v) of S, `depth` below h.
  Case makeCase(std::mt19937& rng, double u, double v, double depth) const {
    BodyMotion mB{Pose{randomRotation(rng, kPi), randomVector(rng, 0.2)}, randomVector(rng, 0.02),
                  randomVector(rng, 0.5)};
    const Mat3 R_SC = randomRotation(rng, 0.5);
    const Vec3 p_SCentre(u, plateau.calcHeight(u, v) - depth + kRadius, v);
    const Pose X_SC{R_SC, p_SCentre - R_SC * p_CCentre};
    BodyMotion mC{mB.X_WB * plateau.X_BS() * X_SC, randomVector(rng, 0.02), randomVector(rng, 0.5)};
    return {mC, mB};
  }
};

// Central differences of the wrenches, one column per perturbation coordinate.
ContactPairJacobian calcFiniteDifferenceJacobian(const PointCloud& cloud,
                                                 const HeightSurface& surface,
                                                 const ContactLaw& law, const Case& c) {
  const double steps[4] = {1e-8, 1e-9, 1e-5, 1e-7};  // rad, m, rad/s, m/s
  ContactPairJacobian J;
  for (int col = 0; col < 24; ++col) {
    const double e = steps[(col % 12) / 3];
    Vec12 x = Vec12::Zero();
    x(col % 12) = e;
    const bool onCloud = col < 12;
    const auto eval = [&](const Vec12& dx) {
      const BodyMotion mC = onCloud ? perturbBodyMotion(c.cloud, dx) : c.cloud;
      const BodyMotion mB = onCloud ? c.surface : perturbBodyMotion(c.surface, dx);
      return wrenchVector(evaluateContactPair(cloud, surface, law, mC, mB));
    };
    J.col(col) = (eval(x) - eval(-x)) / (2 * e);
  }
  return J;
}

// The bound of the file comment; returns the worst error over the bound.
double checkAgainstFiniteDifferences(const ContactPairJacobian& J, const ContactPairJacobian& Jfd,
                                     const std::string& label) {
  double worst = 0;
  for (int kind = 0; kind < 4; ++kind) {
    double scale = 0;
    for (int body = 0; body < 2; ++body)
      for (int i = 0; i < 3; ++i) scale = std::max(scale, Jfd.col(12 * body + 3 * kind + i).norm());
    for (int body = 0; body < 2; ++body)
      for (int i = 0; i < 3; ++i) {
        const int col = 12 * body + 3 * kind + i;
        const double err = (J.col(col) - Jfd.col(col)).norm();
        const double bound = 1e-5 * Jfd.col(col).norm() + 1e-9 * scale;
        EXPECT_LE(err, bound) << label << " column " << col << ": J " << J.col(col).transpose()
                              << "\n fd " << Jfd.col(col).transpose();
        worst = std::max(worst, err / bound);
      }
  }
  return worst;
}

ContactLaw dampedFrictionalLaw(ContactLawKind kind) {
  ContactLaw law;
  law.kind = kind;
  law.power_exponent = 2.0;
  law.power_stiffness = 2e8;  // [Pa] at 1 mm
  law.damping = 20.0;         // [s/m]
  law.friction = 0.08;
  law.edge_taper = 0.5e-3;  // [m]
  return law;
}

TEST_F(ContactPairJacobianTest, MatchesCentralDifferencesForGrazingDeepAndEdgeContact) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> U(-0.012, 0.012), V(-0.008, 0.008);
  std::uniform_real_distribution<double> grazing(5e-6, 30e-6), deep(1.5e-3, 2e-3);
  std::uniform_real_distribution<double> rim(0.0, 2 * kPi), depth(0.2e-3, 0.6e-3);
  int tapered = 0;
  for (ContactLawKind kind : {ContactLawKind::ElasticFoundation, ContactLawKind::PowerLaw}) {
    const ContactLaw law = dampedFrictionalLaw(kind);
    for (int trial = 0; trial < 18; ++trial) {
      const int type = trial % 3;  // 0 grazing, 1 deep, 2 at the hull edge
      // grazing near the dish's bottom, where the vertical depth is the sphere's penetration
      double u = type == 0 ? 0.1 * U(rng) : U(rng), v = type == 0 ? 0.1 * V(rng) : V(rng);
      double d = type == 0 ? grazing(rng) : deep(rng);
      if (type == 2) {  // lowest point ~1 mm inside the rim of the 25 x 18 mm ellipse
        const double a = rim(rng);
        u = 0.024 * std::cos(a);
        v = 0.017 * std::sin(a);
        d = depth(rng);
      }
      const Case c = makeCase(rng, u, v, d);
      const ContactPairResult r = evaluateContactPair(cloud, plateau, law, c.cloud, c.surface);
      ASSERT_GT(r.summary.points_in_contact, 0) << "trial " << trial;
      if (type == 0) {
        EXPECT_LT(r.summary.points_in_contact, 60) << "grazing trial " << trial;
      }
      const ContactPairJacobian J =
          calcContactPairJacobian(cloud, plateau, law, c.cloud, c.surface);
      const ContactPairJacobian Jfd = calcFiniteDifferenceJacobian(cloud, plateau, law, c);
      checkAgainstFiniteDifferences(J, Jfd,
                                    std::string(kind == ContactLawKind::PowerLaw ? "power" : "EF") +
                                        " trial " + std::to_string(trial));
      // The same with block culling.
      EXPECT_EQ(J, calcContactPairJacobian(cloud, plateau, law, c.cloud, c.surface, &blocks));
      if (type == 2) {
        // Count the cases where some touching point is within the taper band.
        const ConvexHull& hull = plateau.hull();
        const Pose X_SC = (c.surface.X_WB * plateau.X_BS()).inverse() * c.cloud.X_WB;
        for (const Vec3& p_C : cloud.p_B) {
          const Vec3 p = X_SC * p_C;
          const double delta = hull.calcInsideDistance(Vec2(p.x(), p.z()));
          if (p.y() < plateau.calcHeight(p.x(), p.z()) && delta > 0 && delta < law.edge_taper) {
            ++tapered;
            break;
          }
        }
      }
    }
  }
  EXPECT_GE(tapered, 6) << "the edge cases must exercise the area taper";
}

TEST_F(ContactPairJacobianTest, NoContactGivesAZeroJacobian) {
  std::mt19937 rng(3);
  const Case c = makeCase(rng, 0.0, 0.0, -1e-3);  // 1 mm clear
  const ContactLaw law = dampedFrictionalLaw(ContactLawKind::ElasticFoundation);
  EXPECT_EQ(evaluateContactPair(cloud, plateau, law, c.cloud, c.surface).summary.points_in_contact,
            0);
  EXPECT_TRUE(calcContactPairJacobian(cloud, plateau, law, c.cloud, c.surface).isZero(0.0));
}

// The pair's total wrench about any fixed point is zero at every motion (point by point third
// law), so its derivative is zero: with F_C = -F_B and the origins moving by dp,
//   d(t_C + o_C x F_C + t_B + o_B x F_B) = 0.
TEST_F(ContactPairJacobianTest, TotalWrenchDerivativeVanishes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.012, 0.012), V(-0.008, 0.008), D(0.1e-3, 1.5e-3);
  for (ContactLawKind kind : {ContactLawKind::ElasticFoundation, ContactLawKind::PowerLaw}) {
    const ContactLaw law = dampedFrictionalLaw(kind);
    for (int trial = 0; trial < 10; ++trial) {
      const Case c = makeCase(rng, U(rng), V(rng), D(rng));
      const ContactPairResult r = evaluateContactPair(cloud, plateau, law, c.cloud, c.surface);
      const ContactPairJacobian J =
          calcContactPairJacobian(cloud, plateau, law, c.cloud, c.surface);
      const auto skew = [](const Vec3& a) {
        Mat3 s;
        s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
        return s;
      };
      Eigen::Matrix<double, 6, 24> total;
      total.topRows<3>() = J.middleRows<3>(0) + J.middleRows<3>(6) +
                           skew(c.cloud.X_WB.p) * J.middleRows<3>(3) +
                           skew(c.surface.X_WB.p) * J.middleRows<3>(9);
      total.topRows<3>().middleCols<3>(3) -= skew(r.on_cloud_body.force_W);
      total.topRows<3>().middleCols<3>(15) -= skew(r.on_surface_body.force_W);
      total.bottomRows<3>() = J.middleRows<3>(3) + J.middleRows<3>(9);
      const double scale = J.cwiseAbs().maxCoeff();
      EXPECT_LT(total.cwiseAbs().maxCoeff(), 1e-12 * scale) << "trial " << trial;
      EXPECT_GT(scale, 0.0);
    }
  }
}

}  // namespace
}  // namespace tkasim
