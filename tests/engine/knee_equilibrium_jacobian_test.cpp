// KneeEquilibrium's Jacobian by stages (engine/sim/knee_equilibrium.hpp: analytic contact blocks,
// the other stages by forward differences with the contact wrenches held) against central
// differences of the whole residual, at poses of real deep knee bends (the states of a dynamic
// run, at rest) of the default fixed-bearing design, the same design with a mobile bearing (the
// insert's column) and the DM model (studies/models/dm_cr.toml, CAD surfaces).
// Bound (stated before the first run): column by column,
//   |J(:, i) - J_c(:, i)| <= 1e-3 |J_c(:, i)| + 1e-3 N per unit,
// i.e. 0.1 % of each column; the reference's steps are calcStepSize(i) / 10 (1e-8 m, 1e-7 rad,
// 1e-3 N) so that few contact points cross d = 0 within a step (where the elastic foundation's
// slope jumps and neither is a derivative). The previous forward-difference Jacobian
// (calcDifferenceJacobian, steps calcStepSize(i)) is checked against the same reference with the
// 2 % per column that quasi_static_test held it to: its femur-height column is 0.6-0.9 % off at
// the hold's pose (t = -0.05 s), points crossing d = 0 within its 1e-7 m step; the analytic one
// meets 0.1 % there.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <string>

#include "engine/dynamics/integrator.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_equilibrium.hpp"
#include "engine/sim/knee_system.hpp"

namespace tkasim {
namespace {

const std::string kSourceDir = TKASIM_SOURCE_DIR;

Eigen::MatrixXd calcCentralJacobian(KneeEquilibrium& eq, const Eigen::VectorXd& x) {
  const int n = eq.size();
  Eigen::MatrixXd J(n, n);
  for (int i = 0; i < n; ++i) {
    const double h = 0.1 * eq.calcStepSize(i);
    Eigen::VectorXd xp = x, xm = x, rp, rm;
    xp(i) += h;
    xm(i) -= h;
    EXPECT_TRUE(eq.calcResidual(xp, rp));
    EXPECT_TRUE(eq.calcResidual(xm, rm));
    J.col(i) = (rp - rm) / (2 * h);
  }
  return J;
}

void expectClose(const Eigen::MatrixXd& J, const Eigen::MatrixXd& reference, double relative,
                 const std::string& what) {
  for (int i = 0; i < J.cols(); ++i)
    EXPECT_LE((J.col(i) - reference.col(i)).norm(), relative * reference.col(i).norm() + 1e-3)
        << what << ", column " << i << ":\n"
        << J.col(i).transpose() << "\nreference\n"
        << reference.col(i).transpose();
}

// At the states of a dynamic bend (0.2 s hold, 2 s to 100 deg) at t = -0.05, 0.4, 0.8, 1.3 s.
void checkModel(ModelConfig config, const std::string& label) {
  config.activity.settle_s = 0.2;
  config.activity.duration_s = 2.0;
  config.activity.end_flexion_deg = 100;
  const KneeModel model = KneeModel::build(config);
  const Activity activity(config.activity, model.ankle_T);
  KneeSystem system(model, activity);
  const InitialPose pose = findInitialPose(system);
  IntegratorOptions options;
  options.rel_tol = 1e-4;
  options.abs_tol = 1e-6;
  options.max_step = 5e-3;
  auto integrator = makeIntegrator(IntegratorKind::CvodeBdf, system, options);
  Eigen::VectorXd y = pose.y;
  integrator->reset(activity.startTime(), y);
  KneeEquilibrium eq(model, system.calibration());
  eq.setVmShare(model.vm_share_initial);
  KneeData data(model);
  for (double t : {-0.05, 0.4, 0.8, 1.3}) {
    ASSERT_TRUE(integrator->advanceTo(t, y).ok) << label << " at " << t;
    const BodyMotion tibia = activity.calcTibiaMotion(t);
    calcBodyMotions(model, t, tibia, y.data(), data);
    eq.setFlexion(t, data.knee.flexion, tibia);
    const Eigen::VectorXd x = eq.calcUnknowns(y, y(kControlState));
    Eigen::VectorXd r;
    ASSERT_TRUE(eq.calcResidual(x, r));
    Eigen::MatrixXd analytic, difference;
    ASSERT_TRUE(eq.calcJacobian(x, r, analytic));
    ASSERT_TRUE(eq.calcDifferenceJacobian(x, r, difference));
    const Eigen::MatrixXd central = calcCentralJacobian(eq, x);
    const std::string at = label + " at t = " + std::to_string(t) + " s";
    expectClose(analytic, central, 1e-3, "by stages, " + at);
    expectClose(difference, central, 0.02, "forward differences, " + at);
    // not singular: every unknown is held by some residual
    EXPECT_EQ(analytic.colPivHouseholderQr().rank(), eq.size()) << at;
  }
}

TEST(KneeEquilibriumJacobian, DefaultDesignAgreesWithCentralDifferences) {
  checkModel(defaultModelConfig(), "default");
}

TEST(KneeEquilibriumJacobian, MobileBearingAgreesWithCentralDifferences) {
  ModelConfig config = defaultModelConfig();
  config.design.insert.bearing = "mobile";
  checkModel(config, "mobile bearing");
}

TEST(KneeEquilibriumJacobian, DmModelAgreesWithCentralDifferences) {
  checkModel(loadModelFile(kSourceDir + "/studies/models/dm_cr.toml"), "DM");
}

}  // namespace
}  // namespace tkasim
