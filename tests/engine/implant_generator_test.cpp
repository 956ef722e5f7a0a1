// The parametric generator does what its parameters say.
#include "engine/design/implant_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "engine/model/model_config.hpp"

namespace tkasim {
namespace {
using units::kDeg;
using units::kMm;

DesignParams defaults() {
  return defaultModelConfig().design;
}

Vec3 dwellNormal_I(const ContactGeometry& g, const std::string& name) {
  const HeightSurface* s = g.findSurface(name);
  return s->X_BS().R * s->calcUnitNormal(0, 0);
}

TEST(ImplantGenerator, DefaultDesignHasEveryPosteriorStabilisedSurface) {
  const ContactGeometry g = generateImplant(defaults());
  for (const char* s : {"insert.medial_plateau", "insert.lateral_plateau", "insert.posterior_post",
                        "femur.trochlea"})
    EXPECT_NE(g.findSurface(s), nullptr) << s;
  for (const char* c :
       {"femur.medial_condyle", "femur.lateral_condyle", "femur.posterior_cam", "patella.dome"})
    EXPECT_NE(g.findCloud(c), nullptr) << c;
  EXPECT_EQ(g.findSurface("insert.anterior_post"), nullptr);
  const std::size_t n = g.findCloud("femur.medial_condyle")->size();
  EXPECT_GT(n, 450u);  // "about 550 points per condyle"
  EXPECT_LT(n, 750u);
  for (const SurfaceFitReport& f : g.fits) {  // the trochlear arc, steep at its ends, is hardest
    EXPECT_LT(f.rms_residual_m, 10e-6) << f.surface;
    EXPECT_LT(f.max_residual_m, 20e-6) << f.surface;
  }
}

TEST(ImplantGenerator, TiltTurnsTheDwellPointNormal) {
  DesignParams d = defaults();
  const Vec3 n0 = dwellNormal_I(generateImplant(d), "insert.medial_plateau");
  d.insert.tilt_deg = 7;
  const Vec3 n7 = dwellNormal_I(generateImplant(d), "insert.medial_plateau");
  EXPECT_NEAR(std::acos(n0.dot(n7)) / kDeg, 7.0, 0.05);
  // posterior slope: the normal tips toward anterior (+x), the posterior part is lower
  EXPECT_LT(n7.x(), 0.0) << "tilt about +z rotates the normal from +y toward -x";
}

TEST(ImplantGenerator, PosteriorLipRaisesTheFittedSurfaceThereByItsHeight) {
  DesignParams d = defaults();
  const PlateauParams& p = d.insert.lateral;
  const double uEdge = -0.5 * p.length_ap_mm * kMm - p.dwell_ap_mm * kMm;
  const double h0 = generateImplant(d).findSurface("insert.lateral_plateau")->calcHeight(uEdge, 0);
  EXPECT_NEAR(h0, p.posterior_lip_mm * kMm, 20e-6);
  d.insert.lateral.posterior_lip_mm += 2.0;
  const double h2 = generateImplant(d).findSurface("insert.lateral_plateau")->calcHeight(uEdge, 0);
  EXPECT_NEAR(h2 - h0, 2.0 * kMm, 20e-6);
  // and the dwell point stays where it was
  EXPECT_NEAR(generateImplant(d).findSurface("insert.lateral_plateau")->calcHeight(0, 0), 0.0,
              20e-6);
}

TEST(ImplantGenerator, HalvingTheSpacingQuadruplesPointsAndKeepsTheArea) {
  DesignParams d = defaults();
  const PointCloud c1 = *generateImplant(d).findCloud("femur.lateral_condyle");
  d.femur.cloud_spacing_mm /= 2;
  const PointCloud c2 = *generateImplant(d).findCloud("femur.lateral_condyle");
  EXPECT_NEAR(static_cast<double>(c2.size()) / c1.size(), 4.0, 0.3);
  EXPECT_NEAR(c2.calcTotalArea() / c1.calcTotalArea(), 1.0, 0.01);
  // mean spacing: sqrt(area per point)
  EXPECT_NEAR(std::sqrt(c1.calcTotalArea() / c1.size()) / std::sqrt(c2.calcTotalArea() / c2.size()),
              2.0, 0.1);
}

TEST(ImplantGenerator, ZeroConformityMakesAFlatPlateau) {
  DesignParams d = defaults();
  d.insert.medial.sagittal_conformity = 0;
  d.insert.medial.coronal_conformity = 0;
  d.insert.medial.anterior_lip_mm = 0;
  d.insert.medial.posterior_lip_mm = 0;
  const ContactGeometry geometry = generateImplant(d);  // outlives the surface's pointer
  const HeightSurface* s = geometry.findSurface("insert.medial_plateau");
  ASSERT_NE(s, nullptr);
  for (double u : {-0.015, 0.0, 0.015})
    for (double v : {-0.01, 0.0, 0.01}) EXPECT_NEAR(s->calcHeight(u, v), 0.0, 1e-9);
}

TEST(ImplantGenerator, CondyleProfileIsContinuousWithItsRadii) {
  const CondyleParams c = defaults().femur.medial;
  for (double t : {c.distal_mid_transition_deg, c.mid_posterior_transition_deg}) {
    const Vec2 a = calcCondyleProfilePoint(c, (t - 1e-6) * kDeg),
               b = calcCondyleProfilePoint(c, (t + 1e-6) * kDeg);
    EXPECT_LT((a - b).norm(), 1e-8);
  }
  // distal low point at the origin of F; the distal arc has its radius
  EXPECT_LT(calcCondyleProfilePoint(c, 0).norm(), 1e-12);
  const Vec2 p5 = calcCondyleProfilePoint(c, 5 * kDeg);
  EXPECT_NEAR((p5 - Vec2(0, c.distal_radius_mm * kMm)).norm(), c.distal_radius_mm * kMm, 1e-12);
}

TEST(ImplantGenerator, TrochlearParametersMoveTheGroove) {
  DesignParams d = defaults();
  auto grooveV = [](const HeightSurface& s, double u) {
    double best = 0, hBest = INFINITY;
    for (int i = -400; i <= 400; ++i) {
      const double v = i * 0.05e-3;
      if (s.calcHeight(u, v) < hBest) {
        hBest = s.calcHeight(u, v);
        best = v;
      }
    }
    return best;
  };
  const double uSup =
      -0.8 * d.trochlea.groove_radius_mm * kMm * std::sin(d.trochlea.extent_deg * kDeg);
  const double v0 = grooveV(*generateImplant(d).findSurface("femur.trochlea"), uSup);
  d.trochlea.superior_ml_shift_mm = -5;  // medial shift of the superior part
  const double v1 = grooveV(*generateImplant(d).findSurface("femur.trochlea"), uSup);
  EXPECT_NEAR(v1 - v0, -5e-3 * 0.8, 0.4e-3);
}

TEST(ImplantGenerator, BadParametersAreClearErrors) {
  DesignParams d = defaults();
  d.femur.medial.distal_mid_transition_deg = 90;  // after the mid/posterior transition
  try {
    generateImplant(d);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("design.femur.medial"), std::string::npos) << e.what();
  }
  d = defaults();
  d.insert.lateral.sagittal_conformity = 0.98;  // plateau radius below the plateau's length
  d.femur.lateral.distal_radius_mm = 15;
  EXPECT_THROW(generateImplant(d), InputError);
}

}  // namespace
}  // namespace tkasim
