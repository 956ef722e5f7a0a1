#include "engine/geometry/bivariate_polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
constexpr int kMaxDegree = 12;

// Horner for value and gradient at B points at once; lane k is exactly the scalar arithmetic.
template <int B>
void evaluateLanes(int degree, const double* c, const double (&s)[B], const double (&t)[B],
                   double (&value)[B], double (&ds)[B], double (&dt)[B]) {
  for (int k = 0; k < B; ++k) value[k] = ds[k] = dt[k] = 0.0;
  for (int i = degree; i >= 0; --i) {
    const int offset = i * (degree + 1) - i * (i - 1) / 2;  // index of c_i0
    double inner[B] = {}, innerDt[B] = {};
    for (int j = degree - i; j >= 0; --j) {
      const double cij = c[offset + j];
      for (int k = 0; k < B; ++k) {
        innerDt[k] = innerDt[k] * t[k] + inner[k];
        inner[k] = inner[k] * t[k] + cij;
      }
    }
    for (int k = 0; k < B; ++k) {
      ds[k] = ds[k] * s[k] + value[k];
      value[k] = value[k] * s[k] + inner[k];
      dt[k] = dt[k] * s[k] + innerDt[k];
    }
  }
}
}  // namespace

BivariatePolynomial::BivariatePolynomial(int degree, std::vector<double> coefficients, Vec2 centre,
                                         Vec2 scale)
    : degree_(degree), coefficients_(std::move(coefficients)), centre_(centre), scale_(scale) {
  throwUnless(degree >= 0 && degree <= kMaxDegree, "polynomial degree must be in 0.." +
                                                       std::to_string(kMaxDegree) + ", got " +
                                                       std::to_string(degree));
  throwUnless(static_cast<int>(coefficients_.size()) == coefficientCount(degree),
              "a degree-" + std::to_string(degree) + " polynomial needs " +
                  std::to_string(coefficientCount(degree)) + " coefficients, got " +
                  std::to_string(coefficients_.size()));
  throwUnless(
      scale.x() > 0 && scale.y() > 0 && std::isfinite(scale.x()) && std::isfinite(scale.y()),
      "polynomial scales must be positive and finite");
  throwUnless(centre.allFinite(), "polynomial centre must be finite");
  for (double c : coefficients_)
    throwUnless(std::isfinite(c), "polynomial coefficient is not finite");
}

double BivariatePolynomial::calcValue(double u, double v) const {
  const double s = (u - centre_.x()) / scale_.x();
  const double t = (v - centre_.y()) / scale_.y();
  // Horner in t inside Horner in s: h = sum_i s^i (sum_j c_ij t^j).
  double value = 0.0;
  for (int i = degree_; i >= 0; --i) {
    const int offset = i * (degree_ + 1) - i * (i - 1) / 2;  // index of c_i0
    const int jmax = degree_ - i;
    double inner = 0.0;
    for (int j = jmax; j >= 0; --j) inner = inner * t + coefficients_[offset + j];
    value = value * s + inner;
  }
  return value;
}

double BivariatePolynomial::calcValueAndGradient(double u, double v, Vec2& gradient) const {
  const double s[1] = {(u - centre_.x()) / scale_.x()};
  const double t[1] = {(v - centre_.y()) / scale_.y()};
  double value[1], ds[1], dt[1];
  evaluateLanes<1>(degree_, coefficients_.data(), s, t, value, ds, dt);
  gradient = Vec2(ds[0] / scale_.x(), dt[0] / scale_.y());
  return value[0];
}

void BivariatePolynomial::calcValuesAndGradients(std::span<const double> u,
                                                 std::span<const double> v, std::span<double> h,
                                                 std::span<double> h_u,
                                                 std::span<double> h_v) const {
  const std::size_t n = u.size();
  TKASIM_DEMAND(v.size() == n && h.size() == n && h_u.size() == n && h_v.size() == n);
  constexpr int kLanes = 4;
  for (std::size_t k0 = 0; k0 < n; k0 += kLanes) {
    // A short last group repeats its final point in the unused lanes.
    double s[kLanes], t[kLanes], value[kLanes], ds[kLanes], dt[kLanes];
    for (int k = 0; k < kLanes; ++k) {
      const std::size_t m = std::min(k0 + k, n - 1);
      s[k] = (u[m] - centre_.x()) / scale_.x();
      t[k] = (v[m] - centre_.y()) / scale_.y();
    }
    evaluateLanes<kLanes>(degree_, coefficients_.data(), s, t, value, ds, dt);
    for (int k = 0; k < kLanes && k0 + k < n; ++k) {
      h[k0 + k] = value[k];
      h_u[k0 + k] = ds[k] / scale_.x();
      h_v[k0 + k] = dt[k] / scale_.y();
    }
  }
}

}  // namespace tkasim
