// Tests of study/geometry/component_placement and of the placement of imported geometry: Euler
// angles, component frames in a mesh, tilt / internal rotation / varus / translation on a body
// (signs as designers use them, right knee), the trochlear frame, and an analytic surface and
// cloud imported from a mesh placed by a known rotation and translation, which must land where
// the placement puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "engine/model/geometry_imports.hpp"
#include "study/geometry/component_placement.hpp"
#include "study/geometry/mesh_import.hpp"
#include "tests/engine/mesh_test_meshes.hpp"

namespace tkasim::study {
namespace {

using units::degToRad;

double angleBetween(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(ComponentPlacement, BodyXYZAnglesRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-3.1, 3.1), half(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Vec3 a(any(rng), half(rng), any(rng));
    const Mat3 R = rotBodyXYZ(a.x(), a.y(), a.z());
    const Vec3 back = calcBodyXYZAngles(R);
    ASSERT_LT((back - a).norm(), 1e-12) << a.transpose();
  }
  // Gimbal lock (b = +-90 deg): the angles differ but the rotation is the same.
  for (double b : {M_PI / 2, -M_PI / 2}) {
    const Mat3 R = rotBodyXYZ(0.3, b, -0.4);
    const Vec3 back = calcBodyXYZAngles(R);
    EXPECT_LT(angleBetween(rotBodyXYZ(back.x(), back.y(), back.z()), R), 1e-9);
  }
  // The DM implant meshes' component frame: Ry(180 deg) flips x and z.
  const Mat3 R = rotBodyXYZ(0, M_PI, 0);
  EXPECT_LT((R - Vec3(-1, 1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-15);
}

TEST(ComponentPlacement, ComponentFrameInTheMesh) {
  ComponentPlacement p;
  p.body = "insert";
  p.frame_origin_M = Vec3(1, 2, 3) * 1e-3;
  p.frame_rotation_rad = Vec3(0, M_PI, 0);
  // No adjustment: B = C, and a mesh point maps to p_C = Ry(pi)^T (p_M - o).
  const Vec3 p_M(11e-3, 7e-3, -4e-3);
  const Vec3 p_B = p.calcX_BM() * p_M;
  EXPECT_LT((p_B - Vec3(-10e-3, 5e-3, 7e-3)).norm(), 1e-15);
  EXPECT_LT((p.calcX_MC() * p_B - p_M).norm(), 1e-15);
}

TEST(ComponentPlacement, AdjustmentsTurnTheComponentAsNamed) {
  const Vec3 anterior(0.01, 0, 0), medial(0, 0, -0.01);
  ComponentPlacement p;
  p.body = "insert";
  p.tilt_rad = degToRad(5);  // posterior slope: the anterior edge up
  Vec3 a = p.calcX_BC() * anterior;
  EXPECT_NEAR(a.y(), 0.01 * std::sin(degToRad(5)), 1e-15);
  EXPECT_GT(a.y(), 0);
  p = ComponentPlacement{};
  p.internal_rad = degToRad(10);  // internal: the anterior turns medially (-z)
  a = p.calcX_BC() * anterior;
  EXPECT_NEAR(a.z(), -0.01 * std::sin(degToRad(10)), 1e-15);
  p = ComponentPlacement{};
  p.body = "insert";
  p.varus_rad = degToRad(3);  // a varus insert: its medial side down
  EXPECT_NEAR((p.calcX_BC() * medial).y(), -0.01 * std::sin(degToRad(3)), 1e-15);
  p.body = "tibia";
  EXPECT_LT((p.calcX_BC() * medial).y(), 0);
  p.body = "femur";  // a varus femoral component: its medial condyle up
  EXPECT_NEAR((p.calcX_BC() * medial).y(), 0.01 * std::sin(degToRad(3)), 1e-15);
  // The translation comes after the rotations, in B; the order of the rotations is
  // Ry(internal) Rz(tilt) Rx(varus).
  p = ComponentPlacement{};
  p.body = "femur";
  p.tilt_rad = 0.1;
  p.internal_rad = 0.2;
  p.varus_rad = 0.3;
  p.translation_B = Vec3(1, -2, 3) * 1e-3;
  const Pose X_BC = p.calcX_BC();
  EXPECT_LT((X_BC.p - p.translation_B).norm(), 1e-18);
  EXPECT_LT(angleBetween(X_BC.R, rotY(0.2) * rotZ(0.1) * rotX(0.3)), 1e-15);
  EXPECT_LT((X_BC * Vec3::Zero() - p.translation_B).norm(), 1e-18);
}

TEST(ComponentPlacement, BadPlacementsAreInputErrors) {
  ComponentPlacement p;
  p.body = "shin";
  EXPECT_THROW(p.validate(), InputError);
  p.body = "patella";
  p.varus_rad = 0.1;
  EXPECT_THROW(p.validate(), InputError);
  p.varus_rad = 0;
  EXPECT_NO_THROW(p.validate());
  p.tilt_rad = NAN;
  EXPECT_THROW(p.validate(), InputError);
}

TEST(ComponentPlacement, TrochlearFrame) {
  const double a = std::sqrt(0.5);
  const Pose X_FS = calcTrochlearFrame(Vec3(0, 0.03, 0));
  EXPECT_LT((X_FS.R.col(0) - Vec3(-a, -a, 0)).norm(), 1e-15);
  EXPECT_LT((X_FS.R.col(1) - Vec3(a, -a, 0)).norm(), 1e-15);  // height: anterior-inferior
  EXPECT_LT((X_FS.R.col(2) - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT(angleBetween(X_FS.R, rotZ(degToRad(-135))), 1e-15);
  EXPECT_NEAR(X_FS.R.determinant(), 1.0, 1e-15);
  EXPECT_LT((X_FS.p - Vec3(0, 0.03, 0)).norm(), 1e-18);
}

// A paraboloid plateau h = (u^2 + v^2) / (2 R) built in its component frame C, written into a
// mesh frame M by a known X_MC, imported back with a tilt, an internal rotation and a
// translation: the section's surface must be where X_BC puts it, and a vertex cloud's points too.
TEST(ComponentPlacement, ImportedGeometryLandsWhereThePlacementPutsIt) {
  const double R = 0.06;
  const auto h = [R](double u, double v) { return (u * u + v * v) / (2 * R); };
  const TriangleMesh inC =
      test::makeHeightFieldMesh(h, Vec2(-0.02, -0.015), Vec2(0.02, 0.015), 40, 30);
  ComponentPlacement p;
  p.body = "insert";
  p.frame_origin_M = Vec3(0.005, -0.012, 0.020);
  p.frame_rotation_rad = Vec3(0.1, M_PI, -0.2);
  const Pose X_MC = p.calcX_MC();
  std::vector<TriangleCorners> soup;
  for (std::size_t t = 0; t < inC.triangleCount(); ++t)
    soup.push_back(
        {X_MC * inC.getVertex(t, 0), X_MC * inC.getVertex(t, 1), X_MC * inC.getVertex(t, 2)});
  const TriangleMesh mesh = buildTriangleMesh(soup, "moved paraboloid");
  p.tilt_rad = degToRad(4);
  p.internal_rad = degToRad(-6);
  p.translation_B = Vec3(0.002, -0.001, 0.003);
  const Pose X_BC = p.calcX_BC();

  SurfaceImportSpec s;
  s.name = "insert.medial_plateau";
  s.placement = p;
  s.region.name = "paraboloid";
  s.region.max_angle_rad = degToRad(60);
  s.min_degree = 2;
  s.max_degree = 4;
  s.target_rms_m = 1e-9;
  const SurfaceImport fit = importSurface(mesh, s);
  EXPECT_EQ(fit.fit.degree, 2);  // a paraboloid is exact at degree 2
  EXPECT_LT(fit.fit.rms_um, 1e-3);
  // The section, as a model file reads it: its frame is X_BC, and the vertices of the original
  // paraboloid, moved by X_BC, lie on it.
  const HeightSurface back = buildImportedSurface(s.name, fit.section);
  EXPECT_LT((back.X_BS().p - X_BC.p).norm(), 1e-12);
  EXPECT_LT(angleBetween(back.X_BS().R, X_BC.R), 1e-12);
  for (const Vec3& v_C : inC.vertices_M) {
    const Vec3 p_S = back.X_BS().inverse() * (X_BC * v_C);
    ASSERT_NEAR(back.calcHeight(p_S.x(), p_S.z()), p_S.y(), 1e-9);
  }
  // Selecting in C: a box in C that keeps the lateral half (z > 0) keeps exactly the vertices
  // with v >= 0 (up to the cells crossing it), whatever X_MC is.
  SurfaceImportSpec half = s;
  half.region.box_min_C = Vec3(-1, -1, 0.0);
  const SurfaceImport h2 = importSurface(mesh, half);
  for (const FitSample& k : h2.samples) ASSERT_GT(k.v, -1.1e-3);
  EXPECT_LT(h2.fit.projected_area, 0.55 * fit.fit.projected_area);

  CloudImportSpec c;
  c.name = "femur.medial_condyle";
  c.placement = p;
  c.placement.body = "femur";
  c.region.name = "all";
  c.spacing_m = 0;
  const CloudImport cloud = importCloud(mesh, c);
  ASSERT_EQ(cloud.cloud.size(), mesh.vertexCount());
  const Pose X_BM = c.placement.calcX_BM();
  for (std::size_t k = 0; k < mesh.vertexCount(); ++k)  // points written to 1e-4 mm
    ASSERT_LT((cloud.cloud.p_B[k] - X_BM * mesh.vertices_M[k]).norm(), 1e-7);
  EXPECT_NEAR(cloud.cloud.calcTotalArea(), mesh.calcTotalArea(), 1e-6 * mesh.calcTotalArea());
}

}  // namespace
}  // namespace tkasim::study
