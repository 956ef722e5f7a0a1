// `tkasim export-vtk RUN.h5 [CASE] [-o DIR] [--frames N] [--mesh-spacing-mm S]`: one case of a
// results file as a ParaView time series (DIR/<case>.pvd and one .vtp per frame; the pieces
// are listed in study/export/knee_scene.hpp). Default DIR: <RUN stem>_<case>_vtk next to RUN.
#pragma once

#include <CLI/CLI.hpp>

namespace tkasim::study::cli {

void addExportVtkCommand(CLI::App& app);

}  // namespace tkasim::study::cli
