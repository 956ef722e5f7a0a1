# tests of study/export/ (ParaView export, design pictures); they run the built `tkasim` on a
# short real run (tests/scripts/short_bend.toml).
tkasim_add_test(vtk_export_test SOURCES vtk_export_test.cpp LIBS tkasim_study)
target_compile_definitions(vtk_export_test PRIVATE TKASIM_EXECUTABLE="$<TARGET_FILE:tkasim>")
add_dependencies(vtk_export_test tkasim)
