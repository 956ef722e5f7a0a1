// A contact surface: a height field h(u, v) over a convex domain, in a surface frame S that is
// a rigid offset X_BS on its body B. In S the axes are (u, height, v) = (x, y, z), so a point
// p_S = (u, y, v) lies below the surface by the penetration d = h(u, v) - y [m].
// The outward normal is n_S = g / |g| with g = (-dh/du, 1, -dh/dv).
// heightBound() is an upper bound of h over the hull [m], for cheap early rejection of points.
#pragma once

#include <string>

#include "engine/common/pose.hpp"
#include "engine/geometry/bivariate_polynomial.hpp"
#include "engine/geometry/convex_hull.hpp"

namespace tkasim {

class HeightSurface {
 public:
  HeightSurface() = default;
  // Throws InputError for an empty hull. The height bound is found by sampling h over the hull.
  HeightSurface(std::string name, std::string body, Pose X_BS, BivariatePolynomial height,
                ConvexHull hull);

  const std::string& name() const { return name_; }
  const std::string& body() const { return body_; }
  const Pose& X_BS() const { return X_BS_; }
  const BivariatePolynomial& height() const { return height_; }
  const ConvexHull& hull() const { return hull_; }
  double heightBound() const { return heightBound_; }

  double calcHeight(double u, double v) const { return height_.calcValue(u, v); }
  // Unnormalised normal g = (-dh/du, 1, -dh/dv) in S, and the height.
  double calcHeightAndGradientNormal(double u, double v, Vec3& g_S) const;
  Vec3 calcUnitNormal(double u, double v) const;

 private:
  std::string name_, body_;
  Pose X_BS_;
  BivariatePolynomial height_;
  ConvexHull hull_;
  double heightBound_ = 0.0;
};

}  // namespace tkasim
