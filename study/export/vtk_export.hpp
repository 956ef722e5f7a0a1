// `tkasim export-vtk`: one case of a results file as a ParaView time series. Writes
// DIR/<case>.pvd listing DIR/<case>_NNNN.vtp, one PolyData file per exported sample
// (knee_scene.hpp lists the pieces; ground frame, mm, N; the .pvd time steps are the samples'
// simulated times [s]). Open the .pvd in ParaView and play; colour by `body` or `force_N`,
// Glyph the contact_forces by `force`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace tkasim::study {

struct VtkExportOptions {
  std::filesystem::path input;   // results file
  std::string case_id;           // empty: the first case with a complete run
  std::filesystem::path output;  // folder; empty: next to the input, <stem>_<case>_vtk
  int frames = 100;              // at most this many samples, evenly spaced, first and last
                                 // included; 0: every sample
  double mesh_spacing_mm = 2.0;  // spacing of the surface meshes
};

struct VtkExportReport {
  std::string case_id;
  std::filesystem::path pvd;
  int frames = 0;
  std::size_t points_per_frame = 0;
  std::uintmax_t bytes = 0;  // total size of what was written
};

// Throws InputError for bad input (see RunFrames::load) and an unwritable folder.
VtkExportReport exportRunToVtk(const VtkExportOptions& options);

}  // namespace tkasim::study
