#include "engine/mesh/mesh_region.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <unordered_map>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {

// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::size_t> parent_, size_;
};

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// "(x, y, z)" of factor * p.
std::string formatVec(const Vec3& p, double factor) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", factor * p.x(), factor * p.y(),
                factor * p.z());
  return buf;
}

}  // namespace

MeshRegion selectAll(const TriangleMesh& mesh, std::string name) {
  MeshRegion region{std::move(name), {}, 0.0};
  region.triangles.resize(mesh.triangleCount());
  std::iota(region.triangles.begin(), region.triangles.end(), 0);
  region.area = mesh.calcTotalArea();
  return region;
}

std::vector<MeshRegion> calcConnectedComponents(const TriangleMesh& mesh,
                                                const MeshRegion& region) {
  const std::size_t n = region.triangles.size();
  DisjointSets sets(n);
  std::unordered_map<std::uint64_t, std::size_t> firstOwner;  // edge -> position in region
  firstOwner.reserve(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(region.triangles[k])];
    for (int e = 0; e < 3; ++e) {
      const auto [it, inserted] = firstOwner.try_emplace(edgeKey(tri[e], tri[(e + 1) % 3]), k);
      if (!inserted) sets.unite(k, it->second);
    }
  }
  std::unordered_map<std::size_t, std::size_t> componentOfRoot;
  std::vector<MeshRegion> components;
  for (std::size_t k = 0; k < n; ++k) {  // increasing triangle order within each component
    const std::size_t root = sets.find(k);
    const auto [it, inserted] = componentOfRoot.try_emplace(root, components.size());
    if (inserted) {
      components.push_back(
          {region.name + " component " + std::to_string(components.size()), {}, 0.0});
    }
    MeshRegion& c = components[it->second];
    const int t = region.triangles[k];
    c.triangles.push_back(t);
    c.area += mesh.areas[static_cast<std::size_t>(t)];
  }
  // Components were created in order of their lowest triangle, so a stable sort by area
  // breaks ties by that triangle.
  std::stable_sort(components.begin(), components.end(),
                   [](const MeshRegion& a, const MeshRegion& b) { return a.area > b.area; });
  return components;
}

MeshRegion selectRegion(const TriangleMesh& mesh, const RegionSelector& sel) {
  const std::string what = "region '" + sel.name + "' of mesh '" + mesh.name + "'";
  throwUnless(sel.direction_F.allFinite() && sel.direction_F.norm() > 0,
              what + ": the normal direction must be a finite non-zero vector");
  throwUnless(std::isfinite(sel.max_angle_rad) && sel.max_angle_rad >= 0 &&
                  sel.max_angle_rad <= std::numbers::pi,
              what + ": the normal angle must be in [0, 180] degrees");
  throwUnless(!sel.box_min_F.hasNaN() && !sel.box_max_F.hasNaN() &&
                  (sel.box_min_F.array() <= sel.box_max_F.array()).all(),
              what + ": the box needs min <= max on every axis");
  throwUnless(std::isfinite(sel.min_component_area_m2) && sel.min_component_area_m2 >= 0,
              what + ": the minimum component area must be finite and >= 0");

  const Vec3 d_F = sel.direction_F.normalized();
  // The 1e-12 slack makes a cone of exactly 90 deg include the perpendicular normals, which
  // cos(pi / 2) = 6e-17 would otherwise exclude.
  const double cosLimit = std::cos(sel.max_angle_rad) - 1e-12;
  const Pose X_FM = sel.X_MF.inverse();
  MeshRegion region{sel.name, {}, 0.0};
  std::size_t byNormal = 0;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const Vec3 n_F = X_FM.rotate(mesh.normals_M[t]);
    if (n_F.dot(d_F) < cosLimit) continue;
    ++byNormal;
    const Vec3 c_F = X_FM * mesh.calcCentroid(t);
    if ((c_F.array() < sel.box_min_F.array()).any() ||
        (c_F.array() > sel.box_max_F.array()).any()) {
      continue;
    }
    region.triangles.push_back(static_cast<int>(t));
    region.area += mesh.areas[t];
  }
  const std::size_t byBox = region.triangles.size();

  if (!region.empty() && (sel.keep_largest_component || sel.min_component_area_m2 > 0)) {
    std::vector<MeshRegion> components = calcConnectedComponents(mesh, region);
    if (sel.keep_largest_component) components.resize(1);
    region.triangles.clear();
    region.area = 0.0;
    for (const MeshRegion& c : components) {
      if (c.area < sel.min_component_area_m2) continue;
      region.triangles.insert(region.triangles.end(), c.triangles.begin(), c.triangles.end());
      region.area += c.area;
    }
    std::sort(region.triangles.begin(), region.triangles.end());
  }
  if (region.empty()) {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.4g", sel.max_angle_rad * 180.0 / std::numbers::pi);
    std::string message =
        what + " selects no triangles: of " + std::to_string(mesh.triangleCount()) + ", " +
        std::to_string(byNormal) + " have a normal within " + angle + " deg of " +
        formatVec(d_F, 1.0) + ", " + std::to_string(byBox) +
        " of those have their centroid in the box " + formatVec(sel.box_min_F, 1e3) + ".." +
        formatVec(sel.box_max_F, 1e3) + " mm";
    if (byBox > 0) message += ", and no component passes the component filter";
    throw InputError(message);
  }
  return region;
}

std::vector<int> calcRegionVertices(const TriangleMesh& mesh, const MeshRegion& region) {
  std::vector<int> vertices;
  vertices.reserve(3 * region.triangles.size());
  for (int t : region.triangles) {
    for (int v : mesh.triangles[static_cast<std::size_t>(t)]) vertices.push_back(v);
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

}  // namespace tkasim
