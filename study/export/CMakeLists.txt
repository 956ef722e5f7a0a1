# Pictures of runs and designs: the ParaView export (`tkasim export-vtk`) and the design geometry
# (`tkasim geometry design`). The helpers go into tkasim_study, the subcommands into tkasim.
target_sources(tkasim_study PRIVATE
  surface_mesh.cpp
  vtk_polydata_writer.cpp
  knee_scene.cpp
  run_frames.cpp
  vtk_export.cpp
  design_picture.cpp
)
target_sources(tkasim PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/export_vtk_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/design_picture_command.cpp
)
