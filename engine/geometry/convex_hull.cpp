#include "engine/geometry/convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}
}  // namespace

ConvexHull ConvexHull::fromPoints(const std::vector<Vec2>& input) {
  throwUnless(!input.empty(), "convex hull of an empty point set");
  std::vector<Vec2> pts = input;
  for (const Vec2& p : pts)
    throwUnless(std::isfinite(p.x()) && std::isfinite(p.y()),
                "convex hull input point is not finite");
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  ConvexHull hull;
  if (pts.size() < 3) {
    hull.vertices_ = pts;
    return hull;
  }
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  hull.vertices_ = h;  // two vertices when all input points are collinear
  hull.buildEdges();
  return hull;
}

ConvexHull ConvexHull::fromPolygon(const std::vector<Vec2>& vertices) {
  throwUnless(!vertices.empty(), "hull polygon is empty");
  for (std::size_t i = 0; i < vertices.size(); ++i)
    throwUnless(vertices[i].allFinite(),
                "hull polygon vertex " + std::to_string(i) + " is not finite");
  ConvexHull hull;
  hull.vertices_ = vertices;
  const std::size_t n = vertices.size();
  if (n >= 3) {
    for (std::size_t i = 0; i < n; ++i) {
      const double c = cross(vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
      throwUnless(c > 0, "hull polygon is not convex and counter-clockwise at vertex " +
                             std::to_string((i + 1) % n));
    }
  }
  hull.buildEdges();
  return hull;
}

void ConvexHull::buildEdges() {
  edgeNormals_.clear();
  edgeOffsets_.clear();
  const std::size_t n = vertices_.size();
  if (n < 3) return;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_[i];
    const Vec2 e = (vertices_[(i + 1) % n] - a).normalized();
    const Vec2 inward(-e.y(), e.x());  // left of a counter-clockwise edge
    edgeNormals_.push_back(inward);
    edgeOffsets_.push_back(inward.dot(a));
  }
}

bool ConvexHull::contains(const Vec2& p, double tol) const {
  const std::size_t n = vertices_.size();
  if (n == 0) return false;
  if (n == 1) return (p - vertices_[0]).norm() <= tol;
  if (n == 2) return distanceToSegment(p, vertices_[0], vertices_[1]) <= tol;
  for (std::size_t i = 0; i < n; ++i) {
    if (edgeNormals_[i].dot(p) < edgeOffsets_[i] - tol) return false;
  }
  return true;
}

double ConvexHull::calcInsideDistance(const Vec2& p) const {
  if (vertices_.size() < 3) return contains(p) ? INFINITY : -INFINITY;
  double distance = INFINITY;
  for (std::size_t i = 0; i < vertices_.size(); ++i)
    distance = std::min(distance, edgeNormals_[i].dot(p) - edgeOffsets_[i]);
  return distance;
}

double ConvexHull::calcArea() const {
  double twice = 0.0;
  const std::size_t n = vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = vertices_[i];
    const Vec2& b = vertices_[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

Vec2 ConvexHull::calcMin() const {
  Vec2 m = vertices_.empty() ? Vec2::Zero() : vertices_[0];
  for (const Vec2& v : vertices_) m = m.cwiseMin(v);
  return m;
}

Vec2 ConvexHull::calcMax() const {
  Vec2 m = vertices_.empty() ? Vec2::Zero() : vertices_[0];
  for (const Vec2& v : vertices_) m = m.cwiseMax(v);
  return m;
}

}  // namespace tkasim
