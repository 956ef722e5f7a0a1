// Newton's method in a trust region for an equilibrium R(x) = 0 (equilibrium_system.hpp),
// continued from one solve to the next (a path of equilibria). With f = 1/2 |R|^2 and the region
// |d_i| <= rho * limit_i (limit_i = calcStepLimit(i) and max(|R|, 1) / |J(:, i)|, rho the region's
// radius: the last converged solve's, at least 1, so that a path does not shrink it back to 1 at
// every pose):
//   d = the Newton step, J d = -R(x), when it lies in the region; otherwise the
//   Levenberg-Marquardt step in the unknowns scaled by their limits,
//     (A^T A + lambda I) u = -A^T R,   A = J diag(rho limit),   d = diag(rho limit) u,
//   with the smallest lambda = 4^k 1e-14 max(diag A^T A) that keeps d in the region (a soft
//   direction of J, such as a patella's spin, is damped instead of shortening the whole step;
//   A^T A's eigendecomposition once per step gives every lambda's d without a factorisation). then
//   each x_i + d_i is kept at or above the unknown's lower bound (calcLowerBound); ratio = (f(x) -
//   f(x + d)) / (f(x) - 1/2 |R + J d|^2): below 1/4 the radius shrinks by 4; above 3/4 with d on
//   the boundary it doubles; the step is taken when f decreases.
// Converged when max_i |R_i| <= tolerance (in the residuals' unit); not converged after
// max_iterations steps, or when even a region of 1e-8 limits gives no decrease. The Jacobian is
// the system's (calcJacobian) at the first iterate; with reuse_jacobian it is then kept, within
// a solve and into the next one, and corrected by Broyden's rank-one update after each step,
//   J <- J + (dR - J dx) (W dx)^T / (dx^T W dx),   W = diag(1 / h_i^2)
// (h_i: the unknowns' finite-difference steps, making the update independent of their units),
// and recomputed when a step was rejected or the linear solve was singular (unless it was
// computed at this iterate: a rejection then only shrinks the region), and after a step
// that reduced f by less than a factor 16 (|R| by 4; refresh_on_slow_progress) or else after 8
// updates within a solve. Without reuse it is recomputed at every iterate (plain Newton).
// The slow-progress rule is the more robust alone (it reaches 1e-6 N along a continuation
// where the other stalls at a kink of the contact); the other costs far fewer Jacobians (each n
// residual evaluations: the default quasi-static bend, 116 poses, 910 -> 212 Jacobians, 12,555
// -> 4,485 evaluations) and suits a caller that retries a failed solve (quasi_static.hpp).
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/statics/equilibrium_system.hpp"

namespace tkasim {

struct NewtonOptions {
  double tolerance = 1e-6;  // on max_i |R_i|
  int max_iterations = 100;
  bool reuse_jacobian = true;
  bool refresh_on_slow_progress = true;  // with reuse: see the header
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;             // Newton steps taken
  double residual_norm = 0;       // max_i |R_i| at the returned x
  long residual_evaluations = 0;  // with the Jacobians' (calcJacobianResidualEvaluations)
  int jacobian_evaluations = 0;
  std::string message;  // why it stopped, when not converged
};

class NewtonSolver {
 public:
  explicit NewtonSolver(NewtonOptions options = {}) : options_(options) {}
  // Solves system from x (the start, e.g. the previous equilibrium of a path); x holds the last
  // accepted iterate on return, converged or not.
  NewtonResult solve(EquilibriumSystem& system, Eigen::VectorXd& x);
  // Drops the kept Jacobian (when the system's unknowns change, or to retry with a fresh one).
  void forgetJacobian() { has_jacobian_ = false; }
  double getJacobianSeconds() const { return jacobian_seconds_; }  // wall time in calcJacobian
  const NewtonOptions& options() const { return options_; }

 private:
  // The step d from the kept Jacobian and the residual r, within the system's step limits.
  bool calcBoundedStep(const EquilibriumSystem& system, const Eigen::VectorXd& r, double radius,
                       Eigen::VectorXd& d, bool& bounded);

  NewtonOptions options_;
  Eigen::MatrixXd jacobian_;
  bool has_jacobian_ = false;
  double kept_radius_ = 1;  // the trust region's radius at the last convergence
  double jacobian_seconds_ = 0;
};

}  // namespace tkasim
