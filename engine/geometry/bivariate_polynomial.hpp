// Bivariate polynomial of total degree n in normalised coordinates:
//   h(u, v) = sum_{i+j<=n} c_ij s^i t^j,   s = (u - u0) / su,   t = (v - v0) / sv,
// (computed as (u - u0) * (1/su), the reciprocal rounded once),
// with the centre (u0, v0) and scales (su, sv) chosen by the fit for conditioning.
// u, v and h are lengths [m]; the gradient is dimensionless (dh/du, dh/dv).
// Coefficients are stored in the order (i, j) = (0,0), (0,1), ..., (0,n), (1,0), ..., (n,0).
// Evaluation is Horner's scheme in t inside Horner's scheme in s (compiled once per degree so
// that it unrolls); the gradient is
//   dh/du = (dh/ds) / su,   dh/dv = (dh/dt) / sv.
// and calcValueGradientHessian adds the second derivatives (h_uu, h_uv, h_vv) [1/m] by the same
// nested Horner scheme carried to second order (for the analytic contact Jacobian).
// Valid for degree 0..12; the constructor rejects anything else (InputError).
#pragma once

#include <span>
#include <vector>

#include "engine/common/pose.hpp"

namespace tkasim {

class BivariatePolynomial {
 public:
  BivariatePolynomial() = default;
  // Throws InputError when the coefficient count does not match the degree or a scale is <= 0.
  BivariatePolynomial(int degree, std::vector<double> coefficients, Vec2 centre = Vec2::Zero(),
                      Vec2 scale = Vec2::Ones());

  // Number of coefficients of a polynomial of total degree n: (n+1)(n+2)/2.
  static int coefficientCount(int degree) { return (degree + 1) * (degree + 2) / 2; }

  int degree() const { return degree_; }
  const std::vector<double>& coefficients() const { return coefficients_; }
  const Vec2& centre() const { return centre_; }
  const Vec2& scale() const { return scale_; }

  double calcValue(double u, double v) const;
  // Value and gradient (dh/du, dh/dv) in one pass.
  double calcValueAndGradient(double u, double v, Vec2& gradient) const;
  // Value, gradient (dh/du, dh/dv) and Hessian (h_uu, h_uv, h_vv) [1/m] in one pass.
  double calcValueGradientHessian(double u, double v, Vec2& gradient, Vec3& hessian) const;
  // The same for a batch of points: h[k], h_u[k], h_v[k] at (u[k], v[k]) for k < u.size(); all
  // spans have the same size. Bit for bit the results of calcValue and calcValueAndGradient,
  // four points at a time in SIMD lanes (the contact hot path).
  void calcValuesAndGradients(std::span<const double> u, std::span<const double> v,
                              std::span<double> h, std::span<double> h_u,
                              std::span<double> h_v) const;

 private:
  int degree_ = 0;
  std::vector<double> coefficients_{0.0};
  Vec2 centre_ = Vec2::Zero();
  Vec2 scale_ = Vec2::Ones();
  Vec2 inverseScale_ = Vec2::Ones();  // (1/su, 1/sv) [1/m]: s = (u - u0) * (1/su)
};

}  // namespace tkasim
