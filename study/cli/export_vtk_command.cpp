#include "study/cli/export_vtk_command.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

#include "study/cli/cli_support.hpp"
#include "study/export/vtk_export.hpp"

namespace tkasim::study::cli {
namespace {

struct ExportVtkCommandOptions {
  std::string input, case_id, output;
  int frames = 100;
  double mesh_spacing_mm = 2.0;
};

int runExportVtk(const ExportVtkCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  VtkExportOptions options;
  options.input = o.input;
  options.case_id = o.case_id;
  options.output = o.output;
  options.frames = o.frames;
  options.mesh_spacing_mm = o.mesh_spacing_mm;
  const VtkExportReport report = exportRunToVtk(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: %d frames of %zu points, %.1f MB in %.1f s, written to %s\n",
              report.case_id.c_str(), report.frames, report.points_per_frame,
              double(report.bytes) / 1e6, seconds, report.pvd.c_str());
  return 0;
}

}  // namespace

void addExportVtkCommand(CLI::App& app) {
  auto o = std::make_shared<ExportVtkCommandOptions>();
  CLI::App* c = app.add_subcommand(
      "export-vtk",
      "Write one case of a results file as a ParaView time series (.pvd + .vtp: implant "
      "surfaces and clouds, contact forces at their centres of pressure, ligaments, muscles; "
      "ground frame, mm, N)");
  c->add_option("results", o->input, "results file (HDF5) written by tkasim run/study/optimize")
      ->required();
  c->add_option("case", o->case_id, "case id (default: the first case with a complete run)");
  c->add_option("-o,--output", o->output,
                "output folder (default: <results stem>_<case>_vtk next to the results file)");
  c->add_option("--frames", o->frames,
                "at most this many frames, evenly spaced over the samples (0: every sample)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--mesh-spacing-mm", o->mesh_spacing_mm, "spacing of the surface meshes [mm]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->callback([o] { runCommand([&] { return runExportVtk(*o); }); });
}

}  // namespace tkasim::study::cli
