# tests of study/optimize/ (`tkasim optimize`)
tkasim_add_test(optimization_spec_test SOURCES optimization_spec_test.cpp LIBS tkasim_study)
tkasim_add_test(run_measures_test SOURCES run_measures_test.cpp LIBS tkasim_study)
tkasim_add_test(optimization_run_test SOURCES optimization_run_test.cpp LIBS tkasim_study)
# Runs the built `tkasim` (a tiny real optimisation).
tkasim_add_test(optimize_cli_test SOURCES optimize_cli_test.cpp LIBS tkasim_study)
target_compile_definitions(optimize_cli_test PRIVATE TKASIM_EXECUTABLE="$<TARGET_FILE:tkasim>")
add_dependencies(optimize_cli_test tkasim)
