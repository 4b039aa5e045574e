find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tier; ctest labels select the tier. damsph_tests builds
# them all with the executable (scripts/test.sh), without the benchmarks.
add_custom_target(damsph_tests)
add_dependencies(damsph_tests damsph)
function(damsph_test name label)
  add_executable(${name} ${ARGN})
  add_dependencies(damsph_tests ${name})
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
  unit/test_kernel_correction.cpp unit/test_obstacles.cpp unit/test_stl.cpp
  unit/test_water_level.cpp unit/test_floating.cpp unit/test_repulsive.cpp unit/test_pair_terms.cpp
  unit/test_memory.cpp unit/test_leaks.cpp unit/test_vtu.cpp unit/test_checks.cpp unit/test_walls.cpp
  unit/test_shifting.cpp unit/test_thread_ranges.cpp unit/test_exact_sum.cpp
  unit/test_bisection.cpp)
damsph_test(regression_tests regression
  regression/test_still_water.cpp regression/test_determinism.cpp regression/test_cli.cpp
  regression/test_cases.cpp regression/test_numerics.cpp regression/test_moving_gate.cpp
  regression/test_forces.cpp regression/test_study_cases_2d.cpp regression/test_floating.cpp
  regression/test_sweep.cpp regression/test_sampling.cpp
  regression/test_restart.cpp regression/test_install.cpp regression/test_sensors.cpp)
add_dependencies(regression_tests damsph)
# test_install.cpp installs this build tree and checks --version's build type.
target_compile_definitions(regression_tests PRIVATE DAMSPH_BUILD_DIR="${PROJECT_BINARY_DIR}"
                                                    DAMSPH_CMAKE="${CMAKE_COMMAND}"
                                                    DAMSPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# MPI ranks (tests/mpi/): the split, and runs under mpirun compared with the
# plain run (skipped in a build without MPI). Labels mpi and regression.
damsph_test(mpi_tests mpi mpi/test_split.cpp mpi/test_mpi_runs.cpp)
add_dependencies(mpi_tests damsph)
# Run by mpi_tests under mpirun: the decomposed ranks' neighbour lists
# against the whole store's (tests/mpi/halo_check.cpp).
add_executable(mpi_halo_check mpi/halo_check.cpp)
target_link_libraries(mpi_halo_check PRIVATE damsph::core)
damsph_set_warnings(mpi_halo_check)
add_dependencies(mpi_tests mpi_halo_check)
add_dependencies(damsph_tests mpi_halo_check)
target_compile_definitions(mpi_tests PRIVATE DAMSPH_HALO_CHECK="$<TARGET_FILE:mpi_halo_check>")
# Discovery passes one label only; the second goes on after it (run by ctest
# after the discovered tests' own file, which lists them in mpi_tests_TESTS).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mpi_tests_labels.cmake
     "set_tests_properties(\${mpi_tests_TESTS} PROPERTIES LABELS \"mpi;regression\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/mpi_tests_labels.cmake)
target_compile_definitions(mpi_tests PRIVATE DAMSPH_MPIEXEC="$<IF:$<BOOL:${MPIEXEC_EXECUTABLE}>,${MPIEXEC_EXECUTABLE},mpirun>")
damsph_test(validation_quick_tests validation_quick validation/test_martin_moyce.cpp)
# Full validation (finer resolutions, on demand: scripts/validate-full.sh).
damsph_test(validation_full_tests validation_full validation/test_martin_moyce.cpp
  validation/test_shifting_clumps.cpp)
target_compile_definitions(validation_full_tests PRIVATE DAMSPH_FULL_VALIDATION=1)

# Reading frames back as ParaView would (VTK's own reader), in Debian's Python.
find_program(DAMSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

# The C++ examples of docs/ARCHITECTURE.md compile against the library's
# headers, with the library's include paths, definitions and options (those
# of its dependencies included; the compiler's own include folders are left
# out, and OpenMP's flag, a per-language option, is given here); see
# tests/doc_examples.py.
if(DAMSPH_PYTHON)
  set(doc_inc "$<TARGET_PROPERTY:damsph_core,INCLUDE_DIRECTORIES>")
  set(doc_def "$<TARGET_PROPERTY:damsph_core,COMPILE_DEFINITIONS>")
  add_test(NAME doc_examples
           COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples.py
                   ${PROJECT_SOURCE_DIR}/docs/ARCHITECTURE.md ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/doc_examples ${CMAKE_CXX_COMPILER}
                   "$<JOIN:${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES},:>" ${OpenMP_CXX_FLAGS}
                   "$<$<BOOL:${doc_inc}>:-I$<JOIN:${doc_inc},;-I>>"
                   "$<$<BOOL:${doc_def}>:-D$<JOIN:${doc_def},;-D>>"
                   "$<TARGET_PROPERTY:damsph_core,COMPILE_OPTIONS>" -Werror
           COMMAND_EXPAND_LISTS)
  set_tests_properties(doc_examples PROPERTIES LABELS unit)
endif()
# Each script gets the damsph executable and the source folder. COST (about
# the seconds on one thread) makes `ctest -j` start the longest tests first.
function(damsph_python_test name script)
  add_test(NAME ${name} COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/${script}
                                $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS regression)
endfunction()
if(DAMSPH_PYTHON)
  damsph_python_test(vtu_readback test_vtu_readback.py)
  if(DAMSPH_MPI)
    # A run on several ranks writes parallel sets (.pvtu), read back with VTK.
    add_test(NAME pvtu_readback COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_pvtu_readback.py
                                        $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR}
                                        $<IF:$<BOOL:${MPIEXEC_EXECUTABLE}>,${MPIEXEC_EXECUTABLE},mpirun>)
    set_tests_properties(pvtu_readback PROPERTIES LABELS "mpi;regression")
  endif()
  damsph_python_test(plot_run test_plot_run.py)
  damsph_python_test(study_kernels test_study_kernels.py)
  damsph_python_test(geometry_command test_geometry_command.py)
  damsph_python_test(profile_errors test_profile_errors.py)
  damsph_python_test(validate_3d_report test_validate_3d_report.py)
  damsph_python_test(validate_3d_quick test_validate_3d.py)
  set_tests_properties(validate_3d_quick PROPERTIES LABELS validation_quick COST 250)
  damsph_python_test(sweep_stats test_sweep_stats.py)
  damsph_python_test(sweep_report test_sweep_report.py)
  damsph_python_test(sweep_compare test_sweep_compare.py)
  # The column-array study end to end on its --quick subset: 5 runs, about 9.5 CPU minutes
  # (so about 5 minutes on two free cores; longer on a loaded machine, hence the timeout).
  add_test(NAME sweep_quick COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sweep_quick.py
                                    $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_quick PROPERTIES LABELS validation_quick TIMEOUT 1500 COST 600)
endif()

# Validation suites: the manifest reader's errors (regression), the 2D
# report on synthetic run folders, and `damsph validate 2d --quick` end to
# end (runs 1a, 1b, 2 and 5 at the quick spacings, the report, and the
# errors of 1a / 1b against Ritter / Stoker; a few minutes on 2 cores).
target_sources(regression_tests PRIVATE regression/test_validate_suite.cpp)
if(DAMSPH_PYTHON)
  damsph_python_test(validate_2d_report test_validate_2d_report.py)
  damsph_python_test(lobovsky_report test_lobovsky_report.py)
  add_test(NAME validate_2d_quick COMMAND ${DAMSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_validate_2d_quick.py
                                          $<TARGET_FILE:damsph> ${PROJECT_SOURCE_DIR})
  set_tests_properties(validate_2d_quick PROPERTIES LABELS validation_quick TIMEOUT 1200 COST 450)
endif()
