#include "engine/geometry/height_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
constexpr double kRoundingPad = 1e-9;  // [m] added to every bound for rounding
constexpr double kHullMargin = 1e-12;  // [m] margin of the cell-versus-hull classification
constexpr double kHullTol = 1e-9;      // [m] tolerance of ConvexHull::contains's default

// Upper bound of h over a degenerate hull (a point or a segment): the maximum over a fine grid
// of the hull's box plus the hull vertices, padded by the grid's possible miss (|grad h| * half
// a cell) and 1 um.
double calcSampledHeightBound(const BivariatePolynomial& h, const ConvexHull& hull) {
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

constexpr double kReachPad = 1e-10;  // [m] isBeyondHull's rounding pad

// How far beyond the hull a point that contains() accepts can lie [m]: the polygon grown by
// the tolerance t moves its vertex between edges with unit normals n1, n2 by
// t |n1 + n2| / (1 + n1 . n2) = t / cos(phi / 2), phi the angle between the normals.
double calcToleranceReach(const ConvexHull& hull) {
  const std::vector<Vec2>& hv = hull.vertices();
  const std::size_t n = hv.size();
  double reach = kHullTol;
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2 d1 = (hv[e] - hv[(e + n - 1) % n]).normalized();
    const Vec2 d2 = (hv[(e + 1) % n] - hv[e]).normalized();
    const double cosPhi = d1.dot(d2);  // the normals turn by the same angle as the edges
    reach = std::max(reach, kHullTol * std::sqrt(2.0 / std::max(1.0 + cosPhi, 1e-12)));
  }
  return reach;
}

constexpr int kMaxTerms = 91;  // coefficients of a degree-12 polynomial

// Binomial coefficients C(m, k) for m, k <= 12.
struct Binomials {
  double c[13][13] = {};
  constexpr Binomials() {
    for (int m = 0; m <= 12; ++m) {
      c[m][0] = 1.0;
      for (int k = 1; k <= m; ++k) c[m][k] = c[m - 1][k - 1] + (k < m ? c[m - 1][k] : 0.0);
    }
  }
};
constexpr Binomials kBinomials;

// Taylor coefficients a_kl of h about the normalised point (s0, t0), in the same (k, l) order
// as the polynomial's: h(s0 + ds, t0 + dt) = sum a_kl ds^k dt^l exactly, with
//   a_kl = sum_{i >= k, j >= l} c_ij C(i, k) C(j, l) s0^(i-k) t0^(j-l),
// as two one-dimensional shifts (O(n^3) instead of O(n^4)): first in s for each power of t,
//   b_kj = sum_{i >= k} c_ij C(i, k) s0^(i-k)        (shared by a column of cells),
// then in t for each power of ds, a_kl = sum_{j >= l} b_kj C(j, l) t0^(j-l).
// shiftAxis does either: along the first index (i, the power of s) or the second (j, of t).
int termIndex(int n, int i, int j) {
  return i * (n + 1) - i * (i - 1) / 2 + j;
}
void shiftAxis(int n, const double* in, double x0, bool first_index, double* out) {
  double x0pow[13];
  x0pow[0] = 1.0;
  for (int q = 1; q <= n; ++q) x0pow[q] = x0pow[q - 1] * x0;
  // (p, q): p the shifted index, q the other one
  auto at = [&](int p, int q) { return first_index ? termIndex(n, p, q) : termIndex(n, q, p); };
  for (int p = 0; p <= n; ++p) {
    for (int q = 0; p + q <= n; ++q) {
      double sum = 0.0;
      for (int r = p; r + q <= n; ++r) sum += in[at(r, q)] * kBinomials.c[r][p] * x0pow[r - p];
      out[at(p, q)] = sum;
    }
  }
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
  const Vec2 extent = hull_.calcMax() - hull_.calcMin();
  if (hull_.vertices().size() >= 3 && extent.x() > 0 && extent.y() > 0) {
    buildBoundGrid();
    const double reach = calcToleranceReach(hull_) + kReachPad;
    reachLo_ = hull_.calcMin() - Vec2::Constant(reach);
    reachHi_ = hull_.calcMax() + Vec2::Constant(reach);
  } else {
    heightBound_ = calcSampledHeightBound(height_, hull_);
  }
}

void HeightSurface::buildBoundGrid() {
  const int n = height_.degree();
  const int cells = kBoundGridCells;
  gridCells_ = cells;
  gridLo_ = hull_.calcMin();
  const Vec2 cellSize = (hull_.calcMax() - gridLo_) / cells;
  gridInvCell_ = Vec2(1.0 / cellSize.x(), 1.0 / cellSize.y());
  cells_.assign(static_cast<std::size_t>(cells) * cells, BoundCell{});

  // Inward edge normals and offsets, as ConvexHull builds them: inside iff n . p >= c - tol.
  const std::vector<Vec2>& hv = hull_.vertices();
  std::vector<Vec2> normals;
  std::vector<double> offsets;
  for (std::size_t e = 0; e < hv.size(); ++e) {
    const Vec2 dir = (hv[(e + 1) % hv.size()] - hv[e]).normalized();
    normals.emplace_back(-dir.y(), dir.x());
    offsets.push_back(normals.back().dot(hv[e]));
  }

  const Vec2 centre = height_.centre(), scale = height_.scale();
  const double ds = 0.5 * cellSize.x() / scale.x(), dt = 0.5 * cellSize.y() / scale.y();
  double dsPow[13], dtPow[13];  // half cell sizes in normalised units, to the powers 0..n
  dsPow[0] = dtPow[0] = 1.0;
  for (int q = 1; q <= n; ++q) dsPow[q] = dsPow[q - 1] * ds, dtPow[q] = dtPow[q - 1] * dt;
  double a[kMaxTerms], b[kMaxTerms];
  heightBound_ = -INFINITY;
  for (int i = 0; i < cells; ++i) {
    const double uLo = gridLo_.x() + cellSize.x() * i;  // the cells' lo.x() of this column
    const double uMid = 0.5 * (uLo + (uLo + cellSize.x()));
    shiftAxis(n, height_.coefficients().data(), (uMid - centre.x()) / scale.x(), true, b);
    for (int j = 0; j < cells; ++j) {
      BoundCell& cell = cells_[i * cells + j];
      const Vec2 lo = gridLo_ + Vec2(cellSize.x() * i, cellSize.y() * j);
      const Vec2 hi = lo + cellSize;
      const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
      bool outside = false;  // separated from the hull by one of its edges
      for (std::size_t e = 0; e < normals.size() && !outside; ++e) {
        double reach = -INFINITY;
        for (const Vec2& p : corners) reach = std::max(reach, normals[e].dot(p));
        outside = reach < offsets[e] - kHullTol - kHullMargin;
      }
      if (outside) {
        cell.a = -std::numeric_limits<double>::infinity();
        continue;
      }
      cell.inside_hull = true;
      for (const Vec2& p : corners) cell.inside_hull &= hull_.contains(p, -kHullMargin);
      cell.edge_clearance = INFINITY;
      for (const Vec2& p : corners)
        cell.edge_clearance = std::min(cell.edge_clearance, hull_.calcInsideDistance(p));
      if (!cell.inside_hull) cell.edge_clearance = std::min(cell.edge_clearance, 0.0);

      const Vec2 mid(uMid, 0.5 * (lo.y() + hi.y()));
      shiftAxis(n, b, (mid.y() - centre.y()) / scale.y(), false, a);
      double remainder = 0.0;  // bound of the terms of order >= 2 over the cell
      int q = 0;
      for (int k = 0; k <= n; ++k) {
        for (int l = 0; k + l <= n; ++l, ++q) {
          if (k + l >= 2) remainder += std::abs(a[q]) * dsPow[k] * dtPow[l];
        }
      }
      const double a00 = a[0];
      const double a01 = n >= 1 ? a[1] : 0.0;      // (k, l) = (0, 1)
      const double a10 = n >= 1 ? a[n + 1] : 0.0;  // (k, l) = (1, 0)
      cell.b_u = a10 / scale.x();
      cell.b_v = a01 / scale.y();
      cell.a = a00 - cell.b_u * mid.x() - cell.b_v * mid.y() + remainder + kRoundingPad;
      heightBound_ = std::max(
          heightBound_, a00 + std::abs(a10) * ds + std::abs(a01) * dt + remainder + kRoundingPad);
    }
  }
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
