// The DM pipeline end to end on the DM meshes (studies/models/dm_tka): scripts/build_dm_model
// makes the DM model with this build's tkasim, with sparse clouds (3.4 mm, about 140 points per
// condyle, --variant sparse=3.4) in its contact pairs, and that reduced-density model performs the
// full deep knee bend: it completes, reaches deep flexion, keeps both condyles loaded (no
// lift-off) and its forces are in the plausibility envelope. Against the committed model (1.6 mm
// clouds) its peak forces agree within a few per cent and its condyle AP curves within a fraction
// of a millimetre (area-weighted clouds, engine/MODEL.md section 3; the full sweep is
// studies/dm_cloud_density.toml). The AP curves are measured on the 1.6 mm clouds in both runs,
// as in the study: the lowest-point measure of a 3.4 mm cloud itself is off by millimetres.
// Also: studies/models/dm_cr_density.toml is dm_cr.toml with extra clouds of the advertised sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/model/model_config.hpp"
#include "engine/sim/simulate.hpp"
#include "tests/engine/mesh_test_meshes.hpp"
#include "tests/support/run_series.hpp"

namespace tkasim {
namespace {

const std::string kSource = TKASIM_SOURCE_DIR;

using test::series;

// Samples of the activity (time >= 0) up to maximum flexion.
struct Bend {
  std::vector<double> flexion, medial_ap, lateral_ap, medial_N, lateral_N, total_N, pf_N;
};

Bend bendOf(const RunResult& r) {
  Bend b;
  const auto& t = series(r, "time");
  const auto& fl = series(r, "flexion");
  std::size_t iMax = 0;
  for (std::size_t i = 0; i < fl.size(); ++i)
    if (t[i] >= 0 && fl[i] > fl[iMax]) iMax = i;
  for (std::size_t i = 0; i <= iMax; ++i) {
    if (t[i] < 0) continue;
    b.flexion.push_back(fl[i]);
    b.medial_ap.push_back(series(r, "medial_ap")[i]);
    b.lateral_ap.push_back(series(r, "lateral_ap")[i]);
    b.medial_N.push_back(series(r, "force_tf_medial")[i]);
    b.lateral_N.push_back(series(r, "force_tf_lateral")[i]);
    b.total_N.push_back(series(r, "force_tf_total")[i]);
    b.pf_N.push_back(series(r, "force_pf")[i]);
  }
  return b;
}

double peak(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

// y(x) by linear interpolation on increasing-enough x (the first crossing).
double at(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i] >= x0) {
      const double s = x[i] == x[i - 1] ? 1.0 : (x0 - x[i - 1]) / (x[i] - x[i - 1]);
      return y[i - 1] + s * (y[i] - y[i - 1]);
    }
  return y.back();
}

class DmDeepKneeBend : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(test::makeTempDir("dm_dkb"));
    const std::filesystem::path tkasim =
        std::filesystem::path(TKASIM_BINARY_DIR) / "study" / "tkasim";
    std::ostringstream command;
    command << "'" << kSource << "/scripts/build_dm_model' --tkasim '" << tkasim.string()
            << "' --variant sparse=3.4 --name dm_sparse --output '"
            << (*dir_ / "dm_sparse.toml").string() << "' > '" << (*dir_ / "log").string()
            << "' 2>&1";
    built_ = std::system(command.str().c_str()) == 0;
    if (!built_) return;
    sparse_ = new RunResult(simulate(sparseConfig()));
    baseline_ = new RunResult(simulate(loadModelFile(kSource + "/studies/models/dm_cr.toml")));
  }
  // The generated model with the sparse clouds in its contact pairs.
  static ModelConfig sparseConfig() {
    ModelConfig c = loadModelFile((*dir_ / "dm_sparse.toml").string());
    c.contact["medial_tf"].cloud = "femur.medial_condyle.sparse";
    c.contact["lateral_tf"].cloud = "femur.lateral_condyle.sparse";
    c.contact["patellofemoral"].cloud = "patella.dome.sparse";
    return c;
  }
  static void TearDownTestSuite() {
    delete sparse_;
    delete baseline_;
    if (built_) std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override {
    ASSERT_TRUE(built_) << "scripts/build_dm_model failed: see " << *dir_ / "log";
  }

  static std::filesystem::path* dir_;
  static bool built_;
  static RunResult* sparse_;
  static RunResult* baseline_;
};
std::filesystem::path* DmDeepKneeBend::dir_ = nullptr;
bool DmDeepKneeBend::built_ = false;
RunResult* DmDeepKneeBend::sparse_ = nullptr;
RunResult* DmDeepKneeBend::baseline_ = nullptr;

TEST_F(DmDeepKneeBend, SparseModelCompletesWithBothCondylesLoaded) {
  const ModelConfig config = sparseConfig();
  for (const char* c : {"femur.medial_condyle.sparse", "femur.lateral_condyle.sparse"}) {
    EXPECT_GT(config.geometry.clouds.at(c).points_mm.size(), 110u) << c;
    EXPECT_LT(config.geometry.clouds.at(c).points_mm.size(), 180u) << c;
  }
  const RunResult& r = *sparse_;
  ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
  const Bend b = bendOf(r);
  ASSERT_GT(b.flexion.size(), 100u);
  EXPECT_GT(b.flexion.back(), 115.0);
  const double bw = r.body_weight_N;
  // Both condyles carry load throughout the bend (the lighter one at least 0.15 BW) ...
  for (std::size_t i = 0; i < b.flexion.size(); ++i) {
    ASSERT_GT(b.medial_N[i], 0.15 * bw) << "medial at " << b.flexion[i] << " deg";
    ASSERT_GT(b.lateral_N[i], 0.15 * bw) << "lateral at " << b.flexion[i] << " deg";
  }
  for (const char* side : {"liftoff_medial", "liftoff_lateral"})
    for (double v : series(r, side)) ASSERT_LT(v, 0.5) << side;
  // ... the peaks lie in the envelope of engine/MODEL.md section 9 (telemetry 3.8 ×BW total, 1.8
  // and 2.1 medial and lateral; the predecessor model 4.2) with some room for the engine's tuning,
  // and neither side carries much more than the other.
  std::printf(
      "sparse DM: peak TF %.2f BW (medial %.2f, lateral %.2f), PF %.2f BW, max flexion %.1f\n",
      peak(b.total_N) / bw, peak(b.medial_N) / bw, peak(b.lateral_N) / bw, peak(b.pf_N) / bw,
      b.flexion.back());
  EXPECT_GT(peak(b.total_N), 2.5 * bw);
  EXPECT_LT(peak(b.total_N), 6.0 * bw);
  EXPECT_GT(peak(b.medial_N), 0.35 * peak(b.total_N));
  EXPECT_GT(peak(b.lateral_N), 0.35 * peak(b.total_N));
  EXPECT_GT(peak(b.pf_N), 1.0 * bw);
  for (const auto* ap : {&b.medial_ap, &b.lateral_ap})
    for (double v : *ap) ASSERT_LT(std::abs(v), 15.0);  // on the insert
}

double largestApDifference(const Bend& s, const Bend& b) {
  double worst = 0;
  const double top = std::min(s.flexion.back(), b.flexion.back());
  for (double f = 10; f <= top; f += 1) {
    worst =
        std::max(worst, std::abs(at(s.flexion, s.medial_ap, f) - at(b.flexion, b.medial_ap, f)));
    worst =
        std::max(worst, std::abs(at(s.flexion, s.lateral_ap, f) - at(b.flexion, b.lateral_ap, f)));
  }
  return worst;
}

TEST_F(DmDeepKneeBend, SparseAndCommittedModelsAgree) {
  ASSERT_EQ(baseline_->status, RunStatus::Completed) << baseline_->message;
  ASSERT_EQ(sparse_->status, RunStatus::Completed) << sparse_->message;
  const Bend b = bendOf(*baseline_), s = bendOf(*sparse_);
  auto rel = [](double x, double y) { return std::abs(x - y) / std::abs(y); };
  EXPECT_LT(rel(peak(s.total_N), peak(b.total_N)), 0.04);
  EXPECT_LT(rel(peak(s.medial_N), peak(b.medial_N)), 0.06);
  EXPECT_LT(rel(peak(s.lateral_N), peak(b.lateral_N)), 0.06);
  EXPECT_LT(rel(peak(s.pf_N), peak(b.pf_N)), 0.07);
  std::printf("sparse vs committed DM: largest AP difference %.2f mm\n", largestApDifference(s, b));
  EXPECT_LT(largestApDifference(s, b), 0.8);
  // The AP curves are smooth (no jumps from cloud point to cloud point).
  for (const Bend* x : {&b, &s})
    for (const auto* ap : {&x->medial_ap, &x->lateral_ap})
      for (std::size_t i = 1; i < ap->size(); ++i)
        ASSERT_LT(std::abs((*ap)[i] - (*ap)[i - 1]), 0.5)
            << "AP jump at " << x->flexion[i] << " deg";
}

// studies/models/dm_cr_density.toml (the base model of studies/dm_cloud_density.toml) is
// dm_cr.toml plus the sparse and dense clouds: the same surfaces, ligaments and baseline clouds.
TEST(DmCloudDensityModel, IsTheCommittedModelWithExtraClouds) {
  const ModelConfig a = loadModelFile(kSource + "/studies/models/dm_cr.toml");
  const ModelConfig d = loadModelFile(kSource + "/studies/models/dm_cr_density.toml");
  ASSERT_EQ(a.geometry.surfaces.size(), d.geometry.surfaces.size());
  for (const auto& [name, s] : a.geometry.surfaces) {
    ASSERT_EQ(d.geometry.surfaces.count(name), 1u) << name;
    EXPECT_EQ(s.coefficients_mm, d.geometry.surfaces.at(name).coefficients_mm) << name;
  }
  for (const auto& [name, c] : a.geometry.clouds) {
    ASSERT_EQ(d.geometry.clouds.count(name), 1u) << name;
    EXPECT_EQ(c.points_mm, d.geometry.clouds.at(name).points_mm) << name;
  }
  for (const auto& [name, l] : a.ligaments) {
    ASSERT_EQ(d.ligaments.count(name), 1u) << name;
    EXPECT_EQ(l.reference_strain, d.ligaments.at(name).reference_strain) << name;
    ASSERT_EQ(l.bundles.size(), d.ligaments.at(name).bundles.size()) << name;
    for (std::size_t k = 0; k < l.bundles.size(); ++k)
      EXPECT_EQ(l.bundles[k].origin_mm, d.ligaments.at(name).bundles[k].origin_mm) << name;
  }
  // about 140 and 2,500 points per condyle (550 in the baseline), and the dome alike
  struct Size {
    const char* cloud;
    std::size_t lo, hi;
  };
  for (const Size& s :
       {Size{"femur.medial_condyle.sparse", 110, 180},
        Size{"femur.lateral_condyle.sparse", 110, 180}, Size{"femur.medial_condyle", 480, 640},
        Size{"femur.medial_condyle.dense", 2200, 2800},
        Size{"femur.lateral_condyle.dense", 2200, 2800}, Size{"patella.dome.sparse", 50, 120},
        Size{"patella.dome.dense", 1200, 1800}}) {
    ASSERT_EQ(d.geometry.clouds.count(s.cloud), 1u) << s.cloud;
    const std::size_t n = d.geometry.clouds.at(s.cloud).points_mm.size();
    EXPECT_GE(n, s.lo) << s.cloud;
    EXPECT_LE(n, s.hi) << s.cloud;
    // the same area, whatever the density
    double area = 0, area0 = 0;
    for (double x : d.geometry.clouds.at(s.cloud).areas_mm2) area += x;
    std::string base = s.cloud;
    if (const auto dot = base.rfind(".sparse"); dot != std::string::npos) base.erase(dot);
    if (const auto dot = base.rfind(".dense"); dot != std::string::npos) base.erase(dot);
    for (double x : d.geometry.clouds.at(base).areas_mm2) area0 += x;
    EXPECT_NEAR(area, area0, 1e-3 * area0) << s.cloud;
  }
}

}  // namespace
}  // namespace tkasim
