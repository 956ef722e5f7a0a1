// Tests of engine/mesh/mesh_cloud: area-weighted clouds from vertices and resampled. The
// invariants: total area equals region area at every density; area-weighted integrals do not
// depend on the density; resampled points are at least the spacing apart and on the surface;
// determinism. Then the DM femoral component's distal condyles.
#include "engine/mesh/mesh_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "tests/engine/mesh_test_meshes.hpp"

namespace tkasim {
namespace {

using units::degToRad;

// A sphere cap of radius R = 30 mm, 40 x 40 cells over 30 x 30 mm, normals up.
TriangleMesh makeCap() {
  constexpr double R = 0.030;
  return test::makeHeightFieldMesh(
      [](double x, double z) { return std::sqrt(R * R - x * x - z * z) - R; }, Vec2(-0.015, -0.015),
      Vec2(0.015, 0.015), 40, 40, "cap");
}

// sum_k A_k f(p_k): approximates the surface integral of f.
template <class F>
double integrate(const PointCloud& cloud, F f) {
  double sum = 0.0;
  for (std::size_t k = 0; k < cloud.size(); ++k) sum += cloud.area[k] * f(cloud.p_B[k]);
  return sum;
}

TEST(MeshCloud, VertexCloudCarriesAThirdOfEachTriangle) {
  // Flat 10 x 10 grid of 1 mm cells: an interior vertex touches 6 triangles of 0.5 mm^2.
  const TriangleMesh flat = test::makeHeightFieldMesh([](double, double) { return 0.0; },
                                                      Vec2(0, 0), Vec2(0.01, 0.01), 10, 10);
  const PointCloud cloud = calcVertexCloud(flat, selectAll(flat), "flat", "body");
  ASSERT_EQ(cloud.size(), 121u);
  EXPECT_NO_THROW(cloud.validate());
  EXPECT_NEAR(cloud.calcTotalArea(), 1e-4, 1e-18);
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    const Vec3& p = cloud.p_B[k];
    const bool interior = p.x() > 1e-4 && p.x() < 0.0099 && p.z() > 1e-4 && p.z() < 0.0099;
    if (interior) {
      EXPECT_NEAR(cloud.area[k], 1e-6, 1e-18);
    }
  }
  EXPECT_EQ(cloud.name, "flat");
  EXPECT_EQ(cloud.body, "body");
}

TEST(MeshCloud, VertexCloudOfARegionUsesOnlyItsTriangles) {
  const TriangleMesh cap = makeCap();
  RegionSelector s;
  s.box_max_F = Vec3(0.0, INFINITY, INFINITY);  // x < 0
  const MeshRegion half = selectRegion(cap, s);
  const PointCloud cloud = calcVertexCloud(cap, half, "half", "b");
  EXPECT_NEAR(cloud.calcTotalArea(), half.area, 1e-12 * half.area);
  EXPECT_EQ(cloud.size(), calcRegionVertices(cap, half).size());
  for (const Vec3& p : cloud.p_B) EXPECT_LE(p.x(), 1e-12);
}

TEST(MeshCloud, ResampledTotalAreaIsTheRegionAreaAtEveryDensity) {
  const TriangleMesh cap = makeCap();
  const MeshRegion all = selectAll(cap);
  std::size_t previous = 0;
  for (double spacing : {0.25e-3, 0.5e-3, 1e-3, 2e-3, 4e-3}) {
    SCOPED_TRACE(spacing);
    const PointCloud cloud = calcResampledCloud(cap, all, spacing, "cap", "b");
    EXPECT_NO_THROW(cloud.validate());
    EXPECT_NEAR(cloud.calcTotalArea(), all.area, 1e-12 * all.area);
    // Density: about 0.7-1.2 points per spacing^2.
    const double perSpacing2 = static_cast<double>(cloud.size()) * spacing * spacing / all.area;
    EXPECT_GT(perSpacing2, 0.6);
    EXPECT_LT(perSpacing2, 1.3);
    if (previous > 0) {
      const double ratio = static_cast<double>(previous) / static_cast<double>(cloud.size());
      EXPECT_GT(ratio, 3.0);  // halving the density of points per length: about 4x fewer
      EXPECT_LT(ratio, 5.0);
    }
    previous = cloud.size();
  }
}

TEST(MeshCloud, AreaWeightedIntegralsDoNotDependOnDensity) {
  // Over a flat square [-L, L]^2: integral of x^2 dA = 4 L^4 / 3, of 1 dA = 4 L^2.
  constexpr double L = 0.01;
  const TriangleMesh flat =
      test::makeHeightFieldMesh([](double, double) { return 0.0; }, Vec2(-L, -L), Vec2(L, L), 7, 9);
  const double exact = 4 * std::pow(L, 4) / 3;
  const auto x2 = [](const Vec3& p) { return p.x() * p.x(); };
  const PointCloud vertices = calcVertexCloud(flat, selectAll(flat), "v", "b");
  EXPECT_NEAR(integrate(vertices, x2), exact, 0.06 * exact);  // 7 cells: trapezoid-like, ~4%
  for (double spacing : {0.5e-3, 1e-3, 2e-3}) {
    SCOPED_TRACE(spacing);
    const PointCloud cloud = calcResampledCloud(flat, selectAll(flat), spacing, "r", "b");
    EXPECT_NEAR(integrate(cloud, x2), exact, 0.25 * spacing / L * exact);
    // The area-weighted centroid stays at the centre.
    EXPECT_NEAR(integrate(cloud, [](const Vec3& p) { return p.x(); }) / cloud.calcTotalArea(), 0.0,
                0.05 * spacing);
  }
}

TEST(MeshCloud, ResampledPointsAreSpacedAndOnTheSurface) {
  const TriangleMesh cap = makeCap();
  const double spacing = 1.5e-3;
  const PointCloud cloud = calcResampledCloud(cap, selectAll(cap), spacing, "cap", "b");
  double nearestMax = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    double nearest = INFINITY;
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      if (i != j) nearest = std::min(nearest, (cloud.p_B[i] - cloud.p_B[j]).norm());
    }
    ASSERT_GE(nearest, spacing);  // Poisson-disk property
    nearestMax = std::max(nearestMax, nearest);
    // On the facets: inside the sphere by at most a facet's sagitta (r^2 / 2R, r its
    // circumradius: about 5 um at the centre, more where the cap is steep), never outside.
    const double r = (cloud.p_B[i] - Vec3(0, -0.030, 0)).norm();
    ASSERT_LT(r, 0.030 + 1e-12);
    ASSERT_GT(r, 0.030 - 10e-6);
  }
  EXPECT_LT(nearestMax, 2.5 * spacing);  // no holes: every sample is within spacing of a point
  // Every vertex of the mesh is within the spacing (plus a fine sample) of some point.
  for (const Vec3& v : cap.vertices_M) {
    double nearest = INFINITY;
    for (const Vec3& p : cloud.p_B) nearest = std::min(nearest, (p - v).norm());
    ASSERT_LT(nearest, 1.5 * spacing);
  }
}

TEST(MeshCloud, ResamplingIsDeterministicAndFollowsTheBodyPose) {
  const TriangleMesh cap = makeCap();
  const MeshRegion all = selectAll(cap);
  const PointCloud a = calcResampledCloud(cap, all, 1e-3, "a", "b");
  const PointCloud b = calcResampledCloud(cap, all, 1e-3, "a", "b");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.p_B[k], b.p_B[k]);
    ASSERT_EQ(a.area[k], b.area[k]);
  }
  const Pose X_BM{rotBodyXYZ(0.3, -0.2, 1.1), Vec3(0.01, -0.4, 0.02)};
  const PointCloud moved = calcResampledCloud(cap, all, 1e-3, "a", "b", X_BM);
  const PointCloud movedVertices = calcVertexCloud(cap, all, "v", "b", X_BM);
  const PointCloud vertices = calcVertexCloud(cap, all, "v", "b");
  ASSERT_EQ(moved.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_LT((moved.p_B[k] - X_BM * a.p_B[k]).norm(), 1e-15);
    ASSERT_EQ(moved.area[k], a.area[k]);
  }
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    ASSERT_LT((movedVertices.p_B[k] - X_BM * vertices.p_B[k]).norm(), 1e-15);
  }
}

TEST(MeshCloud, BadInputsAreInputErrors) {
  const TriangleMesh cap = makeCap();
  const MeshRegion all = selectAll(cap);
  const MeshRegion empty{"empty", {}, 0.0};
  EXPECT_THROW(calcVertexCloud(cap, empty, "c", "b"), InputError);
  EXPECT_THROW(calcResampledCloud(cap, empty, 1e-3, "c", "b"), InputError);
  EXPECT_THROW(calcResampledCloud(cap, all, 0.0, "c", "b"), InputError);
  EXPECT_THROW(calcResampledCloud(cap, all, NAN, "c", "b"), InputError);
  EXPECT_THROW(calcResampledCloud(cap, all, 1e-7, "c", "b"), InputError);  // 1e9 samples
}

TEST(MeshCloud, DmFemoralDistalCondylesHavePlausibleAreas) {
  const TriangleMesh femoral = readStl(test::dmFile("femoral_component_contact.stl"));
  // Femoral component frame: x anterior, y superior, z lateral; distal facets face -y.
  double areas[2] = {0, 0}, centroidsZ[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    RegionSelector s;
    s.name = side == 0 ? "medial distal condyle" : "lateral distal condyle";
    s.direction_F = -Vec3::UnitY();
    s.max_angle_rad = degToRad(45);
    s.box_min_F = Vec3(-INFINITY, -INFINITY, side == 0 ? -INFINITY : 0.0);
    s.box_max_F = Vec3(INFINITY, INFINITY, side == 0 ? 0.0 : INFINITY);
    s.keep_largest_component = true;
    const MeshRegion region = selectRegion(femoral, s);
    const PointCloud vertices = calcVertexCloud(femoral, region, s.name, "femur");
    const PointCloud resampled = calcResampledCloud(femoral, region, 1.6e-3, s.name, "femur");
    Vec3 centroid = Vec3::Zero();
    for (std::size_t k = 0; k < vertices.size(); ++k)
      centroid += vertices.area[k] * vertices.p_B[k];
    centroid /= vertices.calcTotalArea();
    std::printf(
        "DM %s: %zu triangles, vertex cloud %zu points %.1f mm^2, centroid (%.1f, %.1f, "
        "%.1f) mm; resampled at 1.6 mm: %zu points %.1f mm^2\n",
        s.name.c_str(), region.size(), vertices.size(), 1e6 * vertices.calcTotalArea(),
        1e3 * centroid.x(), 1e3 * centroid.y(), 1e3 * centroid.z(), resampled.size(),
        1e6 * resampled.calcTotalArea());
    EXPECT_NO_THROW(vertices.validate());
    EXPECT_NEAR(vertices.calcTotalArea(), region.area, 1e-12 * region.area);
    EXPECT_NEAR(resampled.calcTotalArea(), region.area, 1e-12 * region.area);
    // A distal condyle of a 75 x 67 mm component within 45 deg of distal: about 20-25 mm ML by
    // 50-60 mm of arc, roughly 1000-2000 mm^2.
    EXPECT_GT(region.area, 1000e-6);
    EXPECT_LT(region.area, 2000e-6);
    // Area centroids 15-30 mm from the midline (the low points are 51 mm apart, but the cone
    // also takes the condyles' inner flanks), mirrored; distal, at y < -25 mm.
    EXPECT_GT(std::abs(centroid.z()), 0.015);
    EXPECT_LT(std::abs(centroid.z()), 0.030);
    EXPECT_EQ(centroid.z() > 0, side == 1);
    EXPECT_LT(centroid.y(), -0.025);
    centroidsZ[side] = centroid.z();
    EXPECT_GT(vertices.size(), 1000u);
    EXPECT_GT(resampled.size(), 250u);
    EXPECT_LT(resampled.size(), 700u);
    areas[side] = region.area;
  }
  EXPECT_NEAR(areas[1] / areas[0], 1.0, 0.1);  // a symmetric femoral component
  EXPECT_NEAR(centroidsZ[0] + centroidsZ[1], 0.0, 0.001);
}

}  // namespace
}  // namespace tkasim
