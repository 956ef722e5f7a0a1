// HeightSurface: height h(u, v), normal n = g/|g| with g = (-h_u, 1, -h_v) in the surface frame
// S = (u, height, v); heightBound() >= h over the hull; the early-rejection grid's linear cell
// bounds a + b_u u + b_v v >= h and its inside/outside-hull flags agree with the hull test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/geometry/height_surface.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {
using test::makeDishSurface;
using test::makeParaboloidPolynomial;
using test::makeSquareSurface;

// A wavy degree-6 polynomial over a plateau-sized domain: several local maxima inside the hull.
BivariatePolynomial makeWavyPolynomial() {
  std::vector<double> c(BivariatePolynomial::coefficientCount(6));
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = 2e-3 * std::cos(2.3 * k + 1.0);
  return BivariatePolynomial(6, c, Vec2(0.001, -0.002), Vec2(0.025, 0.018));
}

HeightSurface makeWavySurface() {
  std::vector<Vec2> rim;
  for (int k = 0; k < 20; ++k) {
    const double a = 2 * std::numbers::pi * k / 20;
    rim.emplace_back(0.001 + 0.025 * std::cos(a), -0.002 + 0.018 * std::sin(a));
  }
  return HeightSurface("wavy", "insert", Pose::identity(), makeWavyPolynomial(),
                       ConvexHull::fromPoints(rim));
}

TEST(HeightSurface, NormalIsTheNormalisedGradientNormalAndMatchesFiniteDifferences) {
  const HeightSurface surface = makeWavySurface();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-0.02, 0.02), V(-0.014, 0.012);
  const double e = 1e-7;  // [m]
  for (int k = 0; k < 100; ++k) {
    const double u = U(rng), v = V(rng);
    Vec3 g;
    const double h = surface.calcHeightAndGradientNormal(u, v, g);
    EXPECT_EQ(h, surface.calcHeight(u, v));
    EXPECT_EQ(g.y(), 1.0);
    const Vec3 n = surface.calcUnitNormal(u, v);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_GT(n.y(), 0.0);  // outward = up the height axis
    // Finite-difference tangents of the surface point (u, h(u, v), v) are orthogonal to n.
    const Vec3 tu = (Vec3(u + e, surface.calcHeight(u + e, v), v) -
                     Vec3(u - e, surface.calcHeight(u - e, v), v)) /
                    (2 * e);
    const Vec3 tv = (Vec3(u, surface.calcHeight(u, v + e), v + e) -
                     Vec3(u, surface.calcHeight(u, v - e), v - e)) /
                    (2 * e);
    EXPECT_NEAR(n.dot(tu), 0.0, 1e-7) << u << " " << v;
    EXPECT_NEAR(n.dot(tv), 0.0, 1e-7) << u << " " << v;
    EXPECT_NEAR(-g.x(), tu.y(), 1e-7);  // h_u
    EXPECT_NEAR(-g.z(), tv.y(), 1e-7);  // h_v
    // And n is the normalised cross product tv x tu (right-handed (u, h, v) axes).
    EXPECT_NEAR((tv.cross(tu).normalized() - n).norm(), 0.0, 1e-7);
  }
}

TEST(HeightSurface, ParaboloidNormalTiltsByTheSlopeAngle) {
  // h = r^2 / (2 Rd): at r the normal is tilted from +y by atan(r / Rd) towards the axis.
  const double Rd = 0.05;
  const HeightSurface dish = makeSquareSurface(
      makeParaboloidPolynomial(Rd, Vec2(0.001, -0.002), Vec2(0.012, 0.009)), 0.02);
  for (double r : {0.0, 0.004, 0.01, 0.019}) {
    const Vec3 n = dish.calcUnitNormal(r, 0.0);
    EXPECT_NEAR(std::atan2(-n.x(), n.y()), std::atan(r / Rd), 1e-14) << r;
    EXPECT_NEAR(n.z(), 0.0, 1e-15);
    EXPECT_NEAR(dish.calcHeight(r, 0.0), r * r / (2 * Rd), 1e-17);
  }
}

TEST(HeightSurface, HeightBoundIsAnUpperBoundOverTheHullAndNotLoose) {
  for (const HeightSurface& surface :
       {makeWavySurface(), makeDishSurface(0.058, 0.025, 0.018, 20),
        makeSquareSurface(makeParaboloidPolynomial(0.05, Vec2::Zero(), Vec2(0.02, 0.02)), 0.02)}) {
    const Vec2 lo = surface.hull().calcMin(), hi = surface.hull().calcMax();
    double maxH = -INFINITY, maxSlope = 0.0;
    for (int i = 0; i <= 400; ++i) {
      for (int j = 0; j <= 400; ++j) {
        const Vec2 p = lo + Vec2((hi - lo).x() * i / 400, (hi - lo).y() * j / 400);
        Vec3 g;
        const double h = surface.calcHeightAndGradientNormal(p.x(), p.y(), g);
        maxSlope = std::max(maxSlope, std::hypot(g.x(), g.z()));
        if (surface.hull().contains(p)) maxH = std::max(maxH, h);
      }
    }
    for (const Vec2& v : surface.hull().vertices())
      maxH = std::max(maxH, surface.calcHeight(v.x(), v.y()));
    EXPECT_GE(surface.heightBound(), maxH) << surface.name();
    // Not looser than the steepest slope over one grid cell's diagonal.
    const double cellDiagonal = (hi - lo).norm() / HeightSurface::kBoundGridCells;
    EXPECT_LT(surface.heightBound(), maxH + maxSlope * cellDiagonal) << surface.name();
  }
}

TEST(HeightSurface, GridCellBoundsHoldEverywhereAndAgreeWithTheHull) {
  std::mt19937 rng(11);
  for (const HeightSurface& surface :
       {makeWavySurface(), makeDishSurface(0.058, 0.025, 0.018, 20),
        makeSquareSurface(makeParaboloidPolynomial(INFINITY, Vec2::Zero(), Vec2::Ones()), 0.01)}) {
    const Vec2 lo = surface.hull().calcMin(), hi = surface.hull().calcMax();
    std::uniform_real_distribution<double> U(lo.x(), hi.x()), V(lo.y(), hi.y());
    int inside = 0, outside = 0, boundary = 0;
    double tightest = INFINITY;  // smallest bound - h over inside points
    for (int k = 0; k < 200000; ++k) {
      const double u = U(rng), v = V(rng);
      const HeightSurface::BoundCell* cell = surface.findBoundCell(u, v);
      ASSERT_NE(cell, nullptr) << u << " " << v;
      const bool contained = surface.hull().contains(Vec2(u, v));
      if (cell->a == -INFINITY) {
        EXPECT_FALSE(contained) << "cell marked outside, point inside: " << u << " " << v;
        ++outside;
        continue;
      }
      if (cell->inside_hull) {
        EXPECT_TRUE(contained) << "cell marked inside, point outside: " << u << " " << v;
        ++inside;
      } else {
        ++boundary;
      }
      const double h = surface.calcHeight(u, v);
      const double bound = cell->a + cell->b_u * u + cell->b_v * v;
      EXPECT_GE(bound, h) << surface.name() << " at " << u << " " << v;
      if (contained) tightest = std::min(tightest, bound - h);
    }
    EXPECT_GT(inside, 0) << surface.name();
    if (surface.hull().vertices().size() > 4) {
      EXPECT_GT(outside, 0) << surface.name();
    }
    EXPECT_GT(boundary, 0) << surface.name();
    EXPECT_LT(tightest, 1e-5) << surface.name();  // the bound is tight somewhere
  }
}

// isBeyondHull may only say so where hull().contains (default tolerance) is false: random points
// around the hull's box and points just outside its vertices along their bisectors (the grown
// polygon's farthest points), and it must catch the points clearly off the box.
TEST(HeightSurface, BeyondHullOnlyWhereTheHullRejects) {
  std::mt19937 rng(5);
  for (const HeightSurface& surface :
       {makeWavySurface(), makeDishSurface(0.058, 0.025, 0.018, 20),
        makeSquareSurface(makeParaboloidPolynomial(INFINITY, Vec2::Zero(), Vec2::Ones()), 0.01)}) {
    const ConvexHull& hull = surface.hull();
    const Vec2 lo = hull.calcMin() - Vec2::Constant(0.005),
               hi = hull.calcMax() + Vec2::Constant(0.005);
    std::uniform_real_distribution<double> U(lo.x(), hi.x()), V(lo.y(), hi.y());
    std::vector<Vec2> points;
    for (int k = 0; k < 200000; ++k) points.emplace_back(U(rng), V(rng));
    const std::vector<Vec2>& hv = hull.vertices();
    const std::size_t n = hv.size();
    for (std::size_t e = 0; e < n; ++e) {  // outward along the bisector of each vertex
      const Vec2 d1 = (hv[e] - hv[(e + n - 1) % n]).normalized();
      const Vec2 d2 = (hv[(e + 1) % n] - hv[e]).normalized();
      const Vec2 out = Vec2(d1.y() + d2.y(), -(d1.x() + d2.x())).normalized();
      for (double s = 0.0; s < 5e-9; s += 1e-11) points.push_back(hv[e] + s * out);
    }
    int beyond = 0;
    for (const Vec2& p : points) {
      if (!surface.isBeyondHull(p.x(), p.y())) continue;
      ++beyond;
      ASSERT_FALSE(hull.contains(p)) << surface.name() << " at " << p.x() << " " << p.y();
    }
    EXPECT_GT(beyond, 20000) << surface.name();
    EXPECT_TRUE(surface.isBeyondHull(hull.calcMax().x() + 1e-6, 0.5 * (lo.y() + hi.y())));
    EXPECT_FALSE(surface.isBeyondHull(hull.calcMax().x(), hull.calcMax().y()));
  }
  const HeightSurface point("point", "b", Pose::identity(), BivariatePolynomial(0, {0.0}),
                            ConvexHull::fromPoints({Vec2(0.005, 0.0)}));
  EXPECT_FALSE(point.isBeyondHull(1.0, 1.0));  // degenerate: contains decides
}

TEST(HeightSurface, GridIsAbsentOutsideTheBoxAndForDegenerateHulls) {
  const HeightSurface dish = makeDishSurface(0.058, 0.025, 0.018, 20);
  EXPECT_EQ(dish.findBoundCell(0.03, 0.0), nullptr);
  EXPECT_EQ(dish.findBoundCell(0.0, -0.02), nullptr);
  EXPECT_EQ(dish.findBoundCell(std::numeric_limits<double>::quiet_NaN(), 0.0), nullptr);
  EXPECT_NE(dish.findBoundCell(0.0, 0.0), nullptr);

  const BivariatePolynomial tilted(1, {0.001, 0.0, 0.01});  // h = 1 mm + 0.01 u
  const HeightSurface segment("segment", "b", Pose::identity(), tilted,
                              ConvexHull::fromPoints({Vec2(-0.01, 0.0), Vec2(0.01, 0.0)}));
  EXPECT_EQ(segment.findBoundCell(0.0, 0.0), nullptr);
  EXPECT_GE(segment.heightBound(), 0.001 + 0.01 * 0.01);
  const HeightSurface point("point", "b", Pose::identity(), tilted,
                            ConvexHull::fromPoints({Vec2(0.005, 0.0)}));
  EXPECT_EQ(point.findBoundCell(0.005, 0.0), nullptr);
  EXPECT_GE(point.heightBound(), 0.001 + 0.01 * 0.005);
  EXPECT_TRUE(std::isfinite(point.heightBound()));
}

TEST(HeightSurface, KeepsItsNamesAndOffset) {
  const Pose X_BS{rotZ(0.1), Vec3(0.01, 0.02, 0.03)};
  const HeightSurface s = makeSquareSurface(BivariatePolynomial(), 0.01, X_BS, "medial", "insert");
  EXPECT_EQ(s.name(), "medial");
  EXPECT_EQ(s.body(), "insert");
  EXPECT_EQ(s.X_BS().p, X_BS.p);
  EXPECT_EQ(s.X_BS().R, X_BS.R);
}

TEST(HeightSurface, EmptyHullIsAClearInputError) {
  const std::string msg = test::inputErrorMessage([] {
    HeightSurface("lateral plateau", "insert", Pose::identity(), BivariatePolynomial(),
                  ConvexHull());
  });
  EXPECT_NE(msg.find("surface 'lateral plateau' has an empty hull"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tkasim
