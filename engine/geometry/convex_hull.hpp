// Convex hull of a surface's 2-D domain, a counter-clockwise polygon in the surface's (u, v)
// coordinates [m]. A point is inside when, walking the edges counter-clockwise, it never lies to
// the right of an edge: cross(b - a, p - a) >= -tol * |b - a| for every edge (a, b).
// Points on an edge or at a vertex are inside. Degenerate hulls are handled: a single point
// (contains only points within tol of it) and a segment (collinear input: points within tol of it).
#pragma once

#include <vector>

#include "engine/common/pose.hpp"

namespace tkasim {

class ConvexHull {
 public:
  ConvexHull() = default;
  // Andrew's monotone chain. Throws InputError for an empty input or non-finite points.
  static ConvexHull fromPoints(const std::vector<Vec2>& points);
  // Takes a polygon that is already convex and counter-clockwise (for example read from a model
  // file); throws InputError when it is empty, clockwise or not convex.
  static ConvexHull fromPolygon(const std::vector<Vec2>& vertices);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  // Tolerance [m] for points on edges and vertices; default 1e-9 m.
  bool contains(const Vec2& p, double tol = 1e-9) const;
  // Distance from p to the boundary when p is inside, min over edges of (n . p - c) [m]; negative
  // outside (then a lower bound of minus the distance). Degenerate hulls: +inf on the point or
  // segment (within 1e-9 m), -inf elsewhere.
  double calcInsideDistance(const Vec2& p) const;
  double calcArea() const;
  // Smallest box around the hull.
  Vec2 calcMin() const;
  Vec2 calcMax() const;

 private:
  void buildEdges();

  std::vector<Vec2> vertices_;  // counter-clockwise, no repeated or collinear vertices
  // Per edge (a, b): unit inward normal n and offset c = n . a; inside iff n . p >= c - tol.
  std::vector<Vec2> edgeNormals_;
  std::vector<double> edgeOffsets_;
};

}  // namespace tkasim
