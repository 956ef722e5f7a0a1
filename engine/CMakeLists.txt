# The simulator library: geometry, contact, mesh import, model, dynamics, simulation.
# Each folder lists its own sources in its CMakeLists.txt (target_sources on tkasim_engine).
add_library(tkasim_engine)
target_include_directories(tkasim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tkasim_engine PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus
                      PRIVATE tkasim_sundials)
target_compile_definitions(tkasim_engine PUBLIC
  TKASIM_VERSION="${PROJECT_VERSION}" TKASIM_GIT_COMMIT="${TKASIM_GIT_COMMIT}")

foreach(dir common geometry contact mesh design dynamics model sim)
  add_subdirectory(${dir})
endforeach()
