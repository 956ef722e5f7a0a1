#include "engine/mesh/mesh_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "engine/common/input_error.hpp"

namespace tkasim {
namespace {

constexpr double kFineSamplesPerSpacing = 4.0;  // fine-sample lattice: spacing / 4
constexpr double kMaxFineSamples = 5e7;

struct Cell {
  std::int64_t i, j, k;
  bool operator==(const Cell&) const = default;
};

struct CellHash {
  std::size_t operator()(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(c.j) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.k) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// Accepted points bucketed in cubic cells of edge `cell` [m].
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}

  Cell cellOf(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)),
            static_cast<std::int64_t>(std::floor(p.y() / cell_)),
            static_cast<std::int64_t>(std::floor(p.z() / cell_))};
  }
  void insert(const Vec3& p, std::size_t index) { cells_[cellOf(p)].push_back(index); }

  // Index of the nearest stored point within `radius` (<= cell) of p, or -1; ties go to the
  // lowest index.
  long findNearest(const Vec3& p, const std::vector<Vec3>& points, double radius) const {
    const Cell c = cellOf(p);
    long best = -1;
    double best2 = radius * radius;
    for (std::int64_t di = -1; di <= 1; ++di) {
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          const auto it = cells_.find({c.i + di, c.j + dj, c.k + dk});
          if (it == cells_.end()) continue;
          for (std::size_t index : it->second) {
            const double d2 = (points[index] - p).squaredNorm();
            const auto li = static_cast<long>(index);
            if (d2 < best2 || (d2 == best2 && best >= 0 && li < best)) {
              best2 = d2;
              best = li;
            }
          }
        }
      }
    }
    return best;
  }

 private:
  double cell_;
  std::unordered_map<Cell, std::vector<std::size_t>, CellHash> cells_;
};

void requireRegion(const TriangleMesh& mesh, const MeshRegion& region, const std::string& name) {
  throwUnless(!region.empty(), "point cloud '" + name + "': region '" + region.name +
                                   "' of mesh '" + mesh.name + "' is empty");
}

}  // namespace

PointCloud calcVertexCloud(const TriangleMesh& mesh, const MeshRegion& region, std::string name,
                           std::string body, const Pose& X_BM) {
  requireRegion(mesh, region, name);
  std::vector<double> vertexArea(mesh.vertexCount(), 0.0);
  for (int t : region.triangles) {
    const double third = mesh.areas[static_cast<std::size_t>(t)] / 3.0;
    for (int v : mesh.triangles[static_cast<std::size_t>(t)]) {
      vertexArea[static_cast<std::size_t>(v)] += third;
    }
  }
  PointCloud cloud{std::move(name), std::move(body), {}, {}};
  for (std::size_t v = 0; v < vertexArea.size(); ++v) {
    if (vertexArea[v] <= 0) continue;
    cloud.p_B.push_back(X_BM * mesh.vertices_M[v]);
    cloud.area.push_back(vertexArea[v]);
  }
  return cloud;
}

PointCloud calcResampledCloud(const TriangleMesh& mesh, const MeshRegion& region, double spacing_m,
                              std::string name, std::string body, const Pose& X_BM) {
  requireRegion(mesh, region, name);
  throwUnless(std::isfinite(spacing_m) && spacing_m > 0,
              "point cloud '" + name + "': resampling spacing must be finite and > 0");
  const double fine = spacing_m / kFineSamplesPerSpacing;

  // Subdivision level per triangle, and a guard against absurd sample counts.
  std::vector<int> levels;
  levels.reserve(region.size());
  double total = 0.0;
  for (int t : region.triangles) {
    const auto ts = static_cast<std::size_t>(t);
    const Vec3 &a = mesh.getVertex(ts, 0), &b = mesh.getVertex(ts, 1), &c = mesh.getVertex(ts, 2);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const double k = std::max(1.0, std::ceil(longest / fine));
    total += k * k;
    throwUnless(total <= kMaxFineSamples,
                "point cloud '" + name + "': resampling spacing " + std::to_string(spacing_m) +
                    " m is too small for region '" + region.name + "' (more than 5e7 samples)");
    levels.push_back(static_cast<int>(k));
  }

  // 1. Fine samples: centroids of the k^2 sub-triangles of each triangle, in M.
  std::vector<Vec3> samples;
  std::vector<double> sampleArea;
  samples.reserve(static_cast<std::size_t>(total));
  sampleArea.reserve(static_cast<std::size_t>(total));
  for (std::size_t r = 0; r < region.size(); ++r) {
    const auto ts = static_cast<std::size_t>(region.triangles[r]);
    const Vec3& a = mesh.getVertex(ts, 0);
    const Vec3 eb = mesh.getVertex(ts, 1) - a, ec = mesh.getVertex(ts, 2) - a;
    const int k = levels[r];
    const double share = mesh.areas[ts] / (static_cast<double>(k) * k);
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        samples.push_back(a + ((i + 1.0 / 3) / k) * eb + ((j + 1.0 / 3) / k) * ec);  // upward
        sampleArea.push_back(share);
        if (i + j + 2 <= k) {  // the downward sub-triangle of the same lattice cell
          samples.push_back(a + ((i + 2.0 / 3) / k) * eb + ((j + 2.0 / 3) / k) * ec);
          sampleArea.push_back(share);
        }
      }
    }
  }

  // 2. Greedy Poisson-disk selection, 3. nearest-accepted area assignment.
  PointGrid grid(spacing_m);
  std::vector<Vec3> accepted;
  for (const Vec3& p : samples) {
    if (grid.findNearest(p, accepted, spacing_m) >= 0) continue;
    grid.insert(p, accepted.size());
    accepted.push_back(p);
  }
  std::vector<double> area(accepted.size(), 0.0);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const long nearest = grid.findNearest(samples[s], accepted, spacing_m);
    TKASIM_DEMAND(nearest >= 0);  // every rejected sample had an accepted one within spacing
    area[static_cast<std::size_t>(nearest)] += sampleArea[s];
  }

  PointCloud cloud{std::move(name), std::move(body), {}, {}};
  cloud.p_B.reserve(accepted.size());
  for (std::size_t k = 0; k < accepted.size(); ++k) {
    cloud.p_B.push_back(X_BM * accepted[k]);
    cloud.area.push_back(area[k]);
  }
  return cloud;
}

}  // namespace tkasim
