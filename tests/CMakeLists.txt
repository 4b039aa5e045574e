find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tier; ctest labels select the tier.
function(damsph_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE damsph::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DAMSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DAMSPH_EXE="$<TARGET_FILE:damsph>")
  damsph_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

damsph_test(unit_tests unit
  unit/test_kernels.cpp unit/test_neighbours.cpp unit/test_case_file.cpp unit/test_geometry.cpp
  unit/test_integrators.cpp unit/test_density_filter.cpp unit/test_mdbc.cpp
  unit/test_kernel_correction.cpp unit/test_obstacles.cpp)
damsph_test(regression_tests regression
  regression/test_still_water.cpp regression/test_determinism.cpp regression/test_cli.cpp
  regression/test_cases.cpp regression/test_numerics.cpp regression/test_moving_gate.cpp)
add_dependencies(regression_tests damsph)
damsph_test(validation_quick_tests validation_quick validation/test_martin_moyce.cpp)
# Full validation (finer resolutions, on demand: scripts/validate-full.sh).
damsph_test(validation_full_tests validation_full validation/test_martin_moyce.cpp)
target_compile_definitions(validation_full_tests PRIVATE DAMSPH_FULL_VALIDATION=1)

# Reading frames back as ParaView would (VTK's own reader), in Debian's Python.
find_program(DAMSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DAMSPH_PYTHON)
  add_test(NAME vtu_readback
           COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_vtu_readback.py
                   $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(vtu_readback PROPERTIES LABELS regression)
  add_test(NAME plot_run
           COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot_run.py
                   $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(plot_run PROPERTIES LABELS regression)
  add_test(NAME study_kernels
           COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_study_kernels.py
                   $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(study_kernels PROPERTIES LABELS regression)
  add_test(NAME geometry_command
           COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_geometry_command.py
                   $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(geometry_command PROPERTIES LABELS regression)
endif()
