// One contact pair: an area-weighted point cloud on body C against a height-field surface on
// body B (engine/MODEL.md section 4). The same code serves every pair; pairs differ only in data.
// For each cloud point P (area A):
//   1. p_S = X_SC p_C   (X_SC = (X_WB X_BS)^-1 X_WC);
//   2. early rejection: skip when y_S > heightBound (the point is above the whole surface) or
//      above its grid cell's bound (height_surface.hpp); with `blocks` (cloud_blocks.hpp), whole
//      blocks of points that clear the bound are skipped before the per-point loop;
//   3. skip when (u, v) = (x_S, z_S) is outside the hull (off the grid and beyond the hull's
//      grown box, HeightSurface::isBeyondHull, without the hull's edge loop);
//   4. d = h(u, v) - y_S; skip when d <= 0;
//   5. F = (law normal force along g) + friction (see contact_law.hpp), with the penetration rate
//      d_dot = -g . v_rel and v_rel the velocity of P on C relative to the coincident point on B;
//   6. +F acts on C at P and -F on B at P (Newton's third law holds point by point).
// Results: the wrenches on both bodies (about their origins, in W) and a ContactSummary.
#pragma once

#include <string>

#include "engine/common/body_motion.hpp"
#include "engine/contact/cloud_blocks.hpp"
#include "engine/contact/contact_law.hpp"
#include "engine/geometry/height_surface.hpp"
#include "engine/geometry/point_cloud.hpp"

namespace tkasim {

struct ContactSummary {
  Vec3 force_W = Vec3::Zero();   // total force on the cloud's body [N], in W
  Vec3 force_S = Vec3::Zero();   // the same in the surface frame [N]
  double normal_force = 0.0;     // sum of |normal force| [N]
  Vec3 cop_S = Vec3::Zero();     // centre of pressure on the surface, in S [m] (0 if no contact)
  double area = 0.0;             // sum of the areas of points in contact [m^2]
  double max_penetration = 0.0;  // [m]
  int points_in_contact = 0;
  double elastic_energy = 0.0;  // U = sum A integral p dd [J]
};

struct ContactPairResult {
  BodyWrench on_cloud_body;
  BodyWrench on_surface_body;
  ContactSummary summary;
};

// Evaluates one pair. motion_C / motion_B: motions of the cloud's and surface's bodies.
// blocks: calcCloudBlocks(cloud) for block culling, or null; the result is bit-identical either
// way (culling only skips points the per-point tests reject).
ContactPairResult evaluateContactPair(const PointCloud& cloud, const HeightSurface& surface,
                                      const ContactLaw& law, const BodyMotion& motion_C,
                                      const BodyMotion& motion_B,
                                      const CloudBlocks* blocks = nullptr);

}  // namespace tkasim
