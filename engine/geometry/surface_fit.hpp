// Least-squares fit of a bivariate polynomial h(u, v) of total degree n to scattered samples
// (u_k, v_k, h_k) [m]: minimise sum_k (h(u_k, v_k) - h_k)^2. Coordinates are centred on their
// bounding box and scaled by their half-range before the Vandermonde system is solved by
// column-pivoting QR (Eigen), which keeps high degrees well conditioned.
#pragma once

#include <vector>

#include "engine/common/pose.hpp"
#include "engine/geometry/bivariate_polynomial.hpp"

namespace tkasim {

struct SurfaceFit {
  BivariatePolynomial polynomial;
  double rms_residual = 0.0;  // [m]
  double max_residual = 0.0;  // largest |h(u_k, v_k) - h_k| [m]
};

// Throws InputError when there are fewer samples than coefficients, a sample is not finite,
// or the samples do not determine the polynomial (for example all on one line).
SurfaceFit fitSurface(const std::vector<Vec3>& samples_uvh, int degree);

}  // namespace tkasim
