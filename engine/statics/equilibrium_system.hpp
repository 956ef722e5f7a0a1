// A static equilibrium R(x) = 0 of n unknowns and n residuals, as the Newton solver
// (newton_solver.hpp) sees it. The residuals are in one unit for all entries (the knee's: N,
// torques divided by a reference length), so that max_i |R_i| is a meaningful convergence
// measure. x_i is in the unit of unknown i; calcStepSize(i) is its finite-difference step in that
// unit, and calcStepLimit(i) the largest change of it in one Newton step. calcResidual returns
// false when R cannot be evaluated at x (a NaN, a pose outside the model's domain): the line search
// then shortens the step. R must be a function of x alone (no state carried between calls), as for
// OdeSystem. calcJacobian fills dR/dx (n x n): by default forward differences of calcResidual,
//   J(:, i) = (R(x + h_i e_i) - R(x)) / h_i,
// a system overrides it with analytic blocks where it has them.
#pragma once

#include <Eigen/Core>

namespace tkasim {

class EquilibriumSystem {
 public:
  virtual ~EquilibriumSystem() = default;
  virtual int size() const = 0;
  virtual bool calcResidual(const Eigen::VectorXd& x, Eigen::VectorXd& residual) = 0;
  // Finite-difference step of unknown i (in its unit).
  virtual double calcStepSize(int i) const = 0;
  // Largest change of unknown i in one Newton step (in its unit): a longer step is shortened as
  // a whole, keeping its direction. Infinite by default.
  virtual double calcStepLimit(int i) const;
  // Smallest value of unknown i (in its unit): a step that would pass it stops at it.
  // -infinity by default (a muscle force has 0, where the residual stops depending on it).
  virtual double calcLowerBound(int i) const;
  // dR/dx at x, where residual = R(x). Returns false when a column cannot be evaluated.
  virtual bool calcJacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& residual,
                            Eigen::MatrixXd& jacobian);
  // Full residual evaluations one calcJacobian costs (the solver's count): n for the forward
  // differences; a system with analytic blocks returns what its own evaluations cost.
  virtual long calcJacobianResidualEvaluations() const { return size(); }
};

// Forward-difference Jacobian of `system` at x (residual = R(x)): n more residual evaluations.
bool calcFiniteDifferenceJacobian(EquilibriumSystem& system, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& residual, Eigen::MatrixXd& jacobian);
// Its column i alone, into jacobian.col(i) (jacobian n x n): one residual evaluation.
bool calcFiniteDifferenceColumn(EquilibriumSystem& system, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& residual, int i, Eigen::MatrixXd& jacobian);

}  // namespace tkasim
