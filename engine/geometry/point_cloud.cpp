#include "engine/geometry/point_cloud.hpp"

#include <cmath>
#include <numeric>

#include "engine/common/input_error.hpp"

namespace tkasim {

double PointCloud::calcTotalArea() const {
  return std::accumulate(area.begin(), area.end(), 0.0);
}

void PointCloud::validate() const {
  throwUnless(!p_B.empty(), "point cloud '" + name + "' is empty");
  throwUnless(p_B.size() == area.size(), "point cloud '" + name + "' has " +
                                             std::to_string(p_B.size()) + " points but " +
                                             std::to_string(area.size()) + " areas");
  for (std::size_t k = 0; k < p_B.size(); ++k) {
    throwUnless(p_B[k].allFinite(),
                "point cloud '" + name + "': point " + std::to_string(k) + " is not finite");
    throwUnless(
        std::isfinite(area[k]) && area[k] > 0,
        "point cloud '" + name + "': area of point " + std::to_string(k) + " must be positive");
  }
}

}  // namespace tkasim
