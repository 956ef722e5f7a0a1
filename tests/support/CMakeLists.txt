# Shared analytic test systems (sphere-cap and toroidal clouds, dish surfaces, exact contact
# integrals by quadrature), used by the engine tests and the contact benchmark.
add_library(tkasim_test_support STATIC analytic_clouds.cpp)
target_link_libraries(tkasim_test_support PUBLIC tkasim_engine)
target_include_directories(tkasim_test_support PUBLIC ${PROJECT_SOURCE_DIR})
