#include "engine/geometry/height_surface.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
// Upper bound of h over the hull: the maximum over a fine grid of the hull's box plus the
// hull vertices, padded by the grid's possible miss (|grad h| * half a cell) and 1 um.
double calcHeightBound(const BivariatePolynomial& h, const ConvexHull& hull) {
  const Vec2 lo = hull.calcMin(), hi = hull.calcMax();
  constexpr int kGrid = 64;
  double bound = -INFINITY, maxSlope = 0.0;
  const Vec2 cell = (hi - lo) / kGrid;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const Vec2 p = lo + Vec2(cell.x() * i, cell.y() * j);
      Vec2 grad;
      const double value = h.calcValueAndGradient(p.x(), p.y(), grad);
      bound = std::max(bound, value);
      maxSlope = std::max(maxSlope, grad.norm());
    }
  }
  for (const Vec2& v : hull.vertices()) bound = std::max(bound, h.calcValue(v.x(), v.y()));
  return bound + maxSlope * 0.5 * cell.norm() + 1e-6;
}
}  // namespace

HeightSurface::HeightSurface(std::string name, std::string body, Pose X_BS,
                             BivariatePolynomial height, ConvexHull hull)
    : name_(std::move(name)),
      body_(std::move(body)),
      X_BS_(X_BS),
      height_(std::move(height)),
      hull_(std::move(hull)) {
  throwUnless(!hull_.vertices().empty(), "surface '" + name_ + "' has an empty hull");
  heightBound_ = calcHeightBound(height_, hull_);
}

double HeightSurface::calcHeightAndGradientNormal(double u, double v, Vec3& g_S) const {
  Vec2 grad;
  const double value = height_.calcValueAndGradient(u, v, grad);
  g_S = Vec3(-grad.x(), 1.0, -grad.y());
  return value;
}

Vec3 HeightSurface::calcUnitNormal(double u, double v) const {
  Vec3 g;
  calcHeightAndGradientNormal(u, v, g);
  return g.normalized();
}

}  // namespace tkasim
