// Stage 4 (knee_stages.hpp): the quadriceps heads and the hamstrings on the bodies.
#include "engine/model/cylinder_wrap.hpp"
#include "tests/engine/stages/seated_knee.hpp"

namespace tkasim {
namespace {

constexpr MuscleDrive kDrive{1500.0, 0.4};

TEST(MuscleForces, NewtonsThirdLawHoldsForTheStage) {
  test::SeatedKnee knee;
  KneeData& d = knee.calcMotions();
  calcMuscleForces(knee.model, kDrive, d);
  test::expectNewtonsThirdLaw(d, BodyId::Patella, 0.5 * kDrive.quadriceps_force);
  EXPECT_NE(d.wrenchOf(BodyId::Tibia).force_W, Vec3::Zero());  // the hamstrings
}

TEST(MuscleForces, RecordsTheDriveAndTheHeads) {
  test::SeatedKnee knee;
  KneeData& d = knee.calcMotions();
  calcMuscleForces(knee.model, kDrive, d);
  const QuadricepsSplit s =
      splitQuadricepsForce(kDrive.quadriceps_force, kDrive.vm_share, knee.model.rf_vi_share);
  EXPECT_EQ(d.quadriceps.vm, s.vm);
  EXPECT_EQ(d.quadriceps.vl, s.vl);
  EXPECT_EQ(d.quadriceps.rf_vi, s.rf_vi);
  EXPECT_EQ(d.drive.quadriceps_force, kDrive.quadriceps_force);
  EXPECT_EQ(d.hamstrings_force, knee.model.hamstrings_force);
}

TEST(MuscleForces, NoDriveLeavesOnlyTheHamstrings) {
  test::SeatedKnee knee;
  KneeData& d = knee.calcMotions();
  calcMuscleForces(knee.model, MuscleDrive{0.0, 0.4}, d);
  EXPECT_EQ(d.wrenchOf(BodyId::Patella).force_W, Vec3::Zero());
  EXPECT_NEAR(d.wrenchOf(BodyId::Femur).force_W.norm(), knee.model.hamstrings_force, 1e-9);
}

// With the wrap weight 0 (straight heads) or 1 (over the cylinder), the load on the patella is
// -sum_h T_h dL_h/dx: the heads' tensions times the gradient of their path lengths.
void checkPatellaLoadIsTheLengthGradient(double wrap_onset_rad) {
  test::SeatedKnee knee;
  knee.model.quad_wrap_onset = wrap_onset_rad;
  const Eigen::VectorXd y = knee.pose.y;
  KneeData& d = knee.calcMotions(y);
  calcMuscleForces(knee.model, kDrive, d);
  const KneeModel& m = knee.model;
  const bool wrapped =
      calcQuadricepsWrapWeight(d.knee.flexion, m.quad_wrap_onset, m.quad_wrap_blend) == 1.0;
  const std::pair<const MuscleLine*, double> heads[] = {
      {&m.vm, d.quadriceps.vm}, {&m.vl, d.quadriceps.vl}, {&m.rf_vi, d.quadriceps.rf_vi}};
  auto work = [&](const Eigen::VectorXd& x) {  // sum T L
    const Pose X_WF = calcFemurMotion(m, x.data()).X_WB;
    const Pose X_WP = calcPatellaMotion(m, x.data()).X_WB;
    double sum = 0;
    for (const auto& [line, T] : heads) {
      const Vec3 O = X_WF * line->origin_F, I = X_WP * line->insertion_B;
      const double L = wrapped ? calcCylinderPath(O, I, X_WF * m.quad_wrap_centre_F,
                                                  X_WF.R * Vec3::UnitZ(), m.quad_wrap_radius)
                                     .length
                               : (O - I).norm();
      sum += T * L;
    }
    return sum;
  };
  const auto [dp, dtheta] = test::calcBodyGradient(m, y, kPatellaState, work);
  const BodyWrench& w = d.wrenchOf(BodyId::Patella);
  EXPECT_LT((w.force_W + dp).norm(), 1e-6 * kDrive.quadriceps_force)
      << w.force_W.transpose() << " vs " << -dp.transpose();
  EXPECT_LT((w.torque_W + dtheta).norm(), 1e-6 * kDrive.quadriceps_force)
      << w.torque_W.transpose() << " vs " << -dtheta.transpose();
}

TEST(MuscleForces, StraightHeadsPullThePatellaDownTheirLengthGradient) {
  checkPatellaLoadIsTheLengthGradient(2.0);  // onset far beyond the pose: weight 0
}

TEST(MuscleForces, WrappedHeadsPullThePatellaDownTheirLengthGradient) {
  checkPatellaLoadIsTheLengthGradient(-2.0);  // onset far below: weight 1
}

// The default model with Hill hamstrings: four like heads along the default hamstrings line,
// their fibres near optimal length (L about 395 mm = 290 mm tendon + 100 mm fibre, 10 deg).
ModelConfig makeHillConfig(const std::string& origin_body) {
  ModelConfig c = defaultModelConfig();
  c.muscles.hamstrings_model = "hill";
  c.muscles.hill_activation = 0.5;
  for (HillMuscleParams* h :
       {&c.muscles.bflh, &c.muscles.bfsh, &c.muscles.semimem, &c.muscles.semiten}) {
    *h = {{-30, 350, 0}, origin_body, {-25, -40, 0}, 5, 700, 100, 290, 10};
  }
  return c;
}

TEST(MuscleForces, HillHeadsPullAlongTheirLinesEqualAndOpposite) {
  test::SeatedKnee knee(makeHillConfig("femur"));
  ASSERT_EQ(knee.model.hill_heads.size(), 4u);
  KneeData& d = knee.calcMotions();
  calcMuscleForces(knee.model, MuscleDrive{0.0, 0.4}, d);
  const KneeModel::HillHead& head = knee.model.hill_heads[0];
  const Vec3 O = d.femur.X_WB * head.line.origin_F, I = d.tibia.X_WB * head.line.insertion_B;
  const double each = head.muscle.calcState((O - I).norm() + 0.005, 0.5).force;
  EXPECT_GT(each, 100.0);
  EXPECT_NEAR(d.hamstrings_force, 4 * each, 1e-9 * each);
  const Vec3 onTibia = d.wrenchOf(BodyId::Tibia).force_W;
  EXPECT_NEAR(onTibia.norm(), 4 * each, 1e-9 * each);
  EXPECT_LT((onTibia.normalized() - (O - I).normalized()).norm(), 1e-12);  // towards the origin
  test::expectNewtonsThirdLaw(d, BodyId::Tibia, 100.0);
}

// The femur's load from the heads is -sum_h F_h dL_h/dx under its rigid moves (F_h held), for
// an origin on the femur and for one on the upright pelvis that follows the femoral head.
void checkFemurLoadIsTheLengthGradient(const std::string& origin_body) {
  test::SeatedKnee knee(makeHillConfig(origin_body));
  const KneeModel& m = knee.model;
  const Eigen::VectorXd y = knee.pose.y;
  KneeData& d = knee.calcMotions(y);
  calcMuscleForces(m, MuscleDrive{0.0, 0.4}, d);
  const double F = d.hamstrings_force / 4;  // like heads
  auto work = [&](const Eigen::VectorXd& x) {
    const Pose X_WF = calcFemurMotion(m, x.data()).X_WB;
    double sum = 0;
    for (const KneeModel::HillHead& h : m.hill_heads) {
      const Vec3 O = h.origin_on_pelvis ? Vec3(X_WF * m.hip_F + (h.line.origin_F - m.hip_F))
                                        : Vec3(X_WF * h.line.origin_F);
      sum += F * (O - d.tibia.X_WB * h.line.insertion_B).norm();
    }
    return sum;
  };
  const auto [dp, dtheta] = test::calcBodyGradient(m, y, kFemurState, work);
  const BodyWrench& w = d.wrenchOf(BodyId::Femur);
  EXPECT_GT(F, 100.0);
  EXPECT_LT((w.force_W + dp).norm(), 1e-6 * F)
      << w.force_W.transpose() << " vs " << -dp.transpose();
  EXPECT_LT((w.torque_W + dtheta).norm(), 1e-6 * F)
      << w.torque_W.transpose() << " vs " << -dtheta.transpose();
}

TEST(MuscleForces, HillHeadsOnTheFemurPullItDownTheirLengthGradient) {
  checkFemurLoadIsTheLengthGradient("femur");
}

TEST(MuscleForces, HillHeadsOnThePelvisPullTheFemurDownTheirLengthGradient) {
  checkFemurLoadIsTheLengthGradient("pelvis");
}

TEST(MuscleForces, PelvicHillHeadsLoadTheFemurAtTheHipCentre) {
  test::SeatedKnee knee(makeHillConfig("pelvis"));
  KneeData& d = knee.calcMotions();
  calcMuscleForces(knee.model, MuscleDrive{0.0, 0.4}, d);
  const BodyWrench& w = d.wrenchOf(BodyId::Femur);
  const Vec3 hip_W = d.femur.X_WB * knee.model.hip_F;
  // torque about the femur's origin = (hip - origin) x F: no moment about the hip centre
  EXPECT_LT((w.torque_W - (hip_W - d.femur.X_WB.p).cross(w.force_W)).norm(),
            1e-9 * w.force_W.norm());
  EXPECT_LT((w.force_W + d.wrenchOf(BodyId::Tibia).force_W).norm(), 1e-9 * w.force_W.norm());
}

}  // namespace
}  // namespace tkasim
