// Contact geometry from CAD meshes, as model-file sections (engine/model/geometry_imports.hpp):
// what `tkasim geometry surface | trochlea | cloud` do with an STL.
//
// Frames: mesh M, component C, body B and the placement X_BM = X_BC X_MC^-1 as in
// study/geometry/component_placement.hpp; a surface frame S is given in the component frame by
// X_CS and written in the body as X_BS = X_BC X_CS.
//
// Selection (engine/mesh/mesh_region.hpp) is done in the component frame C, so that boxes and
// directions are anatomical and do not move with the placement adjustments: a triangle is taken
// when its normal is within max_angle of direction_C and its centroid lies in [box_min_C,
// box_max_C]; then small edge-connected components are dropped and, optionally, only the
// largest is kept. For a surface the box may instead be in the surface frame S (axes u, height,
// v), e.g. to cut the trochlear groove along its length.
//
// Surfaces: the region is fitted in S (engine/mesh/mesh_surface_fit.hpp: the lowest degree in
// [min_degree, max_degree] whose RMS residual is <= target_rms, else the smallest RMS; the
// convex hull of the projected vertices). Per fitted vertex the residual r = h(u, v) - h_vertex
// is kept for the residuals file (written in mm and um).
// Clouds (engine/mesh/mesh_cloud.hpp): area-weighted, one point per region vertex or resampled
// at a spacing (Poisson-disk); the areas sum to the region's area either way.
//
// Sections are written with full double precision for coefficients and hulls; cloud points are
// rounded to 1e-4 mm and areas to 1e-6 mm^2 (far below any mesh's accuracy). Every section is
// parsed back and built (engine/model/geometry_imports.hpp) before it is returned, so what this
// writes is what a model file reads.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/mesh/mesh_cloud.hpp"
#include "engine/mesh/mesh_region.hpp"
#include "engine/mesh/mesh_surface_fit.hpp"
#include "engine/mesh/stl_mesh.hpp"
#include "engine/model/model_params.hpp"
#include "study/geometry/component_placement.hpp"

namespace tkasim::study {

struct RegionSpec {
  std::string name;                  // for messages, e.g. "insert.medial_plateau"
  Vec3 direction_C = Vec3::UnitY();  // preferred normal, component frame (normalised)
  double max_angle_rad = std::numbers::pi / 2;
  Vec3 box_min_C = Vec3::Constant(-INFINITY);  // centroid box, component frame [m]
  Vec3 box_max_C = Vec3::Constant(INFINITY);
  double min_component_area_m2 = 0;
  bool keep_largest_component = false;
  // Select in the surface frame S instead of C: direction_C is still given in C, the box is in
  // S's axes (u, height, v). Only for surfaces.
  bool box_in_surface_frame = false;
};

struct SurfaceImportSpec {
  std::string name;              // e.g. "insert.medial_plateau"
  ComponentPlacement placement;  // placement.body is the surface's body
  Pose X_CS = Pose::identity();  // surface frame in the component frame
  RegionSpec region;
  int min_degree = 2;
  int max_degree = 8;
  double target_rms_m = 5e-6;
  std::string source;  // extra provenance text for the section's source line (may be empty)
};

// One fitted vertex: (u, v, height) in S [m] and residual h(u, v) - height [m].
struct FitSample {
  double u = 0, v = 0, height = 0, residual = 0;
};

struct SurfaceImport {
  MeshRegion region;
  MeshSurfaceFit fit;
  ImportedSurface section;
  std::vector<FitSample> samples;
};

struct CloudImportSpec {
  std::string name;  // e.g. "femur.medial_condyle"
  ComponentPlacement placement;
  RegionSpec region;
  double spacing_m = 1.6e-3;  // resampling spacing; 0: one point per region vertex
  std::string source;
};

struct CloudImport {
  MeshRegion region;
  PointCloud cloud;  // in the body frame, as written (rounded)
  ImportedCloud section;
};

// The region of a mesh that a spec selects (InputError naming mesh and region when it is empty).
// X_CS is the surface frame in C, used when region.box_in_surface_frame.
MeshRegion selectComponentRegion(const TriangleMesh& mesh, const RegionSpec& region,
                                 const ComponentPlacement& placement,
                                 const Pose& X_CS = Pose::identity());

// Throw InputError naming the mesh, the surface or cloud and what is wrong.
SurfaceImport importSurface(const TriangleMesh& mesh, const SurfaceImportSpec& spec);
CloudImport importCloud(const TriangleMesh& mesh, const CloudImportSpec& spec);

// The TOML text of the sections (formatGeometryImports), each preceded by nothing else.
std::string formatSurfaceSection(const std::string& name, const ImportedSurface& surface);
std::string formatCloudSection(const std::string& name, const ImportedCloud& cloud);

// Residuals file: CSV with header "surface,u_mm,v_mm,height_mm,residual_um", one row per
// fitted vertex.
std::string formatResidualsCsv(const std::string& name, const std::vector<FitSample>& samples,
                               bool with_header);

// One line per tried degree and the chosen fit, for the designer (RMS and max in um).
std::string describeSurfaceImport(const std::string& name, const SurfaceImport& s);
std::string describeCloudImport(const std::string& name, const CloudImport& c);

}  // namespace tkasim::study
