// The [geometry] section of a model file: surfaces and clouds imported from CAD meshes.
//   [geometry.surfaces."insert.medial_plateau"]
//   body = "insert"                    # body the surface is fixed on
//   origin_mm = [x, y, z]              # surface frame S in the body
//   rotation_deg = [rx, ry, rz]        # body-fixed X-Y-Z Euler angles of S
//   degree = 6
//   centre_mm = [u0, v0]               # polynomial normalisation
//   scale_mm = [su, sv]
//   coefficients_mm = [...]            # h [mm] over (s, t) = ((u-u0)/su, (v-v0)/sv)
//   hull_mm = [[u, v], ...]            # counter-clockwise
//   source = "..."                     # documentation
//   [geometry.clouds."femur.medial_condyle"]
//   body = "femur"
//   points_mm = [[x, y, z], ...]       # in the body frame
//   areas_mm2 = [...]                  # one per point
#pragma once

#include <string>

#include <toml++/toml.h>

#include "engine/geometry/height_surface.hpp"
#include "engine/geometry/point_cloud.hpp"
#include "engine/model/model_params.hpp"

namespace tkasim {

// Reads the [geometry] table; throws InputError naming file, line and key.
GeometryImports parseGeometryImports(const toml::table& geometry, const std::string& file);
// TOML text of the section (empty when there is nothing imported).
std::string formatGeometryImports(const GeometryImports& imports);

HeightSurface buildImportedSurface(const std::string& name, const ImportedSurface& s);
PointCloud buildImportedCloud(const std::string& name, const ImportedCloud& c);

}  // namespace tkasim
