// BivariatePolynomial: h(u, v) = sum c_ij s^i t^j, s = (u - u0)/su, t = (v - v0)/sv [m].
// Checked against direct summation of the monomials, finite differences of the gradient, the
// batch evaluator (bit-for-bit), and clear InputErrors for bad coefficients, scales and degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/common/input_error.hpp"
#include "engine/geometry/bivariate_polynomial.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {

// Random polynomial with a non-trivial centre and scale, coefficients ~1e-3 m.
BivariatePolynomial makeRandomPolynomial(int degree, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coef(-1e-3, 1e-3);
  std::vector<double> c(BivariatePolynomial::coefficientCount(degree));
  for (double& x : c) x = coef(rng);
  return BivariatePolynomial(degree, c, Vec2(3e-3, -2e-3), Vec2(0.025, 0.018));
}

// Direct sum of c_ij s^i t^j with std::pow, in the documented coefficient order.
double sumMonomials(const BivariatePolynomial& p, double u, double v) {
  const double s = (u - p.centre().x()) / p.scale().x();
  const double t = (v - p.centre().y()) / p.scale().y();
  double h = 0.0;
  int k = 0;
  for (int i = 0; i <= p.degree(); ++i)
    for (int j = 0; i + j <= p.degree(); ++j)
      h += p.coefficients()[k++] * std::pow(s, i) * std::pow(t, j);
  return h;
}

TEST(BivariatePolynomial, CoefficientCountIsTriangular) {
  EXPECT_EQ(BivariatePolynomial::coefficientCount(0), 1);
  EXPECT_EQ(BivariatePolynomial::coefficientCount(1), 3);
  EXPECT_EQ(BivariatePolynomial::coefficientCount(2), 6);
  EXPECT_EQ(BivariatePolynomial::coefficientCount(6), 28);
}

TEST(BivariatePolynomial, CoefficientOrderIsPowerOfSThenT) {
  // Degree 2, order (0,0) (0,1) (0,2) (1,0) (1,1) (2,0): pick each monomial alone.
  const Vec2 centre(0.001, 0.002), scale(0.01, 0.02);
  const double u = 0.004, v = -0.003;
  const double s = (u - centre.x()) / scale.x(), t = (v - centre.y()) / scale.y();
  const double expected[6] = {1.0, t, t * t, s, s * t, s * s};
  for (int k = 0; k < 6; ++k) {
    std::vector<double> c(6, 0.0);
    c[k] = 1.0;
    const BivariatePolynomial p(2, c, centre, scale);
    EXPECT_NEAR(p.calcValue(u, v), expected[k], 1e-15) << "coefficient " << k;
  }
}

TEST(BivariatePolynomial, ValueMatchesDirectSummation) {
  for (int degree : {0, 1, 3, 6, 9}) {
    const BivariatePolynomial p = makeRandomPolynomial(degree, 10 + degree);
    std::mt19937 rng(degree);
    std::uniform_real_distribution<double> U(-0.03, 0.03);
    for (int k = 0; k < 50; ++k) {
      const double u = U(rng), v = U(rng);
      EXPECT_NEAR(p.calcValue(u, v), sumMonomials(p, u, v), 1e-15) << "degree " << degree;
    }
  }
}

TEST(BivariatePolynomial, GradientMatchesFiniteDifferences) {
  for (int degree : {1, 2, 4, 6, 8}) {
    const BivariatePolynomial p = makeRandomPolynomial(degree, 20 + degree);
    std::mt19937 rng(degree);
    std::uniform_real_distribution<double> U(-0.025, 0.025);
    const double e = 1e-7;  // [m]; central differences: truncation e^2 h'''/6, rounding eps h/e
    for (int k = 0; k < 50; ++k) {
      const double u = U(rng), v = U(rng);
      Vec2 grad;
      const double h = p.calcValueAndGradient(u, v, grad);
      EXPECT_EQ(h, p.calcValue(u, v));  // the same Horner arithmetic for the value
      const double du = (p.calcValue(u + e, v) - p.calcValue(u - e, v)) / (2 * e);
      const double dv = (p.calcValue(u, v + e) - p.calcValue(u, v - e)) / (2 * e);
      const double tol = 1e-8 * (grad.norm() + 1e-3 / 0.018);  // relative to |grad| or c/s
      EXPECT_NEAR(grad.x(), du, tol) << "degree " << degree;
      EXPECT_NEAR(grad.y(), dv, tol) << "degree " << degree;
    }
  }
}

TEST(BivariatePolynomial, HessianMatchesFiniteDifferencesOfTheGradient) {
  for (int degree : {0, 1, 2, 4, 6, 8, 12}) {
    const BivariatePolynomial p = makeRandomPolynomial(degree, 40 + degree);
    std::mt19937 rng(degree);
    std::uniform_real_distribution<double> U(-0.025, 0.025);
    const double e = 1e-7;  // [m], central differences of the gradient
    for (int k = 0; k < 30; ++k) {
      const double u = U(rng), v = U(rng);
      Vec2 grad, gradRef, gu0, gu1, gv0, gv1;
      Vec3 hess;
      const double h = p.calcValueGradientHessian(u, v, grad, hess);
      EXPECT_NEAR(h, p.calcValueAndGradient(u, v, gradRef), 1e-15);
      EXPECT_NEAR((grad - gradRef).norm(), 0.0, 1e-12 * (gradRef.norm() + 1.0));
      p.calcValueAndGradient(u + e, v, gu1);
      p.calcValueAndGradient(u - e, v, gu0);
      p.calcValueAndGradient(u, v + e, gv1);
      p.calcValueAndGradient(u, v - e, gv0);
      const Vec2 dgdu = (gu1 - gu0) / (2 * e), dgdv = (gv1 - gv0) / (2 * e);
      const double tol = 1e-6 * (hess.norm() + 1e-3 / (0.018 * 0.018));
      EXPECT_NEAR(hess.x(), dgdu.x(), tol) << "degree " << degree;
      EXPECT_NEAR(hess.y(), dgdu.y(), tol) << "degree " << degree;
      EXPECT_NEAR(hess.y(), dgdv.x(), tol) << "degree " << degree;
      EXPECT_NEAR(hess.z(), dgdv.y(), tol) << "degree " << degree;
    }
  }
}

TEST(BivariatePolynomial, BatchEvaluationIsBitIdenticalToScalar) {
  const BivariatePolynomial p = makeRandomPolynomial(6, 7);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  for (std::size_t n :
       {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{7}, std::size_t{64}}) {
    std::vector<double> u(n), v(n), h(n), hu(n), hv(n);
    for (std::size_t k = 0; k < n; ++k) u[k] = U(rng), v[k] = U(rng);
    p.calcValuesAndGradients(u, v, h, hu, hv);
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 grad;
      EXPECT_EQ(h[k], p.calcValueAndGradient(u[k], v[k], grad)) << n << " points, point " << k;
      EXPECT_EQ(hu[k], grad.x());
      EXPECT_EQ(hv[k], grad.y());
    }
  }
  // An empty batch is fine.
  std::vector<double> none;
  p.calcValuesAndGradients(none, none, none, none, none);
}

TEST(BivariatePolynomial, DefaultIsTheZeroSurface) {
  const BivariatePolynomial p;
  Vec2 grad(1, 1);
  EXPECT_EQ(p.calcValueAndGradient(0.3, -0.2, grad), 0.0);
  EXPECT_EQ(grad, Vec2::Zero());
}

TEST(BivariatePolynomial, BadInputIsAClearInputError) {
  using test::inputErrorMessage;
  const std::vector<double> six(6, 0.0);
  std::string msg = inputErrorMessage([&] { BivariatePolynomial(2, std::vector<double>(5, 0.0)); });
  EXPECT_NE(msg.find("needs 6 coefficients, got 5"), std::string::npos) << msg;
  msg = inputErrorMessage([&] { BivariatePolynomial(3, six); });
  EXPECT_NE(msg.find("needs 10 coefficients"), std::string::npos) << msg;
  for (const Vec2& scale : {Vec2(0.0, 1.0), Vec2(1.0, -0.01), Vec2(-1.0, -1.0),
                            Vec2(std::numeric_limits<double>::quiet_NaN(), 1.0),
                            Vec2(1.0, std::numeric_limits<double>::infinity())}) {
    msg = inputErrorMessage([&] { BivariatePolynomial(2, six, Vec2::Zero(), scale); });
    EXPECT_NE(msg.find("scales must be positive"), std::string::npos) << msg;
  }
  msg = inputErrorMessage([&] { BivariatePolynomial(-1, {}); });
  EXPECT_NE(msg.find("degree must be in 0..12, got -1"), std::string::npos) << msg;
  msg = inputErrorMessage([&] { BivariatePolynomial(13, std::vector<double>(105, 0.0)); });
  EXPECT_NE(msg.find("degree must be in 0..12, got 13"), std::string::npos) << msg;
  std::vector<double> nan = six;
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  msg = inputErrorMessage([&] { BivariatePolynomial(2, nan); });
  EXPECT_NE(msg.find("coefficient is not finite"), std::string::npos) << msg;
  msg = inputErrorMessage(
      [&] { BivariatePolynomial(2, six, Vec2(std::numeric_limits<double>::infinity(), 0.0)); });
  EXPECT_NE(msg.find("centre must be finite"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tkasim
