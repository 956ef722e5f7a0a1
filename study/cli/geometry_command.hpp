// `tkasim geometry`: the set-up work a designer does with a CAD implant, as model-file sections.
//
//   tkasim geometry info MESH         sizes, boxes and distal low points of an STL, in the mesh
//                                     and in a component frame (to choose frames and boxes)
//   tkasim geometry surface MESH      select a region by normal and box, fit a height polynomial
//                                     (degree chosen by residual; RMS and max in um) with its
//                                     convex hull -> [geometry.surfaces."NAME"]
//   tkasim geometry trochlea MESH     the same in the trochlear frame (F rotated -45 deg about z,
//                                     height anterior-inferior) ->
//                                     [geometry.surfaces."femur.trochlea"]
//   tkasim geometry cloud MESH        an area-weighted point cloud of a region, mesh vertices or
//                                     resampled at a spacing -> [geometry.clouds."NAME"]
//   tkasim geometry ligaments CSV     OpenSim ligament fibres (dm.osim's ligaments.csv) grouped
//                                     into bundles in the component frames -> [ligaments.NAME]
//
// Placement (every mesh command): --stl-units, the component frame in the mesh
// (--frame-origin-mm, --frame-rotation-deg: body-fixed X-Y-Z), then --tilt-deg,
// --internal-deg, --varus-deg and --translate-mm of the component on its body
// (study/geometry/component_placement.hpp). Selection boxes and normals are in the component
// frame. Sections go to stdout or --output (--append to add to a file); the report goes to
// stderr. Lengths in mm, angles in degrees, residuals in um.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addGeometryCommand(CLI::App& app);

}  // namespace tkasim::study::cli
