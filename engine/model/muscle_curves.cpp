#include "engine/model/muscle_curves.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {

// Bernstein polynomial of degree 5 at u over control values p.
double bezier(const std::array<double, 6>& p, double u) {
  const double v = 1 - u;
  const double u2 = u * u, v2 = v * v;
  return p[0] * v2 * v2 * v + 5 * p[1] * u * v2 * v2 + 10 * p[2] * u2 * v2 * v +
         10 * p[3] * u2 * u * v2 + 5 * p[4] * u2 * u2 * v + p[5] * u2 * u2 * u;
}

// d/du of bezier: 5 times the degree-4 polynomial over the control differences.
double bezierDerivative(const std::array<double, 6>& p, double u) {
  const double v = 1 - u;
  const double u2 = u * u, v2 = v * v;
  return 5 *
         ((p[1] - p[0]) * v2 * v2 + 4 * (p[2] - p[1]) * u * v2 * v + 6 * (p[3] - p[2]) * u2 * v2 +
          4 * (p[4] - p[3]) * u2 * u * v + (p[5] - p[4]) * u2 * u2);
}

// u in [0, 1] with x(u) = x, x(u) monotone: Newton's method kept inside a shrinking bracket.
double solveU(const QuinticCorner& c, double x) {
  double lo = 0, hi = 1, u = (x - c.x[0]) / (c.x[5] - c.x[0]);
  for (int i = 0; i < 100; ++i) {
    const double r = bezier(c.x, u) - x;
    if (std::abs(r) < 1e-14) break;
    (r > 0 ? hi : lo) = u;
    const double d = bezierDerivative(c.x, u);
    const double next = d > 0 ? u - r / d : 0.5 * (lo + hi);
    u = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
    if (hi - lo < 1e-15) break;
  }
  return u;
}

}  // namespace

QuinticCorner makeQuinticCorner(double x0, double y0, double dydx0, double x1, double y1,
                                double dydx1, double curviness) {
  // The tangents' intersection C (their mean x when they are parallel).
  const double xc = std::abs(dydx0 - dydx1) > 1.5e-8
                        ? (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
                        : 0.5 * (x0 + x1);
  const double yc = (xc - x1) * dydx1 + y1;
  const double side0 = std::hypot(xc - x0, yc - y0), side1 = std::hypot(xc - x1, yc - y1);
  const double chord = std::hypot(x1 - x0, y1 - y0);
  throwUnless(chord > side0 && chord > side1,
              "muscle curve: the end tangents do not form a C-shaped corner");
  const double c = 0.1 + 0.8 * curviness;
  const double xm0 = x0 + c * (xc - x0), ym0 = y0 + c * (yc - y0);
  const double xm1 = x1 + c * (xc - x1), ym1 = y1 + c * (yc - y1);
  return {{x0, xm0, xm0, xm1, xm1, x1}, {y0, ym0, ym0, ym1, ym1, y1}, dydx0, dydx1};
}

SegmentedQuinticCurve::SegmentedQuinticCurve(std::vector<QuinticCorner> corners)
    : corners_(std::move(corners)) {
  throwUnless(!corners_.empty(), "muscle curve: no corners");
  slope_lo_ = corners_.front().dydx0;
  slope_hi_ = corners_.back().dydx1;
}

double SegmentedQuinticCurve::value(double x) const {
  const QuinticCorner &first = corners_.front(), &last = corners_.back();
  if (x <= first.x[0]) return first.y[0] + slope_lo_ * (x - first.x[0]);
  if (x >= last.x[5]) return last.y[5] + slope_hi_ * (x - last.x[5]);
  const auto it = std::find_if(corners_.begin(), corners_.end(),
                               [x](const QuinticCorner& c) { return x <= c.x[5]; });
  return bezier(it->y, solveU(*it, x));
}

double SegmentedQuinticCurve::slope(double x) const {
  const QuinticCorner &first = corners_.front(), &last = corners_.back();
  if (x <= first.x[0]) return slope_lo_;
  if (x >= last.x[5]) return slope_hi_;
  const auto it = std::find_if(corners_.begin(), corners_.end(),
                               [x](const QuinticCorner& c) { return x <= c.x[5]; });
  const double u = solveU(*it, x);
  return bezierDerivative(it->y, u) / bezierDerivative(it->x, u);
}

SegmentedQuinticCurve makeActiveForceLengthCurve(double minimum_value) {
  // OpenSim 4 ActiveForceLengthCurve defaults and createFiberActiveForceLengthCurve's corners.
  const double x0 = 0.47 - 0.0259, x1 = 0.73, x2 = 1.0, x3 = 1.8123, slope = 0.8616;
  const double curviness = 1, ylow = minimum_value;
  const double dx = 0.0259 * x2;  // half the plateau's width
  const double xs = x2 - dx;      // the shoulder
  const double y1 = 1 - slope * (xs - x1);
  const double s01 = y1 / (x1 - (x0 + dx));
  const double x01 = x0 + dx + 0.5 * (x1 - (x0 + dx)), y01 = 0.5 * y1;
  const double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1 - y1);
  const double x23 = (x2 + dx) + 0.5 * ((x3 - dx) - (x2 + dx)), y23 = 0.5;
  const double s23 = -1 / ((x3 - dx) - (x2 + dx));
  return SegmentedQuinticCurve({makeQuinticCorner(x0, ylow, 0, x01, y01, s01, curviness),
                                makeQuinticCorner(x01, y01, s01, x1s, y1s, slope, curviness),
                                makeQuinticCorner(x1s, y1s, slope, x2, 1, 0, curviness),
                                makeQuinticCorner(x2, 1, 0, x23, y23, s23, curviness),
                                makeQuinticCorner(x23, y23, s23, x3, ylow, 0, curviness)});
}

SegmentedQuinticCurve makePassiveForceLengthCurve() {
  // OpenSim 4 FiberForceLengthCurve defaults and createFiberForceLengthCurve's two corners.
  const double e0 = 0, e1 = 0.7, kLow = 0.2, kIso = 2 / (e1 - e0), curviness = 0.75;
  const double xZero = 1 + e0, xIso = 1 + e1;
  const double dx = std::min(0.1 / kIso, 0.1 * (xIso - xZero));
  const double xLow = xZero + dx, xFoot = xZero + 0.5 * dx;
  const double yLow = kLow * (xLow - xFoot);
  return SegmentedQuinticCurve({makeQuinticCorner(xZero, 0, 0, xLow, yLow, kLow, curviness),
                                makeQuinticCorner(xLow, yLow, kLow, xIso, 1, kIso, curviness)});
}

}  // namespace tkasim
