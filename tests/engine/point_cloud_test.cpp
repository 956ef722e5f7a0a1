// PointCloud: points p_B [m] with areas [m^2] > 0. Total area, validation messages, and the
// exact area weights of the shared analytic clouds the contact tests rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/geometry/point_cloud.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {
constexpr double kPi = std::numbers::pi;

TEST(PointCloud, TotalAreaIsTheSumOfAreas) {
  PointCloud cloud{"c", "b", {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}, {1e-6, 2e-6, 0.5e-6}};
  EXPECT_DOUBLE_EQ(cloud.calcTotalArea(), 3.5e-6);
  EXPECT_EQ(cloud.size(), 3u);
  EXPECT_NO_THROW(cloud.validate());
}

TEST(PointCloud, SphereCapCloudCarriesTheCapAreaAtEveryDensity) {
  // Cap of half-angle a on a sphere of radius R: area 2 pi R^2 (1 - cos a).
  const double R = 0.02, cap = 0.4;
  const Vec3 centre(0.001, 0.03, -0.002);
  for (double spacing : {0.5e-3, 0.2e-3, 0.1e-3}) {
    const PointCloud cloud = test::makeSphereCapCloud(R, centre, cap, spacing);
    EXPECT_NO_THROW(cloud.validate());
    EXPECT_NEAR(cloud.calcTotalArea(), 2 * kPi * R * R * (1 - std::cos(cap)), 1e-15) << spacing;
    // Points on the sphere, within the cap, mean area ~ spacing^2.
    for (const Vec3& p : cloud.p_B) {
      EXPECT_NEAR((p - centre).norm(), R, 1e-15);
      EXPECT_LE(std::acos(-(p - centre).y() / R), cap + 1e-12);
    }
    const double mean = cloud.calcTotalArea() / cloud.size();
    EXPECT_GT(mean, 0.5 * spacing * spacing) << spacing;
    EXPECT_LT(mean, 2.0 * spacing * spacing) << spacing;
  }
}

TEST(PointCloud, ToroidalPatchCarriesTheTorusArea) {
  // Area of the patch |a| <= A, |b| <= B: integral of rho Rc da db = 2A Rc (2B (Rs - Rc) + 2 Rc
  // sin B); the midpoint rule in b is accurate to O(db^2).
  const double Rs = 0.038, Rc = 0.035, A = 0.6, B = 0.45;
  const PointCloud cloud = test::makeToroidalPatchCloud(Rs, Rc, A, B, 1.6e-3);
  const double exact = 2 * A * Rc * (2 * B * (Rs - Rc) + 2 * Rc * std::sin(B));
  EXPECT_NEAR(cloud.calcTotalArea(), exact, 1e-3 * exact);
  EXPECT_GT(cloud.size(), 500u);
  EXPECT_LT(cloud.size(), 700u);
  double lowest = INFINITY;
  for (const Vec3& p : cloud.p_B) lowest = std::min(lowest, p.y());
  EXPECT_NEAR(lowest, -Rs, 1e-4);
}

TEST(PointCloud, BadCloudsAreAClearInputError) {
  using test::inputErrorMessage;
  PointCloud empty{"medial condyle", "femur", {}, {}};
  std::string msg = inputErrorMessage([&] { empty.validate(); });
  EXPECT_NE(msg.find("point cloud 'medial condyle' is empty"), std::string::npos) << msg;

  PointCloud sizes{"c", "femur", {Vec3::Zero(), Vec3::UnitX()}, {1e-6}};
  msg = inputErrorMessage([&] { sizes.validate(); });
  EXPECT_NE(msg.find("has 2 points but 1 areas"), std::string::npos) << msg;

  for (double bad : {0.0, -1e-6, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    PointCloud area{"c", "femur", {Vec3::Zero(), Vec3::UnitX()}, {1e-6, bad}};
    msg = inputErrorMessage([&] { area.validate(); });
    EXPECT_NE(msg.find("area of point 1 must be positive"), std::string::npos) << msg;
  }
  PointCloud point{"c", "femur", {Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0)}, {1e-6}};
  msg = inputErrorMessage([&] { point.validate(); });
  EXPECT_NE(msg.find("point 0 is not finite"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tkasim
