// Adaptive integrators with error control for OdeSystem (see ode_system.hpp).
//
// Error per step: the weighted RMS norm of the local error estimate e,
//     ||e||_w = sqrt( (1/n) sum_i (e_i w_i)^2 ),   w_i = 1 / (rel_tol |y_i| + abs_tol_i),
// must be <= 1 for a step to be accepted (the SUNDIALS convention). abs_tol_i carries the unit of
// y_i (m, m/s, rad, ...); rel_tol is dimensionless. The tolerances bound the *local* error per
// step; the global error over an interval is typically a small multiple of them.
//   - DormandPrince45 ("dopri45"): explicit embedded Runge-Kutta 5(4), FSAL, PI step-size
//     control (dormand_prince.hpp). Cheap per step, but its step is bounded by stability on
//     stiff problems (|h lambda| <~ 3.3 for real negative eigenvalues lambda).
//   - CvodeBdf ("cvode_bdf"): SUNDIALS CVODE, variable-order (1..max_order) variable-step BDF
//     with Newton iteration and a dense Jacobian, the system's own (OdeSystem::calcJacobian) or
//     CVODE's difference quotients (IntegratorOptions::jacobian; cvode_integrator.hpp);
//     suited to stiff penalty contact.
// Both land exactly on every t_out (the last step is clipped, never interpolated past t_out) and
// are deterministic: the same inputs give bit-identical outputs and statistics.
//
// Error channels (engine/STYLE.md 9): invalid IntegratorOptions throw InputError when the
// integrator is made; calling advanceTo before reset, with t_out < time() or with a wrongly sized
// y0 is a bug (TKASIM_DEMAND); a step that cannot be completed (derivative fails, step < min_step,
// max_steps exceeded, solver failure) returns AdvanceResult{ok = false, message}.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "engine/dynamics/integrator_kind.hpp"
#include "engine/dynamics/ode_system.hpp"

namespace tkasim {

// CvodeBdf only: the factorisation of its Newton matrix (cvode_integrator.hpp).
enum class CvodeLinearSolver {
  EigenLu,  // eigen_lu_solver.hpp: Eigen's partial-pivoting LU (the knee's 34 states: fixed size)
  SundialsDense,  // SUNLinSol_Dense: SUNDIALS' own dense LU (the reference for the other)
};

// CvodeBdf only: how the Newton matrix's J = df/dy is formed (cvode_integrator.hpp).
enum class CvodeJacobian {
  System,              // OdeSystem::calcJacobian when the system provides it, else as below
  DifferenceQuotient,  // CVODE's dense difference quotients, one derivative per column
};

struct IntegratorOptions {
  double rel_tol = 1e-6;              // [-] > 0
  double abs_tol = 1e-8;              // [unit of y_i] > 0; for components without an entry below
  Eigen::VectorXd abs_tol_per_state;  // optional: empty or size() entries, each > 0
  double initial_step = 1e-5;         // [s] first trial step after reset; <= 0: estimated
  double max_step = 1e-2;             // [s] > 0
  double min_step = 1e-12;            // [s] >= 0; a step that must shrink below this fails
  long max_steps = 10'000'000;        // > 0; accepted steps per advanceTo call
  int max_order = 5;                  // CvodeBdf only: highest BDF order, 1..5
  CvodeLinearSolver linear_solver = CvodeLinearSolver::EigenLu;  // CvodeBdf only
  CvodeJacobian jacobian = CvodeJacobian::System;                // CvodeBdf only
};

struct IntegratorStats {     // cumulative since the last reset()
  long steps = 0;            // accepted steps
  long rejected_steps = 0;   // step attempts retried: error test failed, derivative failed, or
                             // (CVODE) the Newton iteration did not converge
  long rhs_evaluations = 0;  // calcDerivative calls, including those for Jacobians
  long jacobian_evaluations = 0;
  long lu_factorisations = 0;  // CvodeBdf: Newton-matrix (I - gamma J) factorisations
};

struct AdvanceResult {
  bool ok = true;
  std::string message;  // why it failed, when !ok
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts (or restarts) integration at t0 [s] from y0 (size() entries), forgetting all history
  // and zeroing the statistics.
  virtual void reset(double t0, const Eigen::VectorXd& y0) = 0;
  // Integrates from the current time to t_out >= time(); on success y holds y(t_out) and
  // time() == t_out exactly. On failure y holds the last good state and time() its time; further
  // calls fail too until reset().
  virtual AdvanceResult advanceTo(double t_out, Eigen::VectorXd& y) = 0;
  virtual double time() const = 0;
  virtual const IntegratorStats& stats() const = 0;
};

// The system must outlive the integrator. Throws InputError for invalid options.
std::unique_ptr<Integrator> makeIntegrator(IntegratorKind kind, OdeSystem& system,
                                           const IntegratorOptions& options);

// Checks options against the ranges documented above for a system of `size` states; throws
// InputError naming the offending field. Called by both integrators' constructors.
void validateIntegratorOptions(const IntegratorOptions& options, int size);

}  // namespace tkasim
