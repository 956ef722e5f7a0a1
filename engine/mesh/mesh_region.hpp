// Articulating regions of a mesh: the triangles of, say, the medial plateau of an insert or the
// distal part of a femoral condyle, chosen by normal direction and a box.
//
// A RegionSelector works in a selection frame F, given by its pose X_MF in the mesh frame M
// (identity: select in mesh coordinates). Triangle t is selected when
//   1. its unit normal in F, n_F = R_MF^T n_M, is within max_angle_rad of the unit direction d_F:
//      n_F . d_F >= cos(max_angle_rad) - 1e-12   (the angle is in [0, pi]);
//   2. its centroid in F, c_F = X_MF^-1 c_M, lies in the closed box box_min_F <= c_F <= box_max_F
//      (componentwise, [m]; the default box is unbounded).
// Then, optionally, connected components are filtered. Two selected triangles are connected when
// they share an edge (two welded vertices); a component is a maximal connected set. Components of
// area below min_component_area_m2 are dropped (stray facets), and keep_largest_component keeps
// only the component of largest area (ties: the one holding the lowest triangle index).
//
// A MeshRegion lists triangle indices into its mesh in increasing order, with their total area.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/common/pose.hpp"
#include "engine/mesh/stl_mesh.hpp"

namespace tkasim {

struct RegionSelector {
  std::string name;                  // for messages, e.g. "medial plateau"
  Pose X_MF = Pose::identity();      // selection frame F in the mesh frame M
  Vec3 direction_F = Vec3::UnitY();  // preferred normal direction, in F (normalised on use)
  double max_angle_rad = std::numbers::pi / 2;  // allowed angle between normal and direction [rad]
  Vec3 box_min_F = Vec3::Constant(-INFINITY);   // centroid box in F [m]
  Vec3 box_max_F = Vec3::Constant(INFINITY);
  double min_component_area_m2 = 0.0;   // drop smaller edge-connected components [m^2]
  bool keep_largest_component = false;  // keep only the largest component
};

struct MeshRegion {
  std::string name;
  std::vector<int> triangles;  // indices into TriangleMesh::triangles, increasing
  double area = 0.0;           // total area [m^2]

  bool empty() const { return triangles.empty(); }
  std::size_t size() const { return triangles.size(); }
};

// Applies the selector (see the header comment). Throws InputError when the selector is invalid
// (direction zero or not finite, angle outside [0, pi], box with min > max) or when nothing is
// selected (the message gives the counts after each criterion, to show which one emptied it).
MeshRegion selectRegion(const TriangleMesh& mesh, const RegionSelector& selector);

// The region with every triangle of the mesh.
MeshRegion selectAll(const TriangleMesh& mesh, std::string name = "all");

// Edge-connected components of a region, ordered by decreasing area (ties: lowest first
// triangle index first); each lists its triangles in increasing order.
std::vector<MeshRegion> calcConnectedComponents(const TriangleMesh& mesh, const MeshRegion& region);

// The sorted, duplicate-free list of vertex indices used by the region's triangles.
std::vector<int> calcRegionVertices(const TriangleMesh& mesh, const MeshRegion& region);

}  // namespace tkasim
