// The geometry of a design before it runs, for `tkasim geometry design` and
// scripts/plot_design.py: every contact surface (sampled as a triangle mesh over its hull, with
// the hull outline), every cloud, the contact pairs, ligament bundles and muscle lines, placed
// at the run's initial pose (engine/sim/initial_pose.hpp: femur at the start flexion touching
// both plateaus, patella seated) and expressed in the tibial-component frame T (x anterior,
// y superior, z lateral for a right knee), in mm.
//
// JSON layout (format "tkasim-design", version 1):
//   { "format", "version", "name", "frame", "units": "mm",
//     "start_flexion_deg",
//     "bodies":   { "<body>": { "origin": [x, y, z], "rotation": [[3x3 R_TB rows]] } },
//     "surfaces": [ { "name", "body", "points": [[x, y, z], ...], "triangles": [[i, j, k], ...],
//                     "hull": [[x, y, z], ...] (closed outline, first point not repeated) } ],
//     "clouds":   [ { "name", "body", "points": [[x, y, z], ...], "area_mm2" } ],
//     "pairs":    [ { "name", "cloud", "surface" } ],
//     "ligaments":[ { "name", "bundle", "origin": [..], "insertion": [..] } ],
//     "muscles":  [ { "name", "origin": [..], "insertion": [..] } ] }
#pragma once

#include <string>

#include "engine/model/model_config.hpp"

namespace tkasim::study {

// Builds the model, finds its initial pose and returns the JSON text. spacing_mm: mesh spacing.
// Throws InputError for a model that cannot be built.
std::string formatDesignJson(const ModelConfig& config, const std::string& name, double spacing_mm);

}  // namespace tkasim::study
