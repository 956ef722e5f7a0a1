// Tests of engine/mesh/mesh_region: selection by normal cone and centroid box in a chosen frame,
// connected components, and the DM insert's plateaus.
#include "engine/mesh/mesh_region.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "tests/engine/mesh_test_meshes.hpp"

namespace tkasim {
namespace {

using units::degToRad;

TEST(MeshRegion, NormalConeSelectsOneFaceOfABox) {
  const TriangleMesh box = test::makeBoxMesh(Vec3(0, 0, 0), Vec3(0.01, 0.02, 0.03));
  RegionSelector top;
  top.name = "top";
  top.direction_F = Vec3(0, 2, 0);  // normalised on use
  top.max_angle_rad = degToRad(10);
  const MeshRegion r = selectRegion(box, top);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r.area, 0.01 * 0.03, 1e-15);
  for (int t : r.triangles) EXPECT_NEAR(box.normals_M[static_cast<std::size_t>(t)].y(), 1.0, 1e-12);
  EXPECT_EQ(r.name, "top");
  // A cone of just under 90 deg still excludes the side faces, of just over includes them.
  top.max_angle_rad = degToRad(89.9);
  EXPECT_EQ(selectRegion(box, top).size(), 2u);
  top.max_angle_rad = degToRad(90.1);
  EXPECT_EQ(selectRegion(box, top).size(), 10u);
  top.max_angle_rad = std::numbers::pi / 2;  // exactly 90 deg includes the perpendicular faces
  EXPECT_EQ(selectRegion(box, top).size(), 10u);
  top.max_angle_rad = std::numbers::pi;
  EXPECT_EQ(selectRegion(box, top).size(), 12u);
}

TEST(MeshRegion, DirectionAndBoxAreInTheSelectionFrame) {
  const TriangleMesh box = test::makeBoxMesh(Vec3(0, 0, 0), Vec3(0.01, 0.02, 0.03));
  // F is M rotated by -90 deg about z and shifted, so F's +y is M's +x.
  RegionSelector s;
  s.X_MF = Pose{rotZ(-std::numbers::pi / 2), Vec3(0.005, 0.0, 0.0)};
  ASSERT_NEAR((s.X_MF.R * Vec3::UnitY() - Vec3::UnitX()).norm(), 0.0, 1e-15);
  s.max_angle_rad = degToRad(1);
  MeshRegion r = selectRegion(box, s);
  ASSERT_EQ(r.size(), 2u);
  for (int t : r.triangles) EXPECT_NEAR(box.normals_M[static_cast<std::size_t>(t)].x(), 1.0, 1e-12);
  // The +x face's centroids are at F-y = 0.01 - 0.005 = 0.005: a box below excludes them.
  s.box_max_F = Vec3(INFINITY, 0.004, INFINITY);
  EXPECT_THROW(selectRegion(box, s), InputError);
  s.box_max_F = Vec3(INFINITY, 0.006, INFINITY);
  EXPECT_EQ(selectRegion(box, s).size(), 2u);
}

TEST(MeshRegion, CentroidBoxCutsAHeightField) {
  const TriangleMesh mesh =
      test::makeHeightFieldMesh([](double x, double z) { return 0.1 * x * x + 0.05 * z; },
                                Vec2(-0.02, -0.01), Vec2(0.02, 0.01), 40, 20);
  RegionSelector half;
  half.box_min_F = Vec3(0.0, -INFINITY, -INFINITY);  // x > 0: centroids of half the cells
  const MeshRegion r = selectRegion(mesh, half);
  EXPECT_EQ(r.size(), mesh.triangleCount() / 2);
  EXPECT_NEAR(r.area, 0.5 * mesh.calcTotalArea(), 1e-12 * mesh.calcTotalArea());
  for (int t : r.triangles) EXPECT_GT(mesh.calcCentroid(static_cast<std::size_t>(t)).x(), 0.0);
  for (std::size_t k = 1; k < r.size(); ++k) EXPECT_LT(r.triangles[k - 1], r.triangles[k]);
  EXPECT_EQ(calcRegionVertices(mesh, r).size(), 21u * 21u);  // x from 0 to 0.02: 21 columns
}

// Two squares sharing no edge (the second also touches the first at one corner only).
TriangleMesh makeTwoSquares() {
  const auto square = [](Vec3 o, double s) {
    const Vec3 a = o, b = o + Vec3(s, 0, 0), c = o + Vec3(0, 0, s), d = o + Vec3(s, 0, s);
    return std::vector<TriangleCorners>{{a, c, b}, {b, c, d}};
  };
  std::vector<TriangleCorners> soup = square(Vec3(0, 0, 0), 0.01);  // area 1e-4
  const auto big = square(Vec3(0.01, 0, 0.01), 0.02);               // area 4e-4, corner contact
  soup.insert(soup.end(), big.begin(), big.end());
  return buildTriangleMesh(soup, "two squares");
}

TEST(MeshRegion, ConnectedComponentsShareEdgesNotCorners) {
  const TriangleMesh mesh = makeTwoSquares();
  ASSERT_EQ(mesh.vertexCount(), 7u);  // the touching corner is welded
  const std::vector<MeshRegion> parts = calcConnectedComponents(mesh, selectAll(mesh));
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0].area, 4e-4, 1e-18);  // largest first
  EXPECT_NEAR(parts[1].area, 1e-4, 1e-18);
  EXPECT_EQ(parts[0].triangles, (std::vector<int>{2, 3}));
  EXPECT_EQ(parts[1].triangles, (std::vector<int>{0, 1}));

  RegionSelector s;
  s.keep_largest_component = true;
  EXPECT_EQ(selectRegion(mesh, s).triangles, (std::vector<int>{2, 3}));
  s.keep_largest_component = false;
  s.min_component_area_m2 = 2e-4;
  EXPECT_EQ(selectRegion(mesh, s).triangles, (std::vector<int>{2, 3}));
  s.min_component_area_m2 = 0.5e-4;
  EXPECT_EQ(selectRegion(mesh, s).size(), 4u);
  s.min_component_area_m2 = 5e-4;
  EXPECT_THROW(selectRegion(mesh, s), InputError);
}

TEST(MeshRegion, ConnectedComponentsOfAClosedSurfaceIsOne) {
  const TriangleMesh sphere = test::makeSphereMesh(0.02, 10, 16);
  EXPECT_EQ(calcConnectedComponents(sphere, selectAll(sphere)).size(), 1u);
  // The two polar caps, selected by normal, are two components.
  RegionSelector caps;
  caps.direction_F = Vec3::UnitY();
  caps.max_angle_rad = degToRad(30);
  const MeshRegion north = selectRegion(sphere, caps);
  caps.direction_F = -Vec3::UnitY();
  const MeshRegion south = selectRegion(sphere, caps);
  MeshRegion both{"caps", north.triangles, north.area + south.area};
  both.triangles.insert(both.triangles.end(), south.triangles.begin(), south.triangles.end());
  EXPECT_EQ(calcConnectedComponents(sphere, both).size(), 2u);
}

TEST(MeshRegion, EmptyOrInvalidSelectionsAreInputErrors) {
  const TriangleMesh box = test::makeBoxMesh(Vec3(0, 0, 0), Vec3(0.01, 0.01, 0.01));
  RegionSelector s;
  s.name = "nothing";
  s.box_min_F = Vec3(1, 1, 1);
  try {
    selectRegion(box, s);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("region 'nothing' of mesh 'box' selects no triangles"), std::string::npos)
        << what;
    EXPECT_NE(what.find("of 12, 10 have a normal within 90 deg"), std::string::npos) << what;
    EXPECT_NE(what.find("0 of those have their centroid in the box"), std::string::npos) << what;
  }
  RegionSelector bad;
  bad.direction_F = Vec3::Zero();
  EXPECT_THROW(selectRegion(box, bad), InputError);
  bad = RegionSelector{};
  bad.max_angle_rad = -0.1;
  EXPECT_THROW(selectRegion(box, bad), InputError);
  bad = RegionSelector{};
  bad.box_min_F = Vec3(0.02, 0, 0);
  bad.box_max_F = Vec3(0.01, 1, 1);
  EXPECT_THROW(selectRegion(box, bad), InputError);
}

TEST(MeshRegion, DmInsertPlateausAreSeparateAndAlike) {
  const TriangleMesh insert = readStl(test::dmFile("tibial_insert_contact.stl"));
  // Insert frame: x anterior, y superior, z lateral; the medial plateau is at z < 0.
  RegionSelector medial, lateral;
  medial.name = "medial plateau";
  medial.max_angle_rad = degToRad(45);
  medial.box_min_F = Vec3(-INFINITY, -INFINITY, -0.040);
  medial.box_max_F = Vec3(INFINITY, INFINITY, -0.014);
  medial.keep_largest_component = true;
  lateral = medial;
  lateral.name = "lateral plateau";
  lateral.box_min_F.z() = 0.014;
  lateral.box_max_F.z() = 0.040;
  const MeshRegion m = selectRegion(insert, medial), l = selectRegion(insert, lateral);
  std::printf(
      "DM insert: medial plateau %zu triangles %.1f mm^2, lateral %zu triangles %.1f mm^2\n",
      m.size(), 1e6 * m.area, l.size(), 1e6 * l.area);
  // About 47 mm AP by 26 mm ML each: several hundred mm^2, and similar on both sides.
  EXPECT_GT(m.area, 600e-6);
  EXPECT_LT(m.area, 1300e-6);
  EXPECT_NEAR(l.area / m.area, 1.0, 0.15);
  for (int t : m.triangles) ASSERT_LT(insert.calcCentroid(static_cast<std::size_t>(t)).z(), -0.014);
  for (int t : l.triangles) ASSERT_GT(insert.calcCentroid(static_cast<std::size_t>(t)).z(), 0.014);
  EXPECT_EQ(calcConnectedComponents(insert, m).size(), 1u);
}

}  // namespace
}  // namespace tkasim
