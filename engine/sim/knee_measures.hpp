// Measures of one snapshot as output channels (results/README.md lists them): condyle lowest
// points, joint angles with the fluoroscopy sign conventions, forces, patellar kinematics.
// Lowest point of a parametric condyle (smooth, not a cloud point): the point of the swept
// surface whose outward normal is -y of T, i.e. n_F = R_TF^T (0, -1, 0); with
// sin psi = n_F.z and n(phi) = (n_F.x, n_F.y) / cos psi it is
// p_F = c_k + R_k n(phi) + (0, 0, ml) - R_c (n(phi), 0) + R_c n_F.
// Lowest point of an imported (CAD) condyle cloud: the lowest cloud point in T, refined by a
// weighted least-squares quadric y(x, z) = a + b x + c z + d x^2 + e x z + f z^2 over the points
// within 6 mm of it (weights (1 - r^2/R^2)^2, so points enter and leave smoothly) and taken at
// the quadric's minimum, so the AP position does not jump from one cloud point to the next.
#pragma once

#include <string>
#include <vector>

#include "engine/sim/knee_system.hpp"
#include "engine/sim/run_result.hpp"

namespace tkasim {

class KneeMeasures {
 public:
  explicit KneeMeasures(const KneeModel& model);
  // Appends one sample of every channel.
  void record(const KneeSnapshot& snapshot);
  std::vector<Channel> takeChannels() { return std::move(channels_); }
  // Lowest point of a condyle in T [m] (0 = medial, 1 = lateral).
  Vec3 calcLowestPoint_T(const KneeSnapshot& s, int side) const;

 private:
  std::size_t add(const std::string& name, const std::string& unit, const std::string& description);
  const KneeModel& model_;
  std::vector<Channel> channels_;
};

}  // namespace tkasim
