// Hill-type muscles (engine/model/muscle_curves.hpp, muscle_hill.hpp): Millard's curves against
// their defining points and slopes, the muscle's tendon force against its closed form.
#include "engine/model/muscle_hill.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {

// dy/dx by central differences.
double calcSlopeFd(const SegmentedQuinticCurve& c, double x, double h = 1e-6) {
  return (c.value(x + h) - c.value(x - h)) / (2 * h);
}

TEST(QuinticCorner, PassesThroughItsEndsAlongTheirSlopes) {
  const SegmentedQuinticCurve c({makeQuinticCorner(1.0, 0.0, 0.0, 1.04, 1.0, 43.0, 0.75)});
  EXPECT_NEAR(c.value(1.0), 0.0, 1e-14);
  EXPECT_NEAR(c.value(1.04), 1.0, 1e-14);
  EXPECT_NEAR(c.slope(1.0 + 1e-9), 0.0, 1e-5);
  EXPECT_NEAR(c.slope(1.04 - 1e-9), 43.0, 1e-4);
  EXPECT_NEAR(c.value(1.05), 1.0 + 43.0 * 0.01, 1e-12);  // continues along the end tangent
}

TEST(QuinticCorner, RejectsEndsThatMakeAnSCurve) {
  EXPECT_THROW(makeQuinticCorner(0.0, 0.0, 10.0, 1.0, 1.0, 10.1, 0.5), InputError);
}

TEST(ActiveForceLength, IsOneAtOptimalLengthAndItsMaximum) {
  const SegmentedQuinticCurve c = makeActiveForceLengthCurve(0.0);
  EXPECT_NEAR(c.value(1.0), 1.0, 1e-12);
  EXPECT_NEAR(c.slope(1.0), 0.0, 1e-9);
  for (double x = 0.3; x < 2.0; x += 0.001) EXPECT_LE(c.value(x), 1.0 + 1e-12) << x;
}

TEST(ActiveForceLength, IsTheFloorOutsideItsActiveRange) {
  const SegmentedQuinticCurve none = makeActiveForceLengthCurve(0.0);
  const SegmentedQuinticCurve floor = makeActiveForceLengthCurve(0.1);  // OpenSim's default
  for (double x : {0.2, 0.4441, 1.8123, 2.5}) {
    EXPECT_NEAR(none.value(x), 0.0, 1e-14) << x;
    EXPECT_NEAR(floor.value(x), 0.1, 1e-14) << x;
  }
  // the ascending limb: shallow slope 0.8616 near the transition, steeper below it
  EXPECT_GT(none.value(0.73), 0.6);
  EXPECT_LT(none.value(0.73), 0.8);
  EXPECT_LT(none.value(0.5), 0.1);
}

TEST(ActiveForceLength, SlopeIsTheDerivativeOfTheValue) {
  const SegmentedQuinticCurve c = makeActiveForceLengthCurve(0.0);
  for (double x = 0.46; x < 1.8; x += 0.037) EXPECT_NEAR(c.slope(x), calcSlopeFd(c, x), 1e-5) << x;
}

TEST(PassiveForceLength, IsZeroUpToOptimalLengthAndOneAtSeventyPercentStrain) {
  const SegmentedQuinticCurve c = makePassiveForceLengthCurve();
  for (double x : {0.3, 0.8, 1.0}) EXPECT_EQ(c.value(x), 0.0) << x;
  EXPECT_NEAR(c.value(1.7), 1.0, 1e-12);
  EXPECT_NEAR(c.slope(1.7 - 1e-9), 2 / 0.7, 1e-5);
  EXPECT_NEAR(c.value(1.8), 1.0 + 0.1 * 2 / 0.7, 1e-12);
  double previous = 0;
  for (double x = 1.0; x < 1.8; x += 0.01) {
    EXPECT_GE(c.value(x), previous) << x;
    previous = c.value(x);
  }
  for (double x = 1.01; x < 1.7; x += 0.05) EXPECT_NEAR(c.slope(x), calcSlopeFd(c, x), 1e-5) << x;
}

// dm.osim's biceps femoris long head.
const HillMuscleParameters kBflh{705.2, 0.10919, 0.36022, 0.20210912738, 0.0};

TEST(HillMuscle, AtOptimalFibreLengthPullsActivationTimesMaxAlongItsPennation) {
  const HillMuscle m(kBflh);
  const double L =
      kBflh.tendon_slack_length + kBflh.optimal_fiber_length * std::cos(kBflh.pennation_at_optimal);
  const HillMuscleState s = m.calcState(L, 0.3);
  EXPECT_NEAR(s.fiber_length_norm, 1.0, 1e-12);
  EXPECT_NEAR(s.cos_pennation, std::cos(kBflh.pennation_at_optimal), 1e-12);
  EXPECT_NEAR(s.force, 0.3 * 705.2 * std::cos(kBflh.pennation_at_optimal), 1e-9);
}

TEST(HillMuscle, PassiveOnlyBeyondOptimalLength) {
  const HillMuscle m(kBflh);
  const double atOptimal =
      kBflh.tendon_slack_length + kBflh.optimal_fiber_length * std::cos(kBflh.pennation_at_optimal);
  EXPECT_EQ(m.calcState(atOptimal - 0.01, 0.0).force, 0.0);
  EXPECT_EQ(m.calcState(kBflh.tendon_slack_length - 0.01, 1.0).force, 0.0);  // below slack
  EXPECT_GT(m.calcState(atOptimal + 0.02, 0.0).force, 0.0);
}

TEST(HillMuscle, ShortFibresGiveNoActiveForce) {
  // fibres at 0.47 of optimal (biceps femoris in JAM's passive flexion at 90 deg): the floor
  const HillMuscle m(kBflh);
  const double h = kBflh.optimal_fiber_length * std::sin(kBflh.pennation_at_optimal);
  const double lm = 0.44 * kBflh.optimal_fiber_length;
  const double L = kBflh.tendon_slack_length + std::sqrt(lm * lm - h * h);
  const HillMuscleState s = m.calcState(L, 1.0);
  EXPECT_NEAR(s.fiber_length_norm, 0.44, 1e-12);
  EXPECT_EQ(s.force, 0.0);
}

TEST(HillMuscle, RejectsParametersWithoutForceOrFibre) {
  EXPECT_THROW(HillMuscle({0.0, 0.1, 0.3, 0.2, 0.0}), InputError);
  EXPECT_THROW(HillMuscle({700.0, 0.0, 0.3, 0.2, 0.0}), InputError);
}

}  // namespace
}  // namespace tkasim
