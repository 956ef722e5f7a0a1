#include "engine/geometry/bivariate_polynomial.hpp"

#include <array>
#include <cmath>
#include <string>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
constexpr int kMaxDegree = 12;
}

BivariatePolynomial::BivariatePolynomial(int degree, std::vector<double> coefficients,
                                         Vec2 centre, Vec2 scale)
    : degree_(degree), coefficients_(std::move(coefficients)), centre_(centre), scale_(scale) {
  throwUnless(degree >= 0 && degree <= kMaxDegree,
              "polynomial degree must be in 0.." + std::to_string(kMaxDegree) + ", got " +
                  std::to_string(degree));
  throwUnless(static_cast<int>(coefficients_.size()) == coefficientCount(degree),
              "a degree-" + std::to_string(degree) + " polynomial needs " +
                  std::to_string(coefficientCount(degree)) + " coefficients, got " +
                  std::to_string(coefficients_.size()));
  throwUnless(scale.x() > 0 && scale.y() > 0 && std::isfinite(scale.x()) && std::isfinite(scale.y()),
              "polynomial scales must be positive and finite");
  for (double c : coefficients_) throwUnless(std::isfinite(c), "polynomial coefficient is not finite");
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
  const double s = (u - centre_.x()) / scale_.x();
  const double t = (v - centre_.y()) / scale_.y();
  double value = 0.0, ds = 0.0, dt = 0.0;
  for (int i = degree_; i >= 0; --i) {
    const int offset = i * (degree_ + 1) - i * (i - 1) / 2;
    const int jmax = degree_ - i;
    double inner = 0.0, innerDt = 0.0;
    for (int j = jmax; j >= 0; --j) {
      innerDt = innerDt * t + inner;
      inner = inner * t + coefficients_[offset + j];
    }
    ds = ds * s + value;
    value = value * s + inner;
    dt = dt * s + innerDt;
  }
  gradient = Vec2(ds / scale_.x(), dt / scale_.y());
  return value;
}

}  // namespace tkasim
