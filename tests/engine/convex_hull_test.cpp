// ConvexHull: counter-clockwise polygon of a surface's (u, v) domain [m]; p is inside when
// n_e . p >= c_e - tol for every edge e (unit inward normal n_e), so tol is a distance [m].
// Cases of issue 2: on an edge, at a vertex, just outside by more than tol, far outside,
// collinear input (a segment), a single point, duplicates, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "engine/geometry/convex_hull.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// A convex pentagon of plateau size [m], counter-clockwise.
std::vector<Vec2> pentagon() {
  return {Vec2(-0.02, -0.015), Vec2(0.018, -0.017), Vec2(0.025, 0.004), Vec2(0.002, 0.02),
          Vec2(-0.022, 0.01)};
}

TEST(ConvexHull, FromPointsIsCounterClockwiseAndContainsEveryInputPoint) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  std::vector<Vec2> pts;
  for (int k = 0; k < 300; ++k) pts.emplace_back(U(rng), U(rng));
  const ConvexHull hull = ConvexHull::fromPoints(pts);
  const std::vector<Vec2>& v = hull.vertices();
  ASSERT_GE(v.size(), 3u);
  for (std::size_t i = 0; i < v.size(); ++i) {  // strictly convex, counter-clockwise
    const Vec2 &a = v[i], &b = v[(i + 1) % v.size()], &c = v[(i + 2) % v.size()];
    EXPECT_GT(cross(b - a, c - b), 0.0) << "vertex " << i;
  }
  for (const Vec2& p : pts) EXPECT_TRUE(hull.contains(p)) << p.transpose();
  EXPECT_NO_THROW(ConvexHull::fromPolygon(v));  // its own output is a valid polygon
}

TEST(ConvexHull, FromPointsDropsInteriorCollinearAndDuplicatePoints) {
  // A square with edge midpoints, an interior point and duplicates: 4 vertices remain.
  const std::vector<Vec2> pts = {Vec2(0, 0), Vec2(1, 0),     Vec2(0.5, 0), Vec2(1, 1), Vec2(1, 0.5),
                                 Vec2(0, 1), Vec2(0.5, 0.5), Vec2(1, 1),   Vec2(0, 0)};
  const ConvexHull hull = ConvexHull::fromPoints(pts);
  EXPECT_EQ(hull.vertices().size(), 4u);
  EXPECT_DOUBLE_EQ(hull.calcArea(), 1.0);
  EXPECT_EQ(hull.calcMin(), Vec2(0, 0));
  EXPECT_EQ(hull.calcMax(), Vec2(1, 1));
}

TEST(ConvexHull, EdgesVerticesAndJustOutside) {
  const ConvexHull hull = ConvexHull::fromPolygon(pentagon());
  const std::vector<Vec2>& v = hull.vertices();
  const double tol = 1e-9;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % v.size()];
    const Vec2 e = (b - a).normalized();
    const Vec2 outward(e.y(), -e.x());  // right of a counter-clockwise edge
    EXPECT_TRUE(hull.contains(a, tol)) << "vertex " << i;
    for (double f : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      const Vec2 p = a + f * (b - a);
      EXPECT_TRUE(hull.contains(p, tol)) << "on edge " << i << " at " << f;
      EXPECT_TRUE(hull.contains(p + 0.5 * tol * outward, tol)) << "within tol of edge " << i;
      EXPECT_TRUE(hull.contains(p - 1e-6 * outward, tol)) << "just inside edge " << i;
      if (f > 0.0 && f < 1.0) {
        EXPECT_FALSE(hull.contains(p + 2.0 * tol * outward, tol)) << "2 tol out of edge " << i;
        EXPECT_FALSE(hull.contains(p + 1e-6 * outward, tol)) << "1 um out of edge " << i;
      }
    }
    // Beyond the vertex along the mean of the outward normals of the two edges that meet there
    // (3 tol away, so more than tol outside both edges for exterior angles below 140 degrees).
    const Vec2 ePrev = (a - v[(i + v.size() - 1) % v.size()]).normalized();
    const Vec2 out = (Vec2(ePrev.y(), -ePrev.x()) + outward).normalized();
    EXPECT_FALSE(hull.contains(a + 3.0 * tol * out, tol)) << "outside vertex " << i;
    EXPECT_TRUE(hull.contains(a - 3.0 * tol * out, tol)) << "inside vertex " << i;
  }
  EXPECT_TRUE(hull.contains(Vec2(0.0, 0.0)));
  EXPECT_FALSE(hull.contains(Vec2(1.0, 0.0)));    // far outside
  EXPECT_FALSE(hull.contains(Vec2(-1e3, 1e3)));   // very far outside
  EXPECT_FALSE(hull.contains(Vec2(0.0, -0.05)));  // below, inside the box's u range
}

TEST(ConvexHull, CollinearInputIsASegment) {
  const std::vector<Vec2> pts = {Vec2(0.0, 0.0), Vec2(0.01, 0.005), Vec2(0.03, 0.015),
                                 Vec2(0.02, 0.01)};
  const ConvexHull hull = ConvexHull::fromPoints(pts);
  ASSERT_EQ(hull.vertices().size(), 2u);
  EXPECT_EQ(hull.calcMin(), Vec2(0.0, 0.0));
  EXPECT_EQ(hull.calcMax(), Vec2(0.03, 0.015));
  const Vec2 n = Vec2(-0.015, 0.03).normalized();  // normal of the segment
  EXPECT_TRUE(hull.contains(Vec2(0.015, 0.0075)));
  EXPECT_TRUE(hull.contains(Vec2(0.0, 0.0)));
  EXPECT_TRUE(hull.contains(Vec2(0.015, 0.0075) + 0.5e-9 * n));
  EXPECT_FALSE(hull.contains(Vec2(0.015, 0.0075) + 2e-9 * n));
  EXPECT_FALSE(hull.contains(Vec2(0.04, 0.02)));  // on the line, beyond the end
  EXPECT_FALSE(hull.contains(Vec2(-0.001, -0.0005)));
  EXPECT_DOUBLE_EQ(hull.calcArea(), 0.0);
}

TEST(ConvexHull, SinglePointHull) {
  const ConvexHull hull = ConvexHull::fromPoints({Vec2(0.01, 0.02), Vec2(0.01, 0.02)});
  ASSERT_EQ(hull.vertices().size(), 1u);
  EXPECT_TRUE(hull.contains(Vec2(0.01, 0.02)));
  EXPECT_TRUE(hull.contains(Vec2(0.01 + 0.5e-9, 0.02)));
  EXPECT_FALSE(hull.contains(Vec2(0.01 + 2e-9, 0.02)));
  EXPECT_FALSE(hull.contains(Vec2(0.0, 0.0)));
  EXPECT_DOUBLE_EQ(hull.calcArea(), 0.0);
}

TEST(ConvexHull, DefaultHullContainsNothing) {
  const ConvexHull hull;
  EXPECT_TRUE(hull.vertices().empty());
  EXPECT_FALSE(hull.contains(Vec2::Zero()));
}

TEST(ConvexHull, FromPolygonKeepsAValidPolygonAndRejectsBadOnes) {
  using test::inputErrorMessage;
  const ConvexHull hull = ConvexHull::fromPolygon(pentagon());
  EXPECT_EQ(hull.vertices(), pentagon());
  // Shoelace area of the pentagon, independently.
  double twice = 0.0;
  const auto p = pentagon();
  for (std::size_t i = 0; i < p.size(); ++i) twice += cross(p[i], p[(i + 1) % p.size()]);
  EXPECT_NEAR(hull.calcArea(), 0.5 * twice, 1e-18);
  EXPECT_GT(hull.calcArea(), 0.0);

  std::vector<Vec2> clockwise(p.rbegin(), p.rend());
  std::string msg = inputErrorMessage([&] { ConvexHull::fromPolygon(clockwise); });
  EXPECT_NE(msg.find("not convex and counter-clockwise"), std::string::npos) << msg;
  std::vector<Vec2> dent = p;
  dent.insert(dent.begin() + 1, Vec2(0.0, -0.005));  // a reflex vertex
  msg = inputErrorMessage([&] { ConvexHull::fromPolygon(dent); });
  EXPECT_NE(msg.find("not convex"), std::string::npos) << msg;
  msg = inputErrorMessage([&] { ConvexHull::fromPolygon({}); });
  EXPECT_NE(msg.find("hull polygon is empty"), std::string::npos) << msg;
  std::vector<Vec2> nan = p;
  nan[2].x() = std::numeric_limits<double>::quiet_NaN();
  msg = inputErrorMessage([&] { ConvexHull::fromPolygon(nan); });
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(ConvexHull, FromPointsRejectsEmptyAndNonFiniteInput) {
  using test::inputErrorMessage;
  std::string msg = inputErrorMessage([] { ConvexHull::fromPoints({}); });
  EXPECT_NE(msg.find("empty point set"), std::string::npos) << msg;
  msg = inputErrorMessage([] {
    ConvexHull::fromPoints(
        {Vec2(0, 0), Vec2(1, std::numeric_limits<double>::infinity()), Vec2(0, 1)});
  });
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(ConvexHull, RegularPolygonAreaConverges) {
  // A 20-gon inscribed in a circle of radius r: area = (n/2) r^2 sin(2 pi / n).
  const double r = 0.03;
  std::vector<Vec2> pts;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const ConvexHull hull = ConvexHull::fromPoints(pts);
  EXPECT_EQ(hull.vertices().size(), static_cast<std::size_t>(n));
  EXPECT_NEAR(hull.calcArea(), 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n), 1e-15);
}

}  // namespace
}  // namespace tkasim
