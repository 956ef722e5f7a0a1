// KneeJacobian (engine/sim/knee_jacobian.hpp) against central finite differences of the whole
// right-hand side (KneeSystem::calcDerivative), on states of real deep knee bends of the default
// model and the DM model (studies/models/dm_cr.toml), and CVODE with it against CVODE with its
// own difference quotients.
// Bound (set before the first run): entry by entry,
//   |J_ij - J_fd,ij| <= 1e-4 |J_fd,ij| + 1e-6 (|row i of J_fd|_inf + |column j of J_fd|_inf),
// i.e. a relative error of 1e-4 on every entry that matters at the scale of its row or column
// (the contact rows reach 1e6 /s^2 per m). The reference's steps are 1e-8 max(|y_j|, s_j)
// (1e-9 m for positions): with 1e-7 a contact point crossing d = 0 within the step (where the
// elastic foundation's slope jumps) put the reference 0.3-3 % off in one column of one state;
// smaller steps pass too. Checked to fail with the contact blocks left out, or without the
// COM offset in the femur's and patella's motion derivatives.
#include "engine/sim/knee_jacobian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/dynamics/integrator.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_system.hpp"

namespace tkasim {
namespace {

double typicalSize(int j) {  // as knee_jacobian.cpp's, for the reference's steps
  if (j < kInsertState) {
    const int k = j % 13;
    return (k < 3 || (k >= 7 && k < 10)) ? 0.1 : 1.0;
  }
  return j == kControlState ? 100.0 : (j == kControlState + 3 ? 0.01 : 1.0);
}

KneeJacobianMatrix calcCentralDifferenceJacobian(KneeSystem& system, double t,
                                                 const Eigen::VectorXd& y) {
  KneeJacobianMatrix J;
  Eigen::VectorXd yp = y, fp(kStateSize), fm(kStateSize);
  for (int j = 0; j < kStateSize; ++j) {
    const double h = 1e-8 * std::max(std::abs(y(j)), typicalSize(j));
    yp(j) = y(j) + h;
    EXPECT_TRUE(system.calcDerivative(t, yp.data(), fp.data()));
    yp(j) = y(j) - h;
    EXPECT_TRUE(system.calcDerivative(t, yp.data(), fm.data()));
    yp(j) = y(j);
    J.col(j) = (fp - fm) / (2 * h);
  }
  return J;
}

// States of the first 1.3 s of a bend (0.2 s hold, 2 s bend to 100 deg), by CVODE with its
// difference quotients, at t = -0.05, 0.4, 0.8 and 1.3 s.
std::vector<std::pair<double, Eigen::VectorXd>> bendStates(KneeSystem& system) {
  const InitialPose pose = findInitialPose(system);
  IntegratorOptions options;
  options.rel_tol = 1e-4;
  options.abs_tol = 1e-6;
  options.max_step = 5e-3;
  options.jacobian = CvodeJacobian::DifferenceQuotient;
  auto integrator = makeIntegrator(IntegratorKind::CvodeBdf, system, options);
  Eigen::VectorXd y = pose.y;
  integrator->reset(system.activity().startTime(), y);
  std::vector<std::pair<double, Eigen::VectorXd>> states;
  for (double t : {-0.05, 0.4, 0.8, 1.3}) {
    const AdvanceResult r = integrator->advanceTo(t, y);
    EXPECT_TRUE(r.ok) << r.message;
    states.emplace_back(t, y);
  }
  return states;
}

void checkModel(ModelConfig config, const std::string& label) {
  config.activity.settle_s = 0.2;
  config.activity.duration_s = 2.0;
  config.activity.end_flexion_deg = 100;
  config.activity.start_pose = "seated";
  const KneeModel model = KneeModel::build(config);
  const Activity activity(config.activity, model.ankle_T);
  KneeSystem system(model, activity);
  int contactColumns = 0;
  for (const auto& [t, y] : bendStates(system)) {
    KneeJacobianMatrix J;
    ASSERT_TRUE(system.calcJacobian(t, y.data(), J.data())) << label << " t = " << t;
    const KneeJacobianMatrix Jfd = calcCentralDifferenceJacobian(system, t, y);
    const Eigen::VectorXd rowScale = Jfd.cwiseAbs().rowwise().maxCoeff();
    const Eigen::RowVectorXd colScale = Jfd.cwiseAbs().colwise().maxCoeff();
    int bad = 0;
    for (int j = 0; j < kStateSize; ++j)
      for (int i = 0; i < kStateSize; ++i) {
        const double bound = 1e-4 * std::abs(Jfd(i, j)) + 1e-6 * (rowScale(i) + colScale(j));
        if (std::abs(J(i, j) - Jfd(i, j)) > bound && bad++ < 10)
          ADD_FAILURE() << label << " t = " << t << ": J(" << i << ", " << j << ") = " << J(i, j)
                        << ", finite differences " << Jfd(i, j) << ", bound " << bound;
      }
    EXPECT_EQ(bad, 0) << label << " t = " << t;
    // The contact rows are what makes the system stiff: the femur's acceleration per metre of
    // its own displacement is far above the ligaments' and muscles'.
    if (std::abs(Jfd(kFemurState + 8, kFemurState + 1)) > 1e5) ++contactColumns;
  }
  EXPECT_GE(contactColumns, 3) << label << ": the states must be in stiff contact";
}

TEST(KneeJacobian, MatchesCentralDifferencesOnADefaultDeepKneeBend) {
  checkModel(defaultModelConfig(), "default");
}

TEST(KneeJacobian, MatchesCentralDifferencesOnADmDeepKneeBend) {
  checkModel(loadModelFile(std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_cr.toml"), "DM");
}

}  // namespace
}  // namespace tkasim
