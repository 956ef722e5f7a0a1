// An area-weighted point cloud fixed on a body: point k at p_B[k] [m] stands for area[k] [m^2]
// of the body's surface, so that summed contact force does not depend on the cloud's density.
#pragma once

#include <string>
#include <vector>

#include "engine/common/pose.hpp"

namespace tkasim {

struct PointCloud {
  std::string name;
  std::string body;
  std::vector<Vec3> p_B;     // point positions in the body frame [m]
  std::vector<double> area;  // area each point stands for [m^2], > 0

  std::size_t size() const { return p_B.size(); }
  double calcTotalArea() const;
  // Throws InputError when empty, sizes differ, or a point or area is not finite / not positive.
  void validate() const;
};

}  // namespace tkasim
