#include "engine/geometry/surface_fit.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {

SurfaceFit fitSurface(const std::vector<Vec3>& samples, int degree) {
  throwUnless(degree >= 0, "fit degree must be >= 0");
  const int nCoef = BivariatePolynomial::coefficientCount(degree);
  throwUnless(static_cast<int>(samples.size()) >= nCoef,
              "a degree-" + std::to_string(degree) + " fit needs at least " +
                  std::to_string(nCoef) + " points, got " + std::to_string(samples.size()));
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Vec3& s : samples) {
    throwUnless(s.allFinite(), "fit sample is not finite");
    lo = lo.cwiseMin(s.head<2>());
    hi = hi.cwiseMax(s.head<2>());
  }
  const Vec2 centre = 0.5 * (lo + hi);
  const Vec2 scale = 0.5 * (hi - lo);
  throwUnless(scale.x() > 0 && scale.y() > 0,
              "fit samples span no area (all on a line parallel to an axis)");

  const Eigen::Index m = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd A(m, nCoef);
  Eigen::VectorXd b(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const double s = (samples[k].x() - centre.x()) / scale.x();
    const double t = (samples[k].y() - centre.y()) / scale.y();
    int col = 0;
    double si = 1.0;
    for (int i = 0; i <= degree; ++i, si *= s) {
      double tj = 1.0;
      for (int j = 0; j <= degree - i; ++j, tj *= t) A(k, col++) = si * tj;
    }
    b(k) = samples[k].z();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  qr.setThreshold(1e-12);
  throwUnless(qr.rank() == nCoef, "fit samples do not determine a degree-" +
                                      std::to_string(degree) + " surface (rank " +
                                      std::to_string(qr.rank()) + " of " + std::to_string(nCoef) +
                                      "): too few distinct points or all on a curve");
  const Eigen::VectorXd c = qr.solve(b);
  SurfaceFit fit{
      BivariatePolynomial(degree, std::vector<double>(c.data(), c.data() + nCoef), centre, scale)};
  double sum2 = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double r = std::abs((A.row(k) * c)(0) - b(k));
    sum2 += r * r;
    fit.max_residual = std::max(fit.max_residual, r);
  }
  fit.rms_residual = std::sqrt(sum2 / static_cast<double>(m));
  return fit;
}

}  // namespace tkasim
