// CVODE BDF: SUNDIALS CVODE 6.x (Cohen, Hindmarsh, Serban et al., LLNL) as an Integrator.
//
// Method: variable-order (1..max_order, at most 5), variable-step backward differentiation
// formulas in fixed-leading-coefficient Nordsieck form. Each step solves the implicit corrector
//   y_n - h beta_0 f(t_n, y_n) - a_n = 0
// by a modified Newton iteration with the iteration matrix M = I - gamma J, J = df/dy, formed as
// the system's own Jacobian (OdeSystem::calcJacobian, through CVodeSetJacFn) when it provides
// one and options.jacobian = System, else a dense difference-quotient Jacobian (one derivative
// evaluation per column, n per Jacobian), factored by dense LU (a SUNDenseMatrix, factored by
// Eigen's LU, eigen_lu_solver.hpp, or with options.linear_solver = SundialsDense by
// SUNLinSol_Dense); J and M are reused across steps as CVODE's heuristics allow. BDF orders 1 and 2
// are A-stable, so the step on stiff problems is set by accuracy, not stability (orders 3..5 are
// A(alpha)-stable). Error norm: CVODE's weighted RMS norm of the local truncation error estimate
// with w_i = 1 / (rel_tol |y_n,i| + abs_tol_i) (CVodeSVtolerances), accepted when <= 1. Output:
// CV_NORMAL mode with CVodeSetStopTime(t_out), so CVODE never steps past t_out and y(t_out) is
// returned at exactly time() == t_out. A derivative that cannot be evaluated (calcDerivative false
// or a non-finite ydot) is reported to CVODE as a recoverable failure (the step is retried
// smaller); an exception thrown by the system is caught, CVODE is stopped, and the exception is
// rethrown from advanceTo. CVODE's error messages are captured (not printed) and returned in
// AdvanceResult::message. Statistics: steps = CVodeGetNumSteps; rejected_steps = error-test
// failures + nonlinear-solver (incl. recoverable derivative) failures; rhs_evaluations =
// CVodeGetNumRhsEvals + CVodeGetNumLinRhsEvals (Jacobian columns); jacobian_evaluations =
// CVodeGetNumJacEvals; lu_factorisations = CVodeGetNumLinSolvSetups. min_step, max_step,
// initial_step (<= 0: CVODE's estimate), max_steps (per advanceTo) and max_order map to the
// CVodeSet* functions of the same meaning.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "engine/dynamics/integrator.hpp"

namespace tkasim {

class CvodeBdf final : public Integrator {
 public:
  // Throws InputError for invalid options; `system` must outlive the integrator.
  CvodeBdf(OdeSystem& system, const IntegratorOptions& options);
  ~CvodeBdf() override;
  CvodeBdf(const CvodeBdf&) = delete;
  CvodeBdf& operator=(const CvodeBdf&) = delete;

  // Creates a fresh CVODE solver (memory, matrix, linear solver): no history survives.
  void reset(double t0, const Eigen::VectorXd& y0) override;
  AdvanceResult advanceTo(double t_out, Eigen::VectorXd& y) override;
  double time() const override;
  const IntegratorStats& stats() const override;

 private:
  struct Impl;  // keeps SUNDIALS headers out of this one
  std::unique_ptr<Impl> impl_;
};

}  // namespace tkasim
