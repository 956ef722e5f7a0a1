// studies/models/dm_cr.toml, the DM cruciate-retaining implant that scripts/build_dm_model
// generates: it loads (loadModelFile) and builds (KneeModel::build) as a CR model with its PCL,
// its contact pairs use the imported geometry, the starting pose seats both condyles and the
// patella, the committed file is what the script makes today, and scripts/preview_geometry.py
// draws it (no run of the simulation here: DM's runs are studied elsewhere).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "engine/model/knee_model.hpp"
#include "engine/model/model_config.hpp"
#include "engine/sim/activity.hpp"
#include "engine/sim/initial_pose.hpp"
#include "engine/sim/knee_system.hpp"
#include "tests/engine/mesh_test_meshes.hpp"

namespace tkasim {
namespace {

const std::string kModel = std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_cr.toml";

// A shell command from its parts (a stream, not string concatenation: GCC 12's -Wrestrict
// false positive).
std::string join(std::initializer_list<std::string> parts) {
  std::ostringstream out;
  for (const std::string& p : parts) out << p;
  return out.str();
}

TEST(DmModel, LoadsAndBuildsAsACruciateRetainingModel) {
  const ModelConfig config = loadModelFile(kModel);
  EXPECT_EQ(config.name, "dm_cr");
  EXPECT_EQ(config.ligament_set, "pcr");
  EXPECT_FALSE(config.design.posterior_cam.enabled);
  EXPECT_EQ(config.activity.kind, "deep_knee_bend");
  EXPECT_GE(config.activity.end_flexion_deg, 110);
  const KneeModel model = KneeModel::build(config);

  // Imported geometry replaces the generated surfaces and clouds of the same names.
  for (const char* s : {"insert.medial_plateau", "insert.lateral_plateau", "femur.trochlea"}) {
    ASSERT_EQ(config.geometry.surfaces.count(s), 1u) << s;
    const HeightSurface* surface = model.geometry.findSurface(s);
    ASSERT_NE(surface, nullptr) << s;
    EXPECT_EQ(surface->height().degree(), config.geometry.surfaces.at(s).degree) << s;
  }
  // The imported cloud as it is in the file, in SI.
  auto isImported = [&](const PointCloud& cloud) {
    const auto it = config.geometry.clouds.find(cloud.name);
    if (it == config.geometry.clouds.end() || it->second.points_mm.size() != cloud.size())
      return false;
    for (std::size_t k = 0; k < cloud.size(); ++k)
      for (int i = 0; i < 3; ++i)
        if (cloud.p_B[k](i) != it->second.points_mm[k][static_cast<std::size_t>(i)] * 1e-3)
          return false;
    return true;
  };
  for (const char* c : {"femur.medial_condyle", "femur.lateral_condyle", "patella.dome"}) {
    ASSERT_NE(model.geometry.findCloud(c), nullptr) << c;
    EXPECT_TRUE(isImported(*model.geometry.findCloud(c))) << c;
  }
  for (const char* c : {"femur.medial_condyle", "femur.lateral_condyle"}) {  // about 550 each
    EXPECT_GT(model.geometry.findCloud(c)->size(), 480u) << c;
    EXPECT_LT(model.geometry.findCloud(c)->size(), 640u) << c;
  }
  std::set<std::string> pairs;
  for (const ContactPairModel& p : model.contact_pairs) {
    pairs.insert(p.name);
    EXPECT_TRUE(isImported(*p.cloud)) << p.name;
  }
  EXPECT_EQ(pairs, (std::set<std::string>{"lateral_tf", "medial_tf", "patellofemoral"}));

  // The PCL is there, with DM's bundles and reference strains (engine/MODEL.md section 9).
  std::set<std::string> ligaments;
  for (const LigamentModel& l : model.ligaments) ligaments.insert(l.name);
  for (const char* l :
       {"PCLal", "PCLpm", "MCLs", "MCLd", "LCL", "PT", "MPFL", "LPFL", "pCAP", "pMC", "PFL"})
    EXPECT_EQ(ligaments.count(l), 1u) << l;
  EXPECT_EQ(config.ligaments.at("PCLal").bundles.size(), 2u);
  EXPECT_NEAR(config.ligaments.at("PCLal").bundles[0].stiffness_N +
                  config.ligaments.at("PCLal").bundles[1].stiffness_N,
              5700, 1e-6);
  EXPECT_EQ(config.ligaments.at("PCLpm").reference_strain, -0.06);
  EXPECT_TRUE(config.ligaments.at("MCLs").wrap);
}

TEST(DmModel, StartingPoseSeatsTheCondylesAndThePatella) {
  const ModelConfig config = loadModelFile(kModel);
  const KneeModel model = KneeModel::build(config);
  const Activity activity(config.activity, model.ankle_T);
  KneeSystem system(model, activity);
  const InitialPose pose = findInitialPose(system);
  std::printf("starting gaps: medial %.4f mm, lateral %.4f mm, patella %.4f mm\n",
              1e3 * pose.medial_gap_m, 1e3 * pose.lateral_gap_m, 1e3 * pose.patella_gap_m);
  EXPECT_LT(std::abs(pose.medial_gap_m), 0.01e-3);
  EXPECT_LT(std::abs(pose.lateral_gap_m), 0.01e-3);
  EXPECT_LT(std::abs(pose.patella_gap_m), 0.01e-3);
  // The femur sits on the insert: its frame F near T's origin (F's origin is the point of the
  // femoral component that dm.osim's model pose puts over T's origin, at the height of the
  // distal low points; T is midway between the dwell points).
  const BodyMotion tibia = activity.calcTibiaMotion(activity.startTime());
  const Pose X_TF = tibia.X_WB.inverse() * calcFemurMotion(model, pose.y.data()).X_WB;
  EXPECT_LT(X_TF.p.norm(), 3e-3);
  std::vector<double> ydot(static_cast<std::size_t>(pose.y.size()));
  ASSERT_TRUE(system.calcDerivative(activity.startTime(), pose.y.data(), ydot.data()));
  for (double v : ydot) ASSERT_TRUE(std::isfinite(v));
}

// studies/models/dm_cr_fibres.toml (scripts/build_dm_model --bundles fibres): dm_cr.toml's
// geometry with every dm.osim fibre between two mapped bones its own bundle, at the fibre's
// stiffness, each ligament's fibres as many as ligaments.csv lists.
TEST(DmModel, FibreModelHasOneBundlePerFibreOfDmOsim) {
  const ModelConfig grouped = loadModelFile(kModel);
  const ModelConfig fibres =
      loadModelFile(std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_cr_fibres.toml");
  std::map<std::string, std::vector<double>> csv;  // ligament -> fibre stiffness [N]
  std::ifstream in(std::string(TKASIM_SOURCE_DIR) + "/studies/models/dm_tka/ligaments.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f[7] == "pelvis") continue;  // the iliotibial band, not between two mapped bones
    std::string name = f[0];
    while (!name.empty() && std::isdigit(static_cast<unsigned char>(name.back()))) name.pop_back();
    if (name == "mPFL") name = "MPFL";
    if (name == "lPFL") name = "LPFL";
    csv[name].push_back(std::stod(f[1]));
  }
  ASSERT_EQ(csv.size(), 11u);
  std::size_t total = 0;
  for (const auto& [name, k] : csv) {
    const LigamentParams& l = fibres.ligaments.at(name);
    ASSERT_EQ(l.bundles.size(), k.size()) << name;
    for (std::size_t i = 0; i < k.size(); ++i)
      EXPECT_NEAR(l.bundles[i].stiffness_N, k[i], 0.05) << name;  // written to 0.1 N
    EXPECT_EQ(l.reference_strain, grouped.ligaments.at(name).reference_strain) << name;
    total += k.size();
  }
  EXPECT_EQ(total, 148u);  // dm.osim's 149 fibres but the iliotibial band
  EXPECT_EQ(fibres.geometry.surfaces.size(), grouped.geometry.surfaces.size());
  for (const auto& [name, s] : grouped.geometry.surfaces)
    EXPECT_EQ(fibres.geometry.surfaces.at(name).coefficients_mm, s.coefficients_mm) << name;
}

// The committed model is what scripts/build_dm_model makes with this build's tkasim: same
// geometry (to 1e-9 relative; the file holds shortest round-trip doubles) and ligaments.
TEST(DmModel, CommittedFileIsCurrent) {
  const std::filesystem::path tkasim =
      std::filesystem::path(TKASIM_BINARY_DIR) / "study" / "tkasim";
  ASSERT_TRUE(std::filesystem::exists(tkasim)) << tkasim;
  const std::filesystem::path dir = test::makeTempDir("dm_model");
  const std::filesystem::path fresh = dir / "dm_cr.toml";
  const std::string command =
      join({"'", TKASIM_SOURCE_DIR, "/scripts/build_dm_model' --tkasim '", tkasim.string(),
            "' --output '", fresh.string(), "' > '", (dir / "log").string(), "' 2>&1"});
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << (dir / "log");
  const ModelConfig a = loadModelFile(kModel), b = loadModelFile(fresh.string());
  ASSERT_EQ(a.geometry.surfaces.size(), b.geometry.surfaces.size());
  auto near = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x));
  };
  for (const auto& [name, s] : a.geometry.surfaces) {
    const ImportedSurface& t = b.geometry.surfaces.at(name);
    ASSERT_EQ(s.degree, t.degree) << name;
    ASSERT_EQ(s.coefficients_mm.size(), t.coefficients_mm.size()) << name;
    for (std::size_t k = 0; k < s.coefficients_mm.size(); ++k)
      ASSERT_TRUE(near(s.coefficients_mm[k], t.coefficients_mm[k])) << name << " coefficient " << k;
    ASSERT_EQ(s.hull_mm.size(), t.hull_mm.size()) << name;
    for (int i = 0; i < 3; ++i)
      ASSERT_TRUE(
          near(s.origin_mm[static_cast<std::size_t>(i)], t.origin_mm[static_cast<std::size_t>(i)]));
  }
  ASSERT_EQ(a.geometry.clouds.size(), b.geometry.clouds.size());
  for (const auto& [name, c] : a.geometry.clouds) {
    const ImportedCloud& d = b.geometry.clouds.at(name);
    ASSERT_EQ(c.points_mm.size(), d.points_mm.size())
        << name << ": regenerate with scripts/build_dm_model";
    for (std::size_t k = 0; k < c.points_mm.size(); ++k)
      for (std::size_t i = 0; i < 3; ++i)
        ASSERT_NEAR(c.points_mm[k][i], d.points_mm[k][i], 2e-4) << name;
  }
  ASSERT_EQ(a.ligaments.size(), b.ligaments.size());
  for (const auto& [name, l] : a.ligaments) {
    const LigamentParams& m = b.ligaments.at(name);
    ASSERT_EQ(l.bundles.size(), m.bundles.size()) << name;
    for (std::size_t k = 0; k < l.bundles.size(); ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        ASSERT_EQ(l.bundles[k].origin_mm[i], m.bundles[k].origin_mm[i]) << name;
        ASSERT_EQ(l.bundles[k].insertion_mm[i], m.bundles[k].insertion_mm[i]) << name;
      }
    ASSERT_EQ(l.reference_strain, m.reference_strain) << name;
  }
  std::filesystem::remove_all(dir);
}

// scripts/preview_geometry.py draws the model's geometry as a PNG and fails with a message (exit
// 1) on a model without geometry. scripts/setup installs matplotlib and numpy: without them
// this is a failure of set-up, not a skip.
TEST(DmModel, PreviewDrawsThePng) {
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1"), 0)
      << "/usr/bin/python3 has no numpy/matplotlib: run scripts/setup";
  const std::filesystem::path dir = test::makeTempDir("dm_preview");
  const std::string script =
      join({"/usr/bin/python3 '", TKASIM_SOURCE_DIR, "/scripts/preview_geometry.py' "});
  const std::filesystem::path png = dir / "dm_cr.png";
  ASSERT_EQ(
      std::system(join({script, "'", kModel, "' -o '", png.string(), "' > /dev/null"}).c_str()), 0);
  std::ifstream in(png, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(png), 50000u);  // six panels, not an empty figure
  std::ofstream(dir / "bare.toml") << "name = \"bare\"\n";
  const std::string bare =
      join({script, "'", (dir / "bare.toml").string(), "' -o '", (dir / "bare.png").string(),
            "' 2> '", (dir / "err").string(), "'"});
  const int status = std::system(bare.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1);
  std::ifstream err(dir / "err");
  const std::string message((std::istreambuf_iterator<char>(err)),
                            std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("no [geometry.surfaces] or [geometry.clouds] sections"), std::string::npos)
      << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "bare.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tkasim
