# ctest's limits of the tests are made for the optimised build; under the sanitizers a test runs
# 3-5 times slower (more on a loaded machine), and every limit is TKASIM_TEST_TIMEOUT_SCALE times
# longer (the tests' own limits scale by TKASIM_TEST_TIME_SCALE, which scripts/test --sanitize
# sets: tests/study/tkasim_process.hpp). A limit only catches a hang.
if(TKASIM_SANITIZE)
  set(TKASIM_TEST_TIMEOUT_SCALE 6)
else()
  set(TKASIM_TEST_TIMEOUT_SCALE 1)
endif()
math(EXPR TKASIM_TEST_TIMEOUT_S "600 * ${TKASIM_TEST_TIMEOUT_SCALE}")
math(EXPR TKASIM_TEST_DISCOVERY_TIMEOUT_S "60 * ${TKASIM_TEST_TIMEOUT_SCALE}")

# tkasim_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest executable registered with ctest.
function(tkasim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TKASIM_DM_DATA_DIR="${TKASIM_DM_DATA_DIR}"
    TKASIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TKASIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT ${TKASIM_TEST_DISCOVERY_TIMEOUT_S}
                       PROPERTIES TIMEOUT ${TKASIM_TEST_TIMEOUT_S})
endfunction()

# tkasim_add_benchmark(NAME SOURCES... [LIBS ...]): one Google Benchmark program (not a test),
# with the main() of tests/bench/bench_main.cpp.
function(tkasim_add_benchmark name)
  if(NOT TKASIM_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/bench/bench_main.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tkasim_engine benchmark::benchmark)
endfunction()

# tkasim_check_layering(TARGET FILES... ALLOWED prefixes... [ALLOWED_HEADERS ...]
#                       [FORBIDDEN prefixes...]): before TARGET builds, checks that FILES
# include only headers under the ALLOWED folders (cmake/check_includes.cmake); the check re-runs
# when a file changes and fails the build on a forbidden include.
function(tkasim_check_layering target)
  cmake_parse_arguments(ARG "" "" "FILES;ALLOWED;ALLOWED_HEADERS;FORBIDDEN" ${ARGN})
  set(stamp "${CMAKE_CURRENT_BINARY_DIR}/${target}.layering")
  add_custom_command(
    OUTPUT "${stamp}"
    COMMAND ${CMAKE_COMMAND} "-DTARGET=${target}" "-DSOURCES=${ARG_FILES}"
            "-DALLOWED=${ARG_ALLOWED}" "-DALLOWED_HEADERS=${ARG_ALLOWED_HEADERS}"
            "-DFORBIDDEN=${ARG_FORBIDDEN}" "-DSTAMP=${stamp}"
            -P "${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake"
    DEPENDS ${ARG_FILES} "${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake"
    COMMENT "Checking the includes of ${target}" VERBATIM)
  add_custom_target(${target}_layering DEPENDS "${stamp}")
  add_dependencies(${target} ${target}_layering)
endfunction()

# tkasim_engine_library(FOLDER SOURCES... [DEPS folders...] [PRIVATE_DEPS folders...]
#                       [ALLOWED_HEADERS headers...] [LIBS ...]): the library tkasim_<FOLDER> of
# engine/<FOLDER>, linking the libraries of the engine folders it may use and LIBS. Its sources
# and headers may include only headers of engine/<FOLDER>, of the DEPS and PRIVATE_DEPS folders
# (and what those may include) and the single ALLOWED_HEADERS (checked by
# tkasim_check_layering). A library that links this one may include what DEPS allows, not what
# PRIVATE_DEPS does.
function(tkasim_engine_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS;ALLOWED_HEADERS;LIBS" ${ARGN})
  set(target tkasim_${folder})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  set(allowed "engine/${folder}/")
  set(passed_on "engine/${folder}/")
  foreach(dep IN LISTS ARG_DEPS ARG_PRIVATE_DEPS)
    get_property(dep_allowed GLOBAL PROPERTY TKASIM_LAYERS_${dep})
    list(APPEND allowed ${dep_allowed})
    if(dep IN_LIST ARG_DEPS)
      target_link_libraries(${target} PUBLIC tkasim_${dep})
      list(APPEND passed_on ${dep_allowed})
    else()
      target_link_libraries(${target} PRIVATE tkasim_${dep})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  list(REMOVE_DUPLICATES passed_on)
  set_property(GLOBAL PROPERTY TKASIM_LAYERS_${folder} ${passed_on})
  if(ARG_LIBS)
    target_link_libraries(${target} ${ARG_LIBS})
  endif()
  file(GLOB headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.hpp")
  list(TRANSFORM ARG_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  tkasim_check_layering(${target} FILES ${ARG_SOURCES} ${headers} ALLOWED ${allowed}
                        ALLOWED_HEADERS ${ARG_ALLOWED_HEADERS})
endfunction()
