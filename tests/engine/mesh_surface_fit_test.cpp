// Tests of engine/mesh/mesh_surface_fit: analytic surfaces tessellated into meshes are recovered
// (exactly for a polynomial, to the target for a sphere cap, in any frame); regions that are not
// height fields are rejected; the DM insert's plateaus are fitted and their residuals printed.
#include "engine/mesh/mesh_surface_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/common/input_error.hpp"
#include "engine/common/units.hpp"
#include "tests/engine/mesh_test_meshes.hpp"

namespace tkasim {
namespace {

using units::degToRad;

double paraboloid(double u, double v) {
  return 0.01 + 0.2 * u - 0.1 * v + 8 * u * u + 5 * v * v + 3 * u * v;  // [m]
}

constexpr double kCapRadius = 0.030;  // [m]
double sphereCap(double u, double v) {
  return std::sqrt(kCapRadius * kCapRadius - u * u - v * v) - kCapRadius;
}

std::string errorOf(const TriangleMesh& mesh, const MeshRegion& region,
                    const MeshSurfaceFitOptions& options) {
  try {
    fitMeshSurface(mesh, region, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

void printTrials(const char* label, const MeshSurfaceFit& fit) {
  std::printf(
      "%s: %zu vertices, area %.1f mm^2 (projected %.1f, hull %.1f); chosen degree %d: "
      "RMS %.2f um, max %.2f um%s\n",
      label, fit.vertex_count, 1e6 * fit.region_area, 1e6 * fit.projected_area, 1e6 * fit.hull_area,
      fit.degree, fit.rms_um, fit.max_um,
      fit.target_met ? "" : " (target not met: best of the range)");
  for (const DegreeTrial& t : fit.trials) {
    std::printf("    degree %2d: RMS %8.3f um, max %8.3f um\n", t.degree, t.rms_um, t.max_um);
  }
}

TEST(MeshSurfaceFit, QuadraticIsRecoveredExactlyAtDegreeTwo) {
  const TriangleMesh mesh =
      test::makeHeightFieldMesh(paraboloid, Vec2(-0.02, -0.015), Vec2(0.02, 0.015), 30, 24);
  MeshSurfaceFitOptions o;
  o.name = "paraboloid";
  o.body = "insert";
  o.min_degree = 1;
  o.max_degree = 6;
  o.target_rms_m = 1e-9;
  const MeshSurfaceFit fit = fitMeshSurface(mesh, selectAll(mesh), o);
  EXPECT_EQ(fit.degree, 2);
  EXPECT_TRUE(fit.target_met);
  ASSERT_EQ(fit.trials.size(), 6u);
  EXPECT_EQ(fit.trials[0].degree, 1);
  EXPECT_GT(fit.trials[0].rms_um, 10.0);  // a plane misses the curvature
  EXPECT_LT(fit.rms_um, 1e-6);
  EXPECT_LT(fit.max_um, 1e-5);
  EXPECT_EQ(fit.vertex_count, 31u * 25u);
  for (double u = -0.019; u < 0.02; u += 0.0047) {
    for (double v = -0.014; v < 0.015; v += 0.0031) {
      ASSERT_NEAR(fit.surface.calcHeight(u, v), paraboloid(u, v), 1e-12);
    }
  }
  EXPECT_NEAR(fit.hull_area, 0.04 * 0.03, 1e-12);
  EXPECT_NEAR(fit.projected_area, 0.04 * 0.03, 1e-12);
  EXPECT_EQ(fit.surface.name(), "paraboloid");
  EXPECT_EQ(fit.surface.body(), "insert");
  EXPECT_TRUE(fit.surface.hull().contains(Vec2(0.0199, -0.0149)));
  EXPECT_FALSE(fit.surface.hull().contains(Vec2(0.0201, 0.0)));
}

TEST(MeshSurfaceFit, SphereCapDegreeIsTheLowestThatMeetsTheTarget) {
  const TriangleMesh mesh =
      test::makeHeightFieldMesh(sphereCap, Vec2(-0.012, -0.012), Vec2(0.012, 0.012), 32, 32, "cap");
  MeshSurfaceFitOptions o;
  o.name = "cap";
  o.min_degree = 1;
  o.max_degree = 10;
  o.target_rms_m = 1e-6;
  const MeshSurfaceFit fit = fitMeshSurface(mesh, selectAll(mesh), o);
  printTrials("sphere cap R 30 mm over 24 x 24 mm, target 1 um", fit);
  EXPECT_TRUE(fit.target_met);
  EXPECT_GE(fit.degree, 4);  // a quadratic cannot follow a sphere to 1 um over this cap
  EXPECT_LE(fit.degree, 8);
  EXPECT_LE(fit.rms_um, 1.0);
  ASSERT_EQ(fit.trials.size(), 10u);  // every degree is tried and reported
  for (const DegreeTrial& t : fit.trials) {
    if (t.degree < fit.degree) {
      EXPECT_GT(t.rms_um, 1.0);
    }
  }
  // Between the vertices too: the fit is the sphere, not just an interpolant of the samples.
  for (double u = -0.0115; u < 0.012; u += 0.0013) {
    for (double v = -0.0115; v < 0.012; v += 0.0017) {
      ASSERT_NEAR(fit.surface.calcHeight(u, v), sphereCap(u, v), 3 * fit.max_um * 1e-6);
    }
  }
  // The normal from the gradient is the sphere's radial direction.
  const Vec2 uv(0.006, -0.004);
  const Vec3 p(uv.x(), sphereCap(uv.x(), uv.y()), uv.y());
  const Vec3 radial = (p - Vec3(0, -kCapRadius, 0)).normalized();
  EXPECT_LT((fit.surface.calcUnitNormal(uv.x(), uv.y()) - radial).norm(), 1e-3);

  // Target out of reach: the best of the range, flagged.
  o.target_rms_m = 0.0;
  o.max_degree = 6;
  const MeshSurfaceFit best = fitMeshSurface(mesh, selectAll(mesh), o);
  EXPECT_FALSE(best.target_met);
  EXPECT_EQ(best.trials.size(), 6u);
  for (const DegreeTrial& t : best.trials) EXPECT_GE(t.rms_um, best.rms_um);
}

TEST(MeshSurfaceFit, SphereCapReadBackFromAnStlFileFitsTheSame) {
  const TriangleMesh mesh =
      test::makeHeightFieldMesh(sphereCap, Vec2(-0.012, -0.012), Vec2(0.012, 0.012), 32, 32, "cap");
  const auto dir = test::makeTempDir("fit-stl");
  writeBinaryStl(dir / "cap_mm.stl", mesh, 1e-3);
  const TriangleMesh read = readStl(dir / "cap_mm.stl", 1e-3);
  std::filesystem::remove_all(dir);
  MeshSurfaceFitOptions o;
  o.target_rms_m = 1e-6;
  const MeshSurfaceFit a = fitMeshSurface(mesh, selectAll(mesh), o);
  const MeshSurfaceFit b = fitMeshSurface(read, selectAll(read), o);
  EXPECT_EQ(a.degree, b.degree);
  EXPECT_NEAR(a.rms_um, b.rms_um, 0.01);  // float32 coordinates: ~1 nm
}

TEST(MeshSurfaceFit, FitIsInTheSurfaceFrameWhereverTheMeshIs) {
  // The surface frame S is tilted and shifted on the body; the mesh is given in body coordinates
  // (X_BM = identity), or in S's own coordinates (X_BM = X_BS). Both recover h in S.
  const Pose X_BS{rotBodyXYZ(0.25, -0.4, 0.15), Vec3(0.003, 0.012, -0.02)};
  const std::vector<TriangleCorners> soup_S =
      test::makeHeightFieldSoup(paraboloid, Vec2(-0.02, -0.015), Vec2(0.02, 0.015), 20, 16);
  std::vector<TriangleCorners> soup_B = soup_S;
  for (auto& tri : soup_B) {
    for (Vec3& p : tri) p = X_BS * p;
  }
  const TriangleMesh inBody = buildTriangleMesh(soup_B, "tilted");
  const TriangleMesh inS = buildTriangleMesh(soup_S, "local");
  MeshSurfaceFitOptions o;
  o.X_BS = X_BS;
  const MeshSurfaceFit fitB = fitMeshSurface(inBody, selectAll(inBody), o);
  o.X_BM = X_BS;
  const MeshSurfaceFit fitS = fitMeshSurface(inS, selectAll(inS), o);
  for (const MeshSurfaceFit* fit : {&fitB, &fitS}) {
    EXPECT_EQ(fit->degree, 2);
    EXPECT_LT(fit->rms_um, 1e-5);
    EXPECT_NEAR(fit->surface.calcHeight(0.011, -0.007), paraboloid(0.011, -0.007), 1e-11);
    EXPECT_LT((fit->surface.X_BS().R - X_BS.R).norm(), 1e-15);
  }
  // Fitting the tilted mesh in the body frame instead is a different (and worse) surface.
  o = MeshSurfaceFitOptions{};
  o.max_degree = 2;
  const MeshSurfaceFit wrong = fitMeshSurface(inBody, selectAll(inBody), o);
  EXPECT_GT(wrong.rms_um, 10.0);
}

TEST(MeshSurfaceFit, ClosedSurfaceIsNotAHeightField) {
  const TriangleMesh sphere = test::makeSphereMesh(0.02, 12, 16);
  const std::string e = errorOf(sphere, selectAll(sphere), MeshSurfaceFitOptions{});
  EXPECT_NE(e.find("not a single-valued height field"), std::string::npos) << e;
  EXPECT_NE(e.find("from the height axis (limit 85.0 deg)"), std::string::npos) << e;
  // The upper hemisphere up to 60 deg from the pole is one.
  RegionSelector cap;
  cap.max_angle_rad = degToRad(60);
  EXPECT_NO_THROW(fitMeshSurface(sphere, selectRegion(sphere, cap), MeshSurfaceFitOptions{}));
}

TEST(MeshSurfaceFit, OverlappingSheetsAreNotAHeightField) {
  const auto flat = [](double h) { return [h](double, double) { return h; }; };
  // Two upward sheets 2 mm apart; the second is shifted by a fraction of a cell, so no vertex of
  // one sits exactly over a vertex of the other: found as a vertex inside a foreign triangle.
  std::vector<TriangleCorners> soup =
      test::makeHeightFieldSoup(flat(0.0), Vec2(0, 0), Vec2(0.01, 0.01), 10, 10);
  const auto upper =
      test::makeHeightFieldSoup(flat(0.002), Vec2(0.0033, 0.0041), Vec2(0.0133, 0.0141), 10, 10);
  soup.insert(soup.end(), upper.begin(), upper.end());
  const TriangleMesh shifted = buildTriangleMesh(soup, "shifted sheets");
  std::string e = errorOf(shifted, selectAll(shifted), MeshSurfaceFitOptions{});
  EXPECT_NE(e.find("lies over or under triangle"), std::string::npos) << e;
  EXPECT_NE(e.find("not a single-valued height field"), std::string::npos) << e;

  // Exactly stacked: vertex pairs at the same (u, v) with different heights.
  soup = test::makeHeightFieldSoup(flat(0.0), Vec2(0, 0), Vec2(0.01, 0.01), 4, 4);
  const auto stacked = test::makeHeightFieldSoup(flat(0.001), Vec2(0, 0), Vec2(0.01, 0.01), 4, 4);
  soup.insert(soup.end(), stacked.begin(), stacked.end());
  const TriangleMesh twoLayers = buildTriangleMesh(soup, "stacked sheets");
  e = errorOf(twoLayers, selectAll(twoLayers), MeshSurfaceFitOptions{});
  EXPECT_NE(e.find("both project to (u, v) = (0.000, 0.000) mm with heights 0.000 mm and 1.000 mm"),
            std::string::npos)
      << e;

  // Side by side (touching but not overlapping) is fine.
  soup = test::makeHeightFieldSoup(flat(0.0), Vec2(0, 0), Vec2(0.01, 0.01), 4, 4);
  const auto beside =
      test::makeHeightFieldSoup(flat(0.0005), Vec2(0.01, 0), Vec2(0.02, 0.01), 4, 4);
  soup.insert(soup.end(), beside.begin(), beside.end());
  const TriangleMesh sideBySide = buildTriangleMesh(soup, "beside");
  MeshSurfaceFitOptions o;
  o.single_valued_height_tol_m = 1e-3;  // the 0.5 mm step at the seam is allowed here
  EXPECT_NO_THROW(fitMeshSurface(sideBySide, selectAll(sideBySide), o));
}

TEST(MeshSurfaceFit, BadInputsAreInputErrors) {
  const TriangleMesh mesh = test::makeHeightFieldMesh(paraboloid, Vec2(-0.02, -0.015),
                                                      Vec2(0.02, 0.015), 1, 1, "two triangles");
  EXPECT_NE(errorOf(mesh, MeshRegion{"none", {}, 0.0}, {}).find("the region is empty"),
            std::string::npos);
  MeshSurfaceFitOptions o;
  o.min_degree = 3;
  o.max_degree = 2;
  EXPECT_NE(errorOf(mesh, selectAll(mesh), o).find("min_degree"), std::string::npos);
  o.min_degree = 2;
  o.max_degree = 4;
  const std::string e = errorOf(mesh, selectAll(mesh), o);  // 4 vertices, 6 coefficients
  EXPECT_NE(e.find("surface '' from region 'all' of mesh 'two triangles'"), std::string::npos) << e;
  EXPECT_NE(e.find("needs at least 6 points"), std::string::npos) << e;
  o.min_degree = 1;  // 3 coefficients: fits, and degree 2 is not attempted
  const MeshSurfaceFit plane = fitMeshSurface(mesh, selectAll(mesh), o);
  EXPECT_EQ(plane.trials.size(), 1u);
}

// The DM insert's plateaus, fitted in the insert frame (x anterior, y superior, z lateral).
TEST(MeshSurfaceFit, DmInsertPlateaus) {
  const TriangleMesh insert = readStl(test::dmFile("tibial_insert_contact.stl"));
  for (int side = 0; side < 2; ++side) {
    const bool lateral = side == 1;
    RegionSelector s;
    s.name = lateral ? "lateral plateau" : "medial plateau";
    s.max_angle_rad = degToRad(45);
    s.box_min_F = Vec3(-INFINITY, -INFINITY, lateral ? 0.014 : -0.040);
    s.box_max_F = Vec3(INFINITY, INFINITY, lateral ? 0.040 : -0.014);
    s.keep_largest_component = true;
    const MeshRegion region = selectRegion(insert, s);
    MeshSurfaceFitOptions o;
    o.name = lateral ? "lateral_plateau" : "medial_plateau";
    o.body = "insert";
    o.min_degree = 2;
    o.max_degree = 8;
    o.target_rms_m = 10e-6;
    const MeshSurfaceFit fit = fitMeshSurface(insert, region, o);
    printTrials(("DM " + s.name).c_str(), fit);

    EXPECT_LT(fit.rms_um, 20.0);
    EXPECT_LT(fit.max_um, 200.0);
    EXPECT_GE(fit.degree, 4);  // the dish and the rise to the eminence are not quadratic
    EXPECT_LT(fit.hull_area, 1.1 * fit.projected_area);  // a convex, nearly full domain

    // Sagittal profile along the condyle track, v = +-25 mm (low points 51 mm apart): the dwell
    // point is its lowest point, about 6 mm above the insert frame's origin (the mesh's lowest y
    // is 5.9 mm), near mid-AP; the dish is concave with a sagittal radius near the README's
    // 57.5-59 mm (measured differently: a generous band), and rises by millimetres at +-18 mm.
    const ConvexHull& hull = fit.surface.hull();
    const double v = lateral ? 0.0255 : -0.0255;
    double uDwell = NAN, hDwell = INFINITY;
    for (double u = -0.030; u <= 0.030; u += 0.1e-3) {
      if (!hull.contains(Vec2(u, v))) continue;
      const double h = fit.surface.calcHeight(u, v);
      if (h < hDwell) {
        hDwell = h;
        uDwell = u;
      }
    }
    const double du = 2e-3;
    const double huu = (fit.surface.calcHeight(uDwell + du, v) - 2 * hDwell +
                        fit.surface.calcHeight(uDwell - du, v)) /
                       (du * du);
    const double riseAnterior = fit.surface.calcHeight(uDwell + 0.018, v) - hDwell;
    const double risePosterior = fit.surface.calcHeight(uDwell - 0.018, v) - hDwell;
    std::printf(
        "    track v = %.1f mm: dwell u = %.1f mm, height %.2f mm, sagittal radius %.1f mm, "
        "rise %.2f mm at 18 mm anterior, %.2f mm at 18 mm posterior\n",
        1e3 * v, 1e3 * uDwell, 1e3 * hDwell, 1e3 / huu, 1e3 * riseAnterior, 1e3 * risePosterior);
    EXPECT_NEAR(hDwell, 0.0060, 0.0005);
    EXPECT_NEAR(uDwell, 0.0, 0.008);
    EXPECT_GT(1.0 / huu, 0.040);
    EXPECT_LT(1.0 / huu, 0.090);
    EXPECT_GT(riseAnterior, 1.5e-3);
    EXPECT_LT(riseAnterior, 5e-3);
    EXPECT_GT(risePosterior, 1.5e-3);
    EXPECT_LT(risePosterior, 5e-3);
    // The plateau's surface normal at the dwell point is close to superior.
    EXPECT_GT(fit.surface.calcUnitNormal(uDwell, v).y(), 0.99);
  }
}

}  // namespace
}  // namespace tkasim
