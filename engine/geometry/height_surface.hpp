// A contact surface: a height field h(u, v) over a convex domain, in a surface frame S that is
// a rigid offset X_BS on its body B. In S the axes are (u, height, v) = (x, y, z), so a point
// p_S = (u, y, v) lies below the surface by the penetration d = h(u, v) - y [m].
// The outward normal is n_S = g / |g| with g = (-dh/du, 1, -dh/dv).
// heightBound() is an upper bound of h over the hull [m], for cheap early rejection of points.
//
// Early-rejection grid (the contact hot path): the hull's bounding box is cut into
// kBoundGridCells x kBoundGridCells cells. Over cell c (centre (uc, vc), half sizes (du, dv)),
//   h(u, v) <= a + b_u u + b_v v,
// the linear part of h's Taylor expansion about the centre plus the remainder bound
// sum_{i+j>=2} |a_ij| (du/su)^i (dv/sv)^j of the exactly re-expanded polynomial (rigorous, up to
// a 1 nm pad for rounding). Cells wholly outside the hull have a = -inf (every point rejected);
// cells wholly inside it are flagged so that the hull test can be skipped. Both
// classifications keep a 1e-12 m margin, so they agree with hull().contains(p) (tol 1e-9 m)
// for every point of the cell. Degenerate hulls (a point or a segment) have no grid.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "engine/common/pose.hpp"
#include "engine/geometry/bivariate_polynomial.hpp"
#include "engine/geometry/convex_hull.hpp"

namespace tkasim {

class HeightSurface {
 public:
  static constexpr int kBoundGridCells = 32;  // cells per side of the early-rejection grid

  // Bound of h over one cell of the early-rejection grid: h(u, v) <= a + b_u u + b_v v [m].
  struct BoundCell {
    double a = 0.0;            // [m]
    double b_u = 0.0;          // [-]
    double b_v = 0.0;          // [-]
    bool inside_hull = false;  // every point of the cell is inside the hull
    // Smallest inside distance to the hull boundary over the cell (at a corner, the distance
    // being concave) [m]; <= 0 unless inside_hull.
    double edge_clearance = 0.0;
  };

  HeightSurface() = default;
  // Throws InputError for an empty hull. The height bound is found from the grid (or, for a
  // degenerate hull, by sampling h over it).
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

  // True when (u, v) is so far outside the hull's box that hull().contains (default tolerance
  // 1e-9 m) is false: beyond the box grown by the tolerance's reach at the sharpest vertex,
  // 1e-9 m / cos(phi_max / 2) with phi_max the largest turn between adjacent edge normals, plus
  // 1e-10 m for rounding. Four comparisons instead of the hull's edge loop, for the points off
  // the rejection grid (the contact hot path); always false for a degenerate hull.
  bool isBeyondHull(double u, double v) const {
    return u < reachLo_.x() || u > reachHi_.x() || v < reachLo_.y() || v > reachHi_.y();
  }

  // The grid cell that holds (u, v), or nullptr when (u, v) is outside the grid (or not finite)
  // or the hull is degenerate; then only hull().contains and heightBound() apply.
  const BoundCell* findBoundCell(double u, double v) const {
    const double fu = (u - gridLo_.x()) * gridInvCell_.x();
    const double fv = (v - gridLo_.y()) * gridInvCell_.y();
    if (!(fu >= 0.0 && fu < gridCells_ && fv >= 0.0 && fv < gridCells_)) return nullptr;
    return &cells_[static_cast<int>(fu) * gridCells_ + static_cast<int>(fv)];
  }

 private:
  void buildBoundGrid();

  std::string name_, body_;
  Pose X_BS_;
  BivariatePolynomial height_;
  ConvexHull hull_;
  double heightBound_ = 0.0;
  int gridCells_ = 0;  // 0: no grid
  Vec2 gridLo_ = Vec2::Zero(), gridInvCell_ = Vec2::Zero();
  std::vector<BoundCell> cells_;  // cell (i, j) at i * gridCells_ + j, i along u
  // isBeyondHull's box [m]
  Vec2 reachLo_ = Vec2::Constant(-INFINITY), reachHi_ = Vec2::Constant(INFINITY);
};

}  // namespace tkasim
