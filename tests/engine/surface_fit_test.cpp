// fitSurface: least-squares polynomial h(u, v) of total degree n through samples (u, v, h) [m],
// in coordinates centred on the samples' bounding box and scaled by its half-range.
// Recovery of a known polynomial (exact samples: its coefficients; noisy samples: its values
// within the noise's standard error), residuals of a sphere-cap fit, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/geometry/surface_fit.hpp"
#include "tests/support/analytic_clouds.hpp"

namespace tkasim {
namespace {

// Known degree-4 polynomial on the box centre (2, -1) mm, half-ranges (20, 15) mm: exactly
// the normalisation fitSurface picks for samples that span this box.
BivariatePolynomial knownPolynomial() {
  std::vector<double> c(BivariatePolynomial::coefficientCount(4));
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = 1e-3 * std::sin(1.7 * k + 0.3);
  return BivariatePolynomial(4, c, Vec2(0.002, -0.001), Vec2(0.020, 0.015));
}

std::vector<Vec3> sampleGrid(const BivariatePolynomial& p, int n, double noise_sd, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  std::vector<Vec3> samples;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = p.centre().x() + p.scale().x() * (2.0 * i / n - 1.0);
      const double v = p.centre().y() + p.scale().y() * (2.0 * j / n - 1.0);
      samples.emplace_back(u, v, p.calcValue(u, v) + (noise_sd > 0 ? noise(rng) : 0.0));
    }
  }
  return samples;
}

TEST(SurfaceFit, ExactSamplesGiveBackTheCoefficients) {
  const BivariatePolynomial known = knownPolynomial();
  const SurfaceFit fit = fitSurface(sampleGrid(known, 12, 0.0, 1), 4);
  ASSERT_EQ(fit.polynomial.degree(), 4);
  EXPECT_NEAR(fit.polynomial.centre().x(), known.centre().x(), 1e-15);
  EXPECT_NEAR(fit.polynomial.centre().y(), known.centre().y(), 1e-15);
  EXPECT_NEAR(fit.polynomial.scale().x(), known.scale().x(), 1e-15);
  EXPECT_NEAR(fit.polynomial.scale().y(), known.scale().y(), 1e-15);
  for (std::size_t k = 0; k < known.coefficients().size(); ++k)
    EXPECT_NEAR(fit.polynomial.coefficients()[k], known.coefficients()[k], 1e-15) << "c" << k;
  EXPECT_LT(fit.rms_residual, 1e-16);
  EXPECT_LT(fit.max_residual, 1e-16);
}

TEST(SurfaceFit, ScatteredExactSamplesRecoverTheValuesAndAHigherDegreeFitToo) {
  // Random (u, v) spanning any box; compare values (the normalisation differs from known's).
  const BivariatePolynomial known = knownPolynomial();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-0.018, 0.021), V(-0.012, 0.014);
  std::vector<Vec3> samples;
  for (int k = 0; k < 400; ++k) {
    const double u = U(rng), v = V(rng);
    samples.emplace_back(u, v, known.calcValue(u, v));
  }
  for (int degree : {4, 6}) {  // a degree-6 fit must find zero higher terms
    const SurfaceFit fit = fitSurface(samples, degree);
    for (int k = 0; k < 100; ++k) {
      const double u = U(rng), v = V(rng);
      EXPECT_NEAR(fit.polynomial.calcValue(u, v), known.calcValue(u, v), 1e-13) << degree;
    }
    EXPECT_LT(fit.max_residual, 1e-13);
  }
}

TEST(SurfaceFit, NoisySamplesRecoverValuesWithinTheStandardError) {
  const BivariatePolynomial known = knownPolynomial();
  const double sd = 2e-6;                                          // 2 um of measurement noise
  const std::vector<Vec3> samples = sampleGrid(known, 40, sd, 9);  // 1681 samples
  const SurfaceFit fit = fitSurface(samples, 4);
  // Residual RMS estimates the noise: sqrt((N - 15) / N) sd for a correct model.
  EXPECT_NEAR(fit.rms_residual, sd, 0.1 * sd);
  EXPECT_GT(fit.max_residual, 2.0 * fit.rms_residual);  // Gaussian tails over 1681 samples
  EXPECT_LT(fit.max_residual, 6.0 * sd);
  // Values: standard error ~ sd sqrt(15 / N) ~ 0.1 sd in the middle; allow 1 sd anywhere.
  double worst = 0.0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double u = known.centre().x() + known.scale().x() * (0.1 * i - 1.0);
      const double v = known.centre().y() + known.scale().y() * (0.1 * j - 1.0);
      worst = std::max(worst, std::abs(fit.polynomial.calcValue(u, v) - known.calcValue(u, v)));
    }
  }
  EXPECT_LT(worst, sd);
  EXPECT_GT(worst, 0.0);
  // Coefficients within a few standard errors of the known ones (|c| ~ 1e-3, noise 2e-6).
  for (std::size_t k = 0; k < known.coefficients().size(); ++k)
    EXPECT_NEAR(fit.polynomial.coefficients()[k], known.coefficients()[k], 2e-6) << "c" << k;
}

TEST(SurfaceFit, SphereCapFitReportsItsResidual) {
  // A sphere of radius 58 mm (a plateau dish) over |u|, |v| <= 20 mm is not a polynomial:
  // the fit residual is small, nonzero, and falls with the degree.
  const double R = 0.058;
  std::vector<Vec3> samples;
  for (int i = 0; i <= 30; ++i) {
    for (int j = 0; j <= 30; ++j) {
      const double u = 0.02 * (i / 15.0 - 1.0), v = 0.02 * (j / 15.0 - 1.0);
      samples.emplace_back(u, v, R - std::sqrt(R * R - u * u - v * v));
    }
  }
  double previous = INFINITY;
  for (int degree : {2, 4, 6}) {
    const SurfaceFit fit = fitSurface(samples, degree);
    EXPECT_GT(fit.rms_residual, 0.0) << degree;
    EXPECT_GE(fit.max_residual, fit.rms_residual) << degree;
    EXPECT_LT(fit.rms_residual, previous) << degree;
    previous = fit.rms_residual;
    // The reported residuals are those of the returned polynomial.
    double sum2 = 0.0, worst = 0.0;
    for (const Vec3& s : samples) {
      const double r = std::abs(fit.polynomial.calcValue(s.x(), s.y()) - s.z());
      sum2 += r * r;
      worst = std::max(worst, r);
    }
    EXPECT_NEAR(fit.rms_residual, std::sqrt(sum2 / samples.size()), 1e-15) << degree;
    EXPECT_NEAR(fit.max_residual, worst, 1e-15) << degree;
  }
  // The paraboloid u^2/2R already carries most of the cap; degree 2 leaves tens of um
  // (the quartic term r^4 / 8 R^3 is 34 um at the corners), degree 6 well under 1 um.
  EXPECT_LT(previous, 1e-6);
}

TEST(SurfaceFit, BadInputIsAClearInputError) {
  using test::inputErrorMessage;
  const std::vector<Vec3> five = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0),
                                  Vec3(0.5, 0.2, 0)};
  std::string msg = inputErrorMessage([&] { fitSurface(five, 2); });
  EXPECT_NE(msg.find("needs at least 6 points, got 5"), std::string::npos) << msg;
  msg = inputErrorMessage([&] { fitSurface({}, 0); });
  EXPECT_NE(msg.find("needs at least 1 points, got 0"), std::string::npos) << msg;
  msg = inputErrorMessage([&] { fitSurface(five, -1); });
  EXPECT_NE(msg.find("degree must be >= 0"), std::string::npos) << msg;

  std::vector<Vec3> nan = five;
  nan.push_back(Vec3(0.3, std::numeric_limits<double>::quiet_NaN(), 0.0));
  msg = inputErrorMessage([&] { fitSurface(nan, 1); });
  EXPECT_NE(msg.find("sample is not finite"), std::string::npos) << msg;
  std::vector<Vec3> inf = five;
  inf[1].z() = std::numeric_limits<double>::infinity();
  msg = inputErrorMessage([&] { fitSurface(inf, 1); });
  EXPECT_NE(msg.find("sample is not finite"), std::string::npos) << msg;

  // All samples on a line parallel to u: no area.
  std::vector<Vec3> line;
  for (int k = 0; k < 10; ++k) line.emplace_back(0.001 * k, 0.002, 0.0);
  msg = inputErrorMessage([&] { fitSurface(line, 1); });
  EXPECT_NE(msg.find("span no area"), std::string::npos) << msg;
  // All on a diagonal line: spans a box but does not determine a plane.
  std::vector<Vec3> diagonal;
  for (int k = 0; k < 10; ++k) diagonal.emplace_back(0.001 * k, 0.002 * k, 0.0);
  msg = inputErrorMessage([&] { fitSurface(diagonal, 1); });
  EXPECT_NE(msg.find("do not determine a degree-1 surface"), std::string::npos) << msg;
  // Enough samples for a degree-2 count but only 4 distinct points.
  std::vector<Vec3> repeated;
  for (int k = 0; k < 8; ++k) repeated.push_back(five[k % 4]);
  msg = inputErrorMessage([&] { fitSurface(repeated, 2); });
  EXPECT_NE(msg.find("do not determine"), std::string::npos) << msg;
}

}  // namespace
}  // namespace tkasim
