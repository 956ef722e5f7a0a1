// Adaptive integrators with error control for OdeSystem (see ode_system.hpp).
// Error per step: the weighted RMS norm of the local error estimate e with weights
// w_i = 1 / (rel_tol |y_i| + abs_tol_i) must be <= 1 (the SUNDIALS convention).
//   - DormandPrince45: explicit embedded Runge-Kutta 5(4), FSAL, PI step-size control.
//   - CvodeBdf: SUNDIALS CVODE, variable-order BDF with Newton iteration and a dense
//     difference-quotient Jacobian; suited to stiff penalty contact.
// Both are deterministic: the same inputs give bit-identical outputs.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "engine/dynamics/ode_system.hpp"

namespace tkasim {

enum class IntegratorKind { DormandPrince45, CvodeBdf };

struct IntegratorOptions {
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;           // used for components without an entry in abs_tol_per_state
  Eigen::VectorXd abs_tol_per_state;  // optional, size() entries
  double initial_step = 1e-5;      // [s] first trial step
  double max_step = 1e-2;          // [s]
  double min_step = 1e-12;         // [s] below this the step fails
  long max_steps = 10'000'000;     // per advanceTo call
};

struct IntegratorStats {
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;  // including those for Jacobians
  long jacobian_evaluations = 0;
};

struct AdvanceResult {
  bool ok = true;
  std::string message;  // why it failed, when !ok
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts (or restarts) integration at t0 from y0.
  virtual void reset(double t0, const Eigen::VectorXd& y0) = 0;
  // Integrates from the current time to t_out; on success y holds y(t_out) and time() == t_out.
  // On failure y holds the last good state and time() its time.
  virtual AdvanceResult advanceTo(double t_out, Eigen::VectorXd& y) = 0;
  virtual double time() const = 0;
  virtual const IntegratorStats& stats() const = 0;
};

std::unique_ptr<Integrator> makeIntegrator(IntegratorKind kind, OdeSystem& system,
                                           const IntegratorOptions& options);
std::string toString(IntegratorKind kind);
// Parses "dopri45" or "cvode_bdf"; throws InputError otherwise.
IntegratorKind parseIntegratorKind(const std::string& name);

}  // namespace tkasim
