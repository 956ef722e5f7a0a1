// `tkasim geometry design [MODEL.toml] [-o FILE.json] [--mesh-spacing-mm S]`: the generated
// geometry of a design at its initial pose, in the tibial-component frame T [mm], as JSON
// (layout in study/export/design_picture.hpp) for scripts/plot_design.py. Without MODEL, the
// built-in default design. Default output: results/<model stem or 'default'>_design.json.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

// Adds the `design` subcommand to `tkasim geometry`.
void addDesignPictureCommand(CLI::App* geometry);

}  // namespace tkasim::study::cli
