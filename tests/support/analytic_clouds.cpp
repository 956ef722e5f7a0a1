#include "tests/support/analytic_clouds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/geometry/convex_hull.hpp"
#include "engine/geometry/surface_fit.hpp"

namespace tkasim::test {
namespace {
constexpr double kPi = std::numbers::pi;

// Nodes and weights of order-n Gauss-Legendre on [-1, 1] (Newton on P_n from Chebyshev guesses).
void calcGaussLegendreRule(int n, std::vector<double>& x, std::vector<double>& w) {
  if (n < 1 || n > 64) throw std::invalid_argument("Gauss-Legendre order must be in 1..64");
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = z;  // P_0, P_1
      for (int k = 2; k <= n; ++k) {
        const double pk = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

double integrateWithRule(const std::function<double(double)>& f, double a, double b,
                         const std::vector<double>& x, const std::vector<double>& w, int panels) {
  double sum = 0.0;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    double panel = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) panel += w[i] * f(mid + 0.5 * h * x[i]);
    sum += 0.5 * h * panel;
  }
  return sum;
}
}  // namespace

PointCloud makeSphereCapCloud(double radius, const Vec3& p_BCentre, double cap_half_angle,
                              double spacing, std::string name, std::string body) {
  PointCloud cloud;
  cloud.name = std::move(name);
  cloud.body = std::move(body);
  const int rings = std::max(1, static_cast<int>(std::ceil(cap_half_angle * radius / spacing)));
  const double dtheta = cap_half_angle / rings;
  for (int i = 0; i < rings; ++i) {
    const double cLo = std::cos(i * dtheta), cHi = std::cos((i + 1) * dtheta);
    const double theta = std::acos(0.5 * (cLo + cHi));
    const int quarter = std::max(
        1, static_cast<int>(std::lround(2.0 * kPi * radius * std::sin(theta) / (4.0 * spacing))));
    const int n = 4 * quarter;
    const double area = 2.0 * kPi * radius * radius * (cLo - cHi) / n;
    const double offset = (i % 2 == 1) ? 0.5 : 0.0;
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * kPi * (j + offset) / n;
      cloud.p_B.push_back(p_BCentre + radius * Vec3(std::sin(theta) * std::cos(phi),
                                                    -std::cos(theta),
                                                    std::sin(theta) * std::sin(phi)));
      cloud.area.push_back(area);
    }
  }
  return cloud;
}

PointCloud makeToroidalPatchCloud(double sagittal_radius, double coronal_radius,
                                  double sagittal_half_angle, double coronal_half_angle,
                                  double spacing, const Vec3& p_BAxis, std::string name,
                                  std::string body) {
  PointCloud cloud;
  cloud.name = std::move(name);
  cloud.body = std::move(body);
  const double Rs = sagittal_radius, Rc = coronal_radius;
  const int na = std::max(1, static_cast<int>(std::lround(2 * sagittal_half_angle * Rs / spacing)));
  const int nb = std::max(1, static_cast<int>(std::lround(2 * coronal_half_angle * Rc / spacing)));
  const double da = 2 * sagittal_half_angle / na, db = 2 * coronal_half_angle / nb;
  for (int i = 0; i < na; ++i) {
    const double a = -sagittal_half_angle + (i + 0.5) * da;
    for (int j = 0; j < nb; ++j) {
      const double b = -coronal_half_angle + (j + 0.5) * db;
      const double rho = Rs - Rc + Rc * std::cos(b);
      cloud.p_B.push_back(p_BAxis + Vec3(rho * std::sin(a), -rho * std::cos(a), Rc * std::sin(b)));
      cloud.area.push_back(rho * Rc * da * db);
    }
  }
  return cloud;
}

BivariatePolynomial makeParaboloidPolynomial(double dish_radius, const Vec2& centre,
                                             const Vec2& scale) {
  // u = su s + u0  =>  u^2 / (2 Rd) = (su^2 s^2 + 2 su u0 s + u0^2) / (2 Rd); same for v.
  const double k = std::isinf(dish_radius) ? 0.0 : 1.0 / dish_radius;
  const double u0 = centre.x(), v0 = centre.y(), su = scale.x(), sv = scale.y();
  // order (i, j): (0,0) (0,1) (0,2) (1,0) (1,1) (2,0), i the power of s, j of t
  std::vector<double> c = {0.5 * k * (u0 * u0 + v0 * v0),
                           k * sv * v0,
                           0.5 * k * sv * sv,
                           k * su * u0,
                           0.0,
                           0.5 * k * su * su};
  return BivariatePolynomial(2, std::move(c), centre, scale);
}

HeightSurface makeSquareSurface(BivariatePolynomial height, double half_width, const Pose& X_BS,
                                std::string name, std::string body) {
  const double w = half_width;
  ConvexHull hull = ConvexHull::fromPolygon({Vec2(-w, -w), Vec2(w, -w), Vec2(w, w), Vec2(-w, w)});
  return HeightSurface(std::move(name), std::move(body), X_BS, std::move(height), std::move(hull));
}

HeightSurface makeDishSurface(double dish_radius, double half_u, double half_v, int hull_vertices,
                              const Pose& X_BS) {
  std::vector<Vec3> samples;
  constexpr int kGrid = 60;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const double u = half_u * (2.0 * i / kGrid - 1.0), v = half_v * (2.0 * j / kGrid - 1.0);
      if ((u / half_u) * (u / half_u) + (v / half_v) * (v / half_v) > 1.0 + 1e-12) continue;
      const double h = dish_radius - std::sqrt(dish_radius * dish_radius - u * u - v * v);
      samples.emplace_back(u, v, h);
    }
  }
  const SurfaceFit fit = fitSurface(samples, 6);
  std::vector<Vec2> rim;
  for (int k = 0; k < hull_vertices; ++k) {
    const double a = 2.0 * kPi * k / hull_vertices;
    rim.emplace_back(half_u * std::cos(a), half_v * std::sin(a));
  }
  return HeightSurface("dish", "insert", X_BS, fit.polynomial, ConvexHull::fromPoints(rim));
}

double integrateGaussLegendre(const std::function<double(double)>& f, double a, double b, int order,
                              int panels) {
  std::vector<double> x, w;
  calcGaussLegendreRule(order, x, w);
  return integrateWithRule(f, a, b, x, w, panels);
}

SphereContactReference calcSphereContactReference(
    double radius, const Vec3& p_SCentre, const std::function<double(double, double)>& h,
    const std::function<Vec2(double, double)>& grad_h,
    const std::function<double(double)>& pressure,
    const std::function<double(double)>& energy_density, double max_theta, int phi_nodes) {
  std::vector<double> x, w;
  calcGaussLegendreRule(24, x, w);
  const double R = radius;
  SphereContactReference ref;
  for (int k = 0; k < phi_nodes; ++k) {
    const double phi = 2.0 * kPi * k / phi_nodes;
    const double cphi = std::cos(phi), sphi = std::sin(phi);
    auto point = [&](double theta) {
      return Vec3(p_SCentre.x() + R * std::sin(theta) * cphi, p_SCentre.y() - R * std::cos(theta),
                  p_SCentre.z() + R * std::sin(theta) * sphi);
    };
    auto depth = [&](double theta) {
      const Vec3 p = point(theta);
      return h(p.x(), p.z()) - p.y();
    };
    if (!(depth(0.0) > 0)) throw std::invalid_argument("sphere reference: no contact at theta 0");
    // First sign change on a fine scan, then bisection.
    constexpr int kScan = 4000;
    double lo = 0.0, hi = -1.0;
    for (int s = 1; s <= kScan; ++s) {
      const double th = max_theta * s / kScan;
      if (depth(th) <= 0) {
        hi = th;
        break;
      }
      lo = th;
    }
    if (hi < 0) throw std::invalid_argument("sphere reference: contact reaches max_theta");
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (depth(mid) > 0 ? lo : hi) = mid;
    }
    const double thetaStar = 0.5 * (lo + hi);
    for (int c = 0; c < 4; ++c) {
      auto integrand = [&](double theta) {
        const Vec3 p = point(theta);
        const double d = std::max(0.0, h(p.x(), p.z()) - p.y());
        const double dA = R * R * std::sin(theta);
        if (c == 3) return energy_density(d) * dA;
        const Vec2 gr = grad_h(p.x(), p.z());
        const Vec3 g(-gr.x(), 1.0, -gr.y());
        return pressure(d) * g(c) * dA;
      };
      const double value = integrateWithRule(integrand, 0.0, thetaStar, x, w, 8);
      if (c < 3)
        ref.force_S(c) += value;
      else
        ref.energy += value;
    }
    ref.area += R * R * (1.0 - std::cos(thetaStar));
  }
  const double dphi = 2.0 * kPi / phi_nodes;
  ref.force_S *= dphi;
  ref.energy *= dphi;
  ref.area *= dphi;
  return ref;
}

}  // namespace tkasim::test
