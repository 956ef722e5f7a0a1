// The normalised force-length curves of OpenSim's Millard2012EquilibriumMuscle, the muscle class
// of studies/models/dm_tka/dm.osim (Millard, Uchida, Seth & Delp 2013, J Biomech Eng 135:021005;
// OpenSim 4 ActiveForceLengthCurve, FiberForceLengthCurve and SmoothSegmentedFunctionFactory).
// Each curve is C2: a chain of quintic Bezier "corners". A corner from (x0, y0) with slope s0 to
// (x1, y1) with slope s1 has the control points
//   P0, P0 + c (C - P0) (twice), P1 + c (C - P1) (twice), P1,
// C the intersection of the two tangent lines and c = 0.1 + 0.8 curviness, so that it leaves
// each end along its tangent with zero curvature; x(u) is monotone, y(x) is found by solving
// x(u) = x for u in [0, 1]. Outside its first and last corner a curve continues along the end
// tangents. Lengths are normalised by the optimal fibre length, forces by the maximum isometric
// force.
#pragma once

#include <array>
#include <vector>

namespace tkasim {

struct QuinticCorner {
  std::array<double, 6> x{}, y{};
  double dydx0 = 0, dydx1 = 0;  // the end slopes (exact, for the extrapolation)
};

// The corner from (x0, y0), slope dydx0, to (x1, y1), slope dydx1, at curviness in [0, 1].
QuinticCorner makeQuinticCorner(double x0, double y0, double dydx0, double x1, double y1,
                                double dydx1, double curviness);

class SegmentedQuinticCurve {
 public:
  // Corners in increasing x, each starting where the previous one ends.
  explicit SegmentedQuinticCurve(std::vector<QuinticCorner> corners);
  double value(double x) const;
  double slope(double x) const;  // dy/dx

 private:
  std::vector<QuinticCorner> corners_;
  double slope_lo_ = 0, slope_hi_ = 0;
};

// Active force-length multiplier f_L(l~) >= 0, 1 at l~ = 1 (OpenSim 4 ActiveForceLengthCurve
// defaults: active from l~ = 0.4441 to 1.8123, transition 0.73, shallow ascending slope 0.8616,
// curviness 1), minimum_value the floor outside that range (OpenSim's default 0.1; dm.osim sets
// 0 for every muscle).
SegmentedQuinticCurve makeActiveForceLengthCurve(double minimum_value);
// Passive fibre force-length f_PE(l~): 0 for l~ <= 1, 1 at l~ = 1.7 (OpenSim 4
// FiberForceLengthCurve defaults, which dm.osim uses: strain 0 at zero force, 0.7 at one
// normalised force, stiffness 0.2 at low force and 2 / 0.7 at one, curviness 0.75).
SegmentedQuinticCurve makePassiveForceLengthCurve();

}  // namespace tkasim
