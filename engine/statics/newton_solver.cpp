#include "engine/statics/newton_solver.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <limits>

namespace tkasim {
namespace {
constexpr double kMinRadius = 1e-8, kMaxRadius = 1e3;  // trust region / the step limits
// The region also bounds each unknown's step by max(|R|, this) / |J(:, i)|: a stiff unknown
// (a body pressed into contact) moves no further than changes the residual by |R|.
constexpr double kReferenceResidual = 1.0;
// Without refresh_on_slow_progress, a solve recomputes the Jacobian after this many Broyden
// updates without convergence.
constexpr int kMaxBroydenSteps = 8;
}  // namespace

double EquilibriumSystem::calcStepLimit(int) const {
  return std::numeric_limits<double>::infinity();
}

double EquilibriumSystem::calcLowerBound(int) const {
  return -std::numeric_limits<double>::infinity();
}

bool EquilibriumSystem::calcJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                                     Eigen::MatrixXd& jacobian) {
  return calcFiniteDifferenceJacobian(*this, x, residual, jacobian);
}

bool calcFiniteDifferenceColumn(EquilibriumSystem& system, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& residual, int i, Eigen::MatrixXd& jacobian) {
  const double h = system.calcStepSize(i);
  Eigen::VectorXd xi = x, ri(system.size());
  xi(i) = x(i) + h;
  if (!system.calcResidual(xi, ri) || !ri.allFinite()) return false;
  jacobian.col(i) = (ri - residual) / h;
  return true;
}

bool calcFiniteDifferenceJacobian(EquilibriumSystem& system, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& residual, Eigen::MatrixXd& jacobian) {
  const int n = system.size();
  jacobian.resize(n, n);
  for (int i = 0; i < n; ++i)
    if (!calcFiniteDifferenceColumn(system, x, residual, i, jacobian)) return false;
  return true;
}

bool NewtonSolver::calcBoundedStep(const EquilibriumSystem& system, const Eigen::VectorXd& r,
                                   double radius, Eigen::VectorXd& d, bool& bounded) {
  const int n = system.size();
  d = jacobian_.colPivHouseholderQr().solve(-r);
  Eigen::VectorXd limit(n);
  const double rNorm = std::max(r.norm(), kReferenceResidual);
  for (int i = 0; i < n; ++i) {
    const double column = jacobian_.col(i).norm();
    limit(i) = radius * std::min(system.calcStepLimit(i), column > 0 ? rNorm / column : INFINITY);
  }
  bounded = false;
  auto within = [&](const Eigen::VectorXd& step) {
    return (step.array().abs() <= limit.array()).all();
  };
  if (d.allFinite() && within(d)) return true;
  bounded = true;
  // Levenberg-Marquardt in the unknowns scaled by their limits (u = x / limit): the smallest
  // lambda of 4^k * lambda0 whose step stays within the limits.
  Eigen::VectorXd scale = limit;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(scale(i))) scale(i) = 1;
  const Eigen::MatrixXd A = jacobian_ * scale.asDiagonal();
  // A^T A = V diag(s) V^T once, then each lambda's step is V diag(1 / (s + lambda)) V^T g (no
  // factorisation per lambda).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(A.transpose() * A);
  const Eigen::VectorXd s = eigen.eigenvalues().cwiseMax(0.0);
  const Eigen::VectorXd Vg = eigen.eigenvectors().transpose() * (-A.transpose() * r);
  double lambda = 1e-14 * (A.transpose() * A).diagonal().maxCoeff();
  for (int k = 0; k < 40 && lambda > 0; ++k, lambda *= 4) {
    d = scale.cwiseProduct(eigen.eigenvectors() * (Vg.array() / (s.array() + lambda)).matrix());
    if (d.allFinite() && within(d)) return true;
  }
  return false;
}

NewtonResult NewtonSolver::solve(EquilibriumSystem& system, Eigen::VectorXd& x) {
  using Clock = std::chrono::steady_clock;
  const int n = system.size();
  NewtonResult out;
  Eigen::VectorXd r(n), rTrial(n), xTrial(n), d(n), weighted(n);
  if (has_jacobian_ && jacobian_.rows() != n) has_jacobian_ = false;
  ++out.residual_evaluations;
  if (!system.calcResidual(x, r) || !r.allFinite()) {
    out.residual_norm = std::numeric_limits<double>::infinity();
    out.message = "the residual cannot be evaluated at the start";
    return out;
  }
  bool needFresh = !has_jacobian_ || !options_.reuse_jacobian;
  // The trust region, radius * calcStepLimit(i) per unknown: from the last converged solve's
  // (continued along a path like the Jacobian), at least 1.
  double radius = std::max(1.0, kept_radius_);
  int updates = 0;  // Broyden updates of the kept Jacobian in this solve since it was fresh
  // The kept Jacobian was computed at this x (not Broyden-updated since): recomputing it after a
  // rejected step would give the same matrix.
  bool fresh = false;
  while (true) {
    out.residual_norm = r.cwiseAbs().maxCoeff();
    if (out.residual_norm <= options_.tolerance) {
      out.converged = true;
      kept_radius_ = radius;
      return out;
    }
    if (out.iterations >= options_.max_iterations) {
      out.message = "no convergence in " + std::to_string(options_.max_iterations) + " iterations";
      return out;
    }
    if (needFresh && !fresh) {
      const auto start = Clock::now();
      const bool ok = system.calcJacobian(x, r, jacobian_);
      jacobian_seconds_ += std::chrono::duration<double>(Clock::now() - start).count();
      ++out.jacobian_evaluations;
      out.residual_evaluations += system.calcJacobianResidualEvaluations();
      if (!ok) {
        has_jacobian_ = false;
        out.message = "the Jacobian cannot be evaluated";
        return out;
      }
      has_jacobian_ = fresh = true;
      updates = 0;
    }
    needFresh = false;
    bool bounded = false;
    if (!calcBoundedStep(system, r, radius, d, bounded)) {
      if (!fresh) {
        needFresh = true;
        continue;
      }
      out.message = "the Jacobian is singular";
      return out;
    }
    for (int i = 0; i < n; ++i) d(i) = std::max(d(i), system.calcLowerBound(i) - x(i));
    const double f = 0.5 * r.squaredNorm();
    const double predicted = f - 0.5 * (r + jacobian_ * d).squaredNorm();
    xTrial = x + d;
    ++out.residual_evaluations;
    ++out.iterations;
    const bool evaluated = system.calcResidual(xTrial, rTrial) && rTrial.allFinite();
    const double fTrial = evaluated ? 0.5 * rTrial.squaredNorm() : INFINITY;
    const double rho = predicted > 0 ? (f - fTrial) / predicted : -1;
    if (rho < 0.25) {
      radius *= 0.25;
    } else if (rho > 0.75 && bounded) {
      radius = std::min(2 * radius, kMaxRadius);
    }
    if (!(fTrial < f)) {  // rejected: a fresh Jacobian first, then a smaller region
      if (!fresh && options_.reuse_jacobian) needFresh = true;
      if (radius < kMinRadius) {
        out.message = "no decrease of the residual within the smallest trust region";
        return out;
      }
      continue;
    }
    if (options_.reuse_jacobian) {
      // Broyden's update in the unknowns scaled by their finite-difference steps.
      for (int i = 0; i < n; ++i) weighted(i) = d(i) / std::pow(system.calcStepSize(i), 2);
      jacobian_ += ((rTrial - r) - jacobian_ * d) * weighted.transpose() / weighted.dot(d);
      // |R| reduced by less than a factor 4, or kMaxBroydenSteps updates without convergence
      needFresh =
          options_.refresh_on_slow_progress ? fTrial > f / 16 : ++updates >= kMaxBroydenSteps;
    } else {
      needFresh = true;
    }
    x = xTrial;
    r = rTrial;
    fresh = false;
  }
}

}  // namespace tkasim
