// Model files: defaults round trip, and bad input named by file, line and key.
#include "engine/model/model_config.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/model/knee_model.hpp"

namespace tkasim {
namespace {

std::string errorOf(const std::string& text) {
  try {
    const ModelConfig c = parseModelText(text, "bad.toml");
    KneeModel::build(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelConfig, DefaultsRoundTripThroughTheirTomlText) {
  const std::string text = formatModelToml(defaultModelConfig(), true);
  const ModelConfig parsed = parseModelText(text, "defaults.toml");
  EXPECT_EQ(formatModelToml(parsed, false), formatModelToml(defaultModelConfig(), false));
  EXPECT_NE(text.find("# sagittal radius, distal arc [mm]"), std::string::npos);
}

TEST(ModelConfig, AFileListsOnlyWhatDiffers) {
  const ModelConfig c = parseModelText("[design.insert]\ntilt_deg = 7\n", "m.toml");
  EXPECT_EQ(c.design.insert.tilt_deg, 7.0);
  EXPECT_EQ(c.design.femur.medial.distal_radius_mm,
            defaultModelConfig().design.femur.medial.distal_radius_mm);
}

TEST(ModelConfig, UnknownKeyNamesFileLineAndKey) {
  const std::string e = errorOf("name = \"x\"\n\n[design.insert]\ntilt_degs = 7\n");
  EXPECT_NE(e.find("bad.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("design.insert.tilt_degs"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(ModelConfig, UnknownKeysSuggestTheClosestKnownOnes) {
  std::string e = errorOf("[design.insert]\ntilt_degs = 7\n");
  EXPECT_NE(e.find("bad.toml:2: key 'design.insert.tilt_degs'"), std::string::npos) << e;
  EXPECT_NE(e.find("(did you mean 'design.insert.tilt_deg'?)"), std::string::npos) << e;
  e = errorOf("[design]\ntilt_deg = 7\n");  // in the wrong section
  EXPECT_NE(e.find("(did you mean 'design.insert.tilt_deg'?)"), std::string::npos) << e;
  e = errorOf("[ligaments.NEW]\nenabld = false\n");  // a field of a new entry
  EXPECT_NE(e.find("(did you mean 'ligaments.NEW.enabled'?)"), std::string::npos) << e;
  e = errorOf(
      "[ligaments.MCLs]\nbundles = [{ origin_mm = [0, 0, 0], insertion_mm = [1, 1, 1], "
      "stifness_N = 3 }]\n");
  EXPECT_NE(e.find("key 'ligaments.MCLs.bundles[0].stifness_N'"), std::string::npos) << e;
  EXPECT_NE(e.find("(did you mean 'stiffness_N'?)"), std::string::npos) << e;
  e = errorOf("[geometry.cloud.\"x\"]\nbody = \"femur\"\n");
  EXPECT_NE(e.find("(did you mean 'clouds'?)"), std::string::npos) << e;
  e = errorOf("[geometry.clouds.\"x\"]\nbody = \"femur\"\npoint_mm = [[0, 0, 0]]\n");
  EXPECT_NE(e.find("bad.toml:3: key 'geometry.clouds.x.point_mm'"), std::string::npos) << e;
  EXPECT_NE(e.find("(did you mean 'points_mm'?)"), std::string::npos) << e;
}

TEST(ModelConfig, AnInconsistentModelIsReportedAtTheLineOfItsKey) {
  std::string e = errorOf("name = \"x\"\n[activity]\nkind = \"rise\"\n\nend_flexion_deg = 100\n");
  EXPECT_NE(e.find("bad.toml:5: key 'activity.end_flexion_deg': a rise needs"), std::string::npos)
      << e;
  e = errorOf("[activity]\nsolver = \"quasi_static\"\ntibia_axial = \"free\"\n");
  EXPECT_NE(e.find("bad.toml:3: key 'activity.tibia_axial': a free tibia"), std::string::npos) << e;
  e = errorOf("[activity]\nkind = \"passive_flexion\"\nstart_flexion_deg = 0\n");
  EXPECT_NE(e.find("bad.toml:1: key 'activity.start_pose': a passive flexion starts seated"),
            std::string::npos)
      << e;  // the default start_pose, "equilibrium", is rejected at the activity's section
  e = errorOf(
      "[activity]\nkind = \"passive_flexion\"\nstart_pose = \"seated\"\nstart_flexion_deg = "
      "90\nend_flexion_deg = 0\n");
  EXPECT_NE(e.find("bad.toml:5: key 'activity.end_flexion_deg': a passive flexion needs"),
            std::string::npos)
      << e;
  e = errorOf("[ligaments.NEW]\norigin_body = \"femur\"\n");  // no bundles: at its section
  EXPECT_NE(e.find("bad.toml:1: key 'ligaments.NEW.bundles'"), std::string::npos) << e;
}

TEST(ModelConfig, LigamentAndContactNamesAreBareKeys) {
  const std::string e = errorOf("[ligaments.\"my ligament\"]\nenabled = false\n");
  EXPECT_NE(e.find("bad.toml:1: key 'ligaments.my ligament': a ligament name is letters"),
            std::string::npos)
      << e;
  const ModelConfig c = parseModelText(
      "[contact.third-pair_2]\nenabled = false\n"
      "cloud = \"femur.medial_condyle\"\n"
      "surface = \"insert.medial_plateau\"\n",
      "m.toml");
  EXPECT_EQ(c.contact.count("third-pair_2"), 1u);
}

TEST(ModelConfig, WrongTypeAndOutOfRangeAreErrors) {
  std::string e = errorOf("[subject]\nbody_mass_kg = \"heavy\"\n");
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
  e = errorOf("[design.femur.medial]\ndistal_radius_mm = -3\n");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("design.femur.medial.distal_radius_mm"), std::string::npos) << e;
  e = errorOf("[design.insert]\nbearing = \"floating\"\n");
  EXPECT_NE(e.find("not allowed"), std::string::npos) << e;
  e = errorOf("[design.insert]\nbearing = \"mobil\"\n");
  EXPECT_NE(e.find("(did you mean 'mobile'?)"), std::string::npos) << e;
  e = errorOf("[design.insert\ntilt_deg = 3\n");
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST(ModelConfig, ContactPairNamingAMissingSurfaceIsAnError) {
  const std::string e = errorOf(
      "[contact.third_condyle]\ncloud = \"femur.medial_condyle\"\nsurface = "
      "\"insert.third_plateau\"\n");
  EXPECT_NE(e.find("missing surface"), std::string::npos) << e;
  EXPECT_NE(e.find("contact.third_condyle.surface"), std::string::npos) << e;
}

TEST(ModelConfig, KeyPathsForStudies) {
  EXPECT_TRUE(isModelKey("design.posterior_cam.post_ap_mm"));
  EXPECT_TRUE(isModelKey("ligaments.MCLs.reference_strain"));
  EXPECT_TRUE(isModelKey("contact.medial_tf.friction"));
  EXPECT_FALSE(isModelKey("design.posterior_cam.post_ap"));
  EXPECT_FALSE(isModelKey("design"));
  toml::table t{{"v", 0.5}};
  EXPECT_EQ(std::get<double>(toModelValue("design.insert.medial.sagittal_conformity", *t.get("v"))),
            0.5);
  toml::table bad{{"v", 5.0}};
  EXPECT_THROW(toModelValue("design.insert.medial.sagittal_conformity", *bad.get("v")), InputError);
}

TEST(ModelConfig, ImportedGeometryRoundTripsAndReplacesGeneratedGeometry) {
  const std::string text =
      "[geometry.surfaces.\"insert.medial_plateau\"]\nbody = \"insert\"\norigin_mm = [0.0, 0.0, "
      "-25.0]\n"
      "rotation_deg = [0.0, 0.0, 0.0]\ndegree = 2\ncentre_mm = [0.0, 0.0]\nscale_mm = [20.0, "
      "15.0]\n"
      "coefficients_mm = [0.0, 0.0, 2.0, 0.0, 0.0, 3.0]\nhull_mm = [[-20.0, -15.0], [20.0, -15.0], "
      "[20.0, 15.0], [-20.0, 15.0]]\n";
  const ModelConfig c = parseModelText(text, "imp.toml");
  ASSERT_EQ(c.geometry.surfaces.size(), 1u);
  const ModelConfig again = parseModelText(formatModelToml(c, false), "again.toml");
  EXPECT_EQ(formatModelToml(again, false), formatModelToml(c, false));
  const KneeModel m = KneeModel::build(c);
  const HeightSurface* s = m.geometry.findSurface("insert.medial_plateau");
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->calcHeight(0.02, 0.0), 0.003, 1e-12);  // 3 mm at s = 1
  // A clockwise hull is rejected with its key.
  std::string bad = text;
  bad.replace(bad.find("hull_mm"), std::string::npos,
              "hull_mm = [[-20.0, -15.0], [-20.0, 15.0], [20.0, 15.0], [20.0, -15.0]]\n");
  const std::string e = errorOf(bad);
  EXPECT_NE(e.find("geometry.surfaces.insert.medial_plateau"), std::string::npos) << e;
}

TEST(ModelConfig, HillHamstringsWithoutHeadsNameTheMissingKey) {
  const std::string e = errorOf("[muscles]\nhamstrings_model = \"hill\"\n");
  EXPECT_NE(e.find("bad.toml:1"), std::string::npos) << e;
  EXPECT_NE(e.find("muscles.bflh.max_isometric_force_N"), std::string::npos) << e;
}

TEST(ModelConfig, BadOriginBodyAndModelNameTheirLineAndKey) {
  std::string e = errorOf("[muscles]\nbflh.origin_body = \"hip\"\n");
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("muscles.bflh.origin_body"), std::string::npos) << e;
  e = errorOf("[muscles]\n\nhamstrings_model = \"hil\"\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
  e = errorOf("[muscles]\nsemiten.optimal_fiber_length_mm = -1\n");
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("muscles.semiten.optimal_fiber_length_mm"), std::string::npos) << e;
}

}  // namespace
}  // namespace tkasim
