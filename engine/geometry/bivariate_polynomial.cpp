#include "engine/geometry/bivariate_polynomial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {
constexpr int kMaxDegree = 12;

template <int B>
using Lanes = Eigen::Array<double, B, 1>;

// Horner in t inside Horner in s for value and gradient, at B points at once:
//   h = sum_i s^i (sum_j c_ij t^j),  inner and innerDt the row polynomial and its t-derivative.
// The degree N is a template parameter so that the loops unroll fully; lane k is the same
// arithmetic for every B, so a batch gives bit for bit the scalar result.
template <int N, int B, bool kGradient>
void evaluateLanes(const double* c, const Lanes<B>& s, const Lanes<B>& t, Lanes<B>& value_out,
                   Lanes<B>& ds_out, Lanes<B>& dt_out) {
  // Local accumulators (no aliasing with c), written out once at the end.
  Lanes<B> value = Lanes<B>::Zero(), ds = Lanes<B>::Zero(), dt = Lanes<B>::Zero();
  for (int i = N; i >= 0; --i) {
    const int offset = i * (N + 1) - i * (i - 1) / 2;  // index of c_i0
    Lanes<B> inner = Lanes<B>::Zero(), innerDt = Lanes<B>::Zero();
    for (int j = N - i; j >= 0; --j) {
      if constexpr (kGradient) innerDt = innerDt * t + inner;
      inner = inner * t + c[offset + j];
    }
    if constexpr (kGradient) ds = ds * s + value;
    value = value * s + inner;
    if constexpr (kGradient) dt = dt * s + innerDt;
  }
  value_out = value;
  ds_out = ds;
  dt_out = dt;
}

template <int N>
double evaluateScalar(const double* c, double s, double t, double* ds, double* dt) {
  const Lanes<1> sl = Lanes<1>::Constant(s), tl = Lanes<1>::Constant(t);
  Lanes<1> value, gs, gt;
  if (ds == nullptr) {
    evaluateLanes<N, 1, false>(c, sl, tl, value, gs, gt);
  } else {
    evaluateLanes<N, 1, true>(c, sl, tl, value, gs, gt);
    *ds = gs(0);
    *dt = gt(0);
  }
  return value(0);
}

// Batch of n points in groups of kLanes; a short last group repeats its final point.
constexpr int kLanes = 4;
template <int N>
void evaluateBatch(const double* c, const Vec2& centre, const Vec2& inverse_scale, std::size_t n,
                   const double* u, const double* v, double* h, double* h_u, double* h_v) {
  using Block = Lanes<kLanes>;
  const double u0 = centre.x(), v0 = centre.y(), iu = inverse_scale.x(), iv = inverse_scale.y();
  Block value, ds, dt;
  std::size_t k0 = 0;
  for (; k0 + kLanes <= n; k0 += kLanes) {
    const Block s = (Eigen::Map<const Block>(u + k0) - u0) * iu;
    const Block t = (Eigen::Map<const Block>(v + k0) - v0) * iv;
    evaluateLanes<N, kLanes, true>(c, s, t, value, ds, dt);
    Eigen::Map<Block>(h + k0) = value;
    Eigen::Map<Block>(h_u + k0) = ds * iu;
    Eigen::Map<Block>(h_v + k0) = dt * iv;
  }
  if (k0 == n) return;
  Block s, t;
  for (int k = 0; k < kLanes; ++k) {
    const std::size_t m = std::min(k0 + k, n - 1);
    s(k) = (u[m] - u0) * iu;
    t(k) = (v[m] - v0) * iv;
  }
  evaluateLanes<N, kLanes, true>(c, s, t, value, ds, dt);
  for (int k = 0; k0 + k < n; ++k) {
    h[k0 + k] = value(k);
    h_u[k0 + k] = ds(k) * iu;
    h_v[k0 + k] = dt(k) * iv;
  }
}

// One instantiation per allowed degree, chosen once per call.
using ScalarKernel = double (*)(const double*, double, double, double*, double*);
using BatchKernel = void (*)(const double*, const Vec2&, const Vec2&, std::size_t, const double*,
                             const double*, double*, double*, double*);
template <std::size_t... N>
constexpr std::array<ScalarKernel, sizeof...(N)> makeScalarKernels(std::index_sequence<N...>) {
  return {&evaluateScalar<static_cast<int>(N)>...};
}
template <std::size_t... N>
constexpr std::array<BatchKernel, sizeof...(N)> makeBatchKernels(std::index_sequence<N...>) {
  return {&evaluateBatch<static_cast<int>(N)>...};
}
constexpr auto kScalarKernels = makeScalarKernels(std::make_index_sequence<kMaxDegree + 1>{});
constexpr auto kBatchKernels = makeBatchKernels(std::make_index_sequence<kMaxDegree + 1>{});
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
  inverseScale_ = Vec2(1.0 / scale.x(), 1.0 / scale.y());
}

double BivariatePolynomial::calcValue(double u, double v) const {
  const double s = (u - centre_.x()) * inverseScale_.x();
  const double t = (v - centre_.y()) * inverseScale_.y();
  return kScalarKernels[degree_](coefficients_.data(), s, t, nullptr, nullptr);
}

double BivariatePolynomial::calcValueAndGradient(double u, double v, Vec2& gradient) const {
  const double s = (u - centre_.x()) * inverseScale_.x();
  const double t = (v - centre_.y()) * inverseScale_.y();
  double ds = 0.0, dt = 0.0;
  const double value = kScalarKernels[degree_](coefficients_.data(), s, t, &ds, &dt);
  gradient = Vec2(ds * inverseScale_.x(), dt * inverseScale_.y());
  return value;
}

double BivariatePolynomial::calcValueGradientHessian(double u, double v, Vec2& gradient,
                                                     Vec3& hessian) const {
  const double s = (u - centre_.x()) * inverseScale_.x();
  const double t = (v - centre_.y()) * inverseScale_.y();
  // h = sum_i s^i r_i(t), r_i(t) = sum_j c_ij t^j: Horner in t for r, r', r'', then in s for
  // h, h_s, h_ss (from r) and h_t, h_st (from r'), h_tt (from r''); each derivative is updated
  // before the quantity it is taken of (b'' = b'' s + 2 b', b' = b' s + b, b = b s + a).
  const int n = degree_;
  double value = 0, ds = 0, dss = 0, dt = 0, dst = 0, dtt = 0;
  for (int i = n; i >= 0; --i) {
    const int offset = i * (n + 1) - i * (i - 1) / 2;  // index of c_i0
    double r = 0, rt = 0, rtt = 0;
    for (int j = n - i; j >= 0; --j) {
      rtt = rtt * t + 2.0 * rt;
      rt = rt * t + r;
      r = r * t + coefficients_[offset + j];
    }
    dss = dss * s + 2.0 * ds;
    ds = ds * s + value;
    value = value * s + r;
    dst = dst * s + dt;
    dt = dt * s + rt;
    dtt = dtt * s + rtt;
  }
  const double iu = inverseScale_.x(), iv = inverseScale_.y();
  gradient = Vec2(ds * iu, dt * iv);
  hessian = Vec3(dss * iu * iu, dst * iu * iv, dtt * iv * iv);
  return value;
}

void BivariatePolynomial::calcValuesAndGradients(std::span<const double> u,
                                                 std::span<const double> v, std::span<double> h,
                                                 std::span<double> h_u,
                                                 std::span<double> h_v) const {
  const std::size_t n = u.size();
  TKASIM_DEMAND(v.size() == n && h.size() == n && h_u.size() == n && h_v.size() == n);
  kBatchKernels[degree_](coefficients_.data(), centre_, inverseScale_, n, u.data(), v.data(),
                         h.data(), h_u.data(), h_v.data());
}

}  // namespace tkasim
