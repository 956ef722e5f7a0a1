// Dormand-Prince 5(4): explicit embedded Runge-Kutta pair, order 5 propagated (local
// extrapolation), order 4 embedded for the error estimate; 7 stages, of which the last is the
// first of the next step (FSAL), so 6 derivative evaluations per accepted step.
// Reference: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comp.
// Appl. Math. 6 (1980) 19-26; coefficients and controller as in Hairer, Norsett & Wanner,
// "Solving Ordinary Differential Equations I", 2nd ed., Sec. II.4-II.5 (code DOPRI5).
//
// Step from (t_n, y_n) with step h [s]:
//   k_i = f(t_n + c_i h, y_n + h sum_j a_ij k_j),  y_{n+1} = y_n + h sum_i b_i k_i,
//   e   = h sum_i (b_i - bhat_i) k_i   (estimate of the local error of the order-4 solution).
// Error norm: err = sqrt((1/n) sum_i (e_i w_i)^2), w_i = 1 / (rel_tol max(|y_n,i|, |y_n+1,i|) +
// abs_tol_i); the step is accepted when err <= 1.
// Step-size control (PI, Gustafsson / Hairer's DOPRI5 constants): after an accepted step
//   h_new = h * clamp(0.9 err^-0.17 err_prev^0.04, 0.2, 10),   err_prev = max(err_prev, 1e-4),
// no growth right after a rejection; after a rejected step h_new = h max(0.2, 0.9 err^-0.2).
// A step whose derivative evaluation fails (calcDerivative false or a non-finite ydot) is
// rejected and retried with h/4. Fails when the step must drop below min_step, when t + h no
// longer differs from t in double precision, or after max_steps accepted steps in one advanceTo.
// The last step before t_out is clipped to land on t_out exactly (a step that would leave less
// than 1% of itself to go is stretched to t_out, as in DOPRI5, unless that exceeds max_step);
// h <= max_step always, and f is never evaluated past t_out. After a step clipped for landing,
// the next step resumes from the step proposed before the clip (the clip says nothing about the
// accuracy). initial_step <= 0: the starting step is estimated as in DOPRI5 (one extra f).
// Stability: for real negative eigenvalues lambda the step is limited to |h lambda| <~ 3.3, so
// on stiff systems the step is set by stability, not accuracy (use CvodeBdf there).
#pragma once

#include <Eigen/Core>
#include <string>

#include "engine/dynamics/integrator.hpp"

namespace tkasim {

class DormandPrince45 final : public Integrator {
 public:
  // Throws InputError for invalid options; `system` must outlive the integrator.
  DormandPrince45(OdeSystem& system, const IntegratorOptions& options);

  void reset(double t0, const Eigen::VectorXd& y0) override;
  AdvanceResult advanceTo(double t_out, Eigen::VectorXd& y) override;
  double time() const override { return t_; }
  const IntegratorStats& stats() const override { return stats_; }

 private:
  // f(t, y) into ydot; false when calcDerivative fails or returns a non-finite value.
  bool calcRhs(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot);
  // One trial step of size h from (t_, y_) to t_new (== t_ + h, or t_out exactly); fills y_new_,
  // k7_ (= f(t_new, y_new_)) and err_. False when a derivative evaluation failed.
  bool calcTrialStep(double h, double t_new);
  double calcErrorNorm() const;  // weighted RMS of err_ (see the header comment)
  double calcInitialStep();      // Hairer's starting-step heuristic, from y_ and k1_
  AdvanceResult advanceSteps(double t_out, Eigen::VectorXd& y);  // the stepping loop
  AdvanceResult fail(std::string message, Eigen::VectorXd& y);

  OdeSystem& system_;
  IntegratorOptions options_;
  Eigen::VectorXd abs_tol_;  // per state

  double t_ = 0.0;
  Eigen::VectorXd y_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, y_stage_, y_new_, err_;
  double h_ = 0.0;          // [s] proposed next step
  double err_prev_ = 1e-4;  // PI controller memory
  bool last_rejected_ = false;
  bool have_k1_ = false;  // k1_ == f(t_, y_) is valid (FSAL)
  bool started_ = false;
  bool failed_ = false;
  std::string failure_message_;
  IntegratorStats stats_;
};

}  // namespace tkasim
