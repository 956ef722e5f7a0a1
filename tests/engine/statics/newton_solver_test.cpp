// The Newton solver (engine/statics/newton_solver.hpp) on analytic equilibria with known
// solutions (analytic_equilibria.hpp): a mass on two springs (nonlinear, exact Jacobian known)
// and a plate on a frictional slope held by a spring (penalty contact through the contact
// law, as the knee's). Also: the finite-difference Jacobian against the exact one, Broyden's
// reuse against plain Newton, and a system without an equilibrium ending as not converged.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/units.hpp"
#include "engine/statics/newton_solver.hpp"
#include "tests/engine/statics/analytic_equilibria.hpp"

namespace tkasim {
namespace {
using test::BlockOnSlope;
using test::TwoSpringMass;

const Eigen::Vector2d kEquilibrium(0.05, -0.35);

TEST(NewtonSolver, TwoSpringMassIsConstructedAroundItsEquilibrium) {
  TwoSpringMass s = TwoSpringMass::makeAround(kEquilibrium);
  ASSERT_GT(s.stiffness(1), 0);
  ASSERT_GT(s.mass, 0);
  Eigen::VectorXd r;
  s.calcResidual(kEquilibrium, r);
  EXPECT_LT(r.norm(), 1e-12);
}

TEST(NewtonSolver, FiniteDifferenceJacobianMatchesTheExactOne) {
  TwoSpringMass s = TwoSpringMass::makeAround(kEquilibrium);
  for (const Eigen::Vector2d& p :
       {kEquilibrium, Eigen::Vector2d(0.0, -0.2), Eigen::Vector2d(0.1, -0.5)}) {
    Eigen::VectorXd r;
    s.calcResidual(p, r);
    Eigen::MatrixXd J;
    ASSERT_TRUE(calcFiniteDifferenceJacobian(s, p, r, J));
    const Eigen::Matrix2d exact = s.calcExactJacobian(p);
    // forward differences: error ~ h |R''| ~ 1e-7 * k / L
    EXPECT_LT((J - exact).norm(), 1e-5 * exact.norm()) << "at " << p.transpose();
  }
}

TEST(NewtonSolver, FindsTheTwoSpringEquilibriumFromAfar) {
  for (bool reuse : {false, true}) {
    for (bool analytic : {false, true}) {
      TwoSpringMass s = TwoSpringMass::makeAround(kEquilibrium);
      s.analytic_jacobian = analytic;
      NewtonOptions options;
      options.tolerance = 1e-9;
      options.reuse_jacobian = reuse;
      NewtonSolver newton(options);
      Eigen::VectorXd x = Eigen::Vector2d(-0.1, -0.1);  // 28 cm away, both springs slack-ish
      const NewtonResult r = newton.solve(s, x);
      ASSERT_TRUE(r.converged) << r.message;
      EXPECT_LT((x.head<2>() - kEquilibrium).norm(), 1e-10);
      EXPECT_LE(r.residual_norm, 1e-9);
      EXPECT_LT(r.iterations, 30);
      EXPECT_GE(r.jacobian_evaluations, 1);
      if (!reuse) {
        EXPECT_EQ(r.jacobian_evaluations, r.iterations);  // plain Newton: one per step
      }
    }
  }
}

TEST(NewtonSolver, PlainNewtonConvergesQuadraticallyNearTheSolution) {
  TwoSpringMass s = TwoSpringMass::makeAround(kEquilibrium);
  s.analytic_jacobian = true;
  NewtonOptions options;
  options.reuse_jacobian = false;
  options.tolerance = 1e-12;
  // Errors after k steps from 1 cm away: e_{k+1} <= C e_k^2.
  std::vector<double> errors;
  Eigen::VectorXd x = kEquilibrium + Eigen::Vector2d(0.01, -0.005);
  for (int k = 0; k < 4; ++k) {
    errors.push_back((x.head<2>() - kEquilibrium).norm());
    options.max_iterations = 1;
    NewtonSolver one(options);
    one.solve(s, x);
  }
  for (int k = 0; k + 1 < 3; ++k) {
    if (errors[k + 1] < 1e-13) break;
    EXPECT_LT(errors[k + 1], 50 * errors[k] * errors[k]) << "step " << k;
  }
}

TEST(NewtonSolver, KeptJacobianCarriesOverToTheNextSolveOfAPath) {
  // A path of equilibria: the mass grows; the reused Jacobian needs fewer evaluations than
  // plain Newton for the same path, with the same answers.
  for (bool reuse : {false, true}) {
    TwoSpringMass s = TwoSpringMass::makeAround(kEquilibrium);
    NewtonOptions options;
    options.tolerance = 1e-9;
    options.reuse_jacobian = reuse;
    NewtonSolver newton(options);
    Eigen::VectorXd x = kEquilibrium;
    long evaluations = 0;
    const double m0 = s.mass;
    for (int k = 1; k <= 20; ++k) {
      s.mass = m0 * (1 + 0.01 * k);
      const NewtonResult r = newton.solve(s, x);
      ASSERT_TRUE(r.converged) << r.message;
      evaluations += r.residual_evaluations;
    }
    Eigen::VectorXd r;
    s.calcResidual(x, r);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9);
    RecordProperty(reuse ? "evaluations_broyden" : "evaluations_plain",
                   std::to_string(evaluations));
    if (reuse) {
      EXPECT_LT(evaluations, 20 * 6);  // plain Newton: ~3 iterations x 3 evaluations per solve
    }
  }
}

TEST(NewtonSolver, PlateOnASlopeSettlesWhereTheClosedFormPutsIt) {
  const double alpha = units::kDeg * 20;
  BlockOnSlope s(alpha, 0.0, true);
  const Eigen::Vector3d exact = s.calcExactEquilibrium();
  ASSERT_NEAR(s.calcPenetration(), 4.6e-5, 0.3e-5);  // the plate sinks ~46 um
  NewtonOptions options;
  options.tolerance = 1e-9;
  NewtonSolver newton(options);
  // Start 5 mm down the slope, 0.02 mm deep, tilted by 1 deg.
  const Eigen::Vector2d t(std::cos(alpha), std::sin(alpha)), n(-std::sin(alpha), std::cos(alpha));
  Eigen::VectorXd x(3);
  x.head<2>() = exact.head<2>() - 0.005 * t + (s.calcPenetration() - 2e-5) * n;
  x(2) = alpha + units::kDeg;
  const NewtonResult r = newton.solve(s, x);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(x(0), exact(0), 1e-9);
  EXPECT_NEAR(x(1), exact(1), 1e-9);
  EXPECT_NEAR(x(2), exact(2), 1e-8);
}

TEST(NewtonSolver, FrictionOfAPlateAtRestDoesNotHoldItAgainstTheSpring) {
  // mu = 0.8 > tan(20 deg) would hold a real plate anywhere; at rest the regularised friction
  // is zero, so the equilibrium is the frictionless one (the quasi-static solver's choice).
  const double alpha = units::kDeg * 20;
  BlockOnSlope frictionless(alpha, 0.0, true), rough(alpha, 0.8, true);
  // Solved the same way: a solver each (one solver carries its trust region into the next solve).
  NewtonSolver first, second;
  Eigen::VectorXd a = frictionless.calcExactEquilibrium(), b = a;
  a(0) += 0.003;
  b(0) += 0.003;
  ASSERT_TRUE(first.solve(frictionless, a).converged);
  ASSERT_TRUE(second.solve(rough, b).converged);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NewtonSolver, ASystemWithoutEquilibriumEndsNotConverged) {
  // No spring: the plate slides down the slope forever; the residual along the slope is
  // m g sin(alpha) whatever the pose.
  const double alpha = units::kDeg * 20;
  BlockOnSlope s(alpha, 0.3, false);
  NewtonSolver newton;
  Eigen::VectorXd x = s.calcExactEquilibrium();
  const NewtonResult r = newton.solve(s, x);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_GT(r.residual_norm, 0.5 * BlockOnSlope::kMass * units::kGravity * std::sin(alpha));
  EXPECT_TRUE(x.allFinite());
}

}  // namespace
}  // namespace tkasim
