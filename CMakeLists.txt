cmake_minimum_required(VERSION 3.25)
project(damsph VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DAMSPH_NATIVE "Tune for this machine's CPU (-march=native); off for portable builds" OFF)
option(DAMSPH_BUILD_TESTS "Build the tests" ON)
option(DAMSPH_BUILD_BENCH "Build the benchmarks" ON)
option(DAMSPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(DAMSPH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(DAMSPH_SIMD_CLONES "Build the pair loop's batch maths for AVX2 and AVX-512 too, chosen at run time (off: SSE2 only, a faster build)" ON)
option(DAMSPH_CHECKS "Compile in the DAMSPH_CHECK invariant checks (always on in Debug builds)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# One case on several MPI ranks (src/damsph/parallel/, docs/mpi.md): on when
# MPI is found; OFF (or no MPI) builds the same solver, one rank per run.
if(NOT DEFINED DAMSPH_MPI OR DAMSPH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
  find_package(MPI COMPONENTS CXX)
endif()
option(DAMSPH_MPI "Run one case on several MPI ranks (mpirun)" ${MPI_CXX_FOUND})
if(DAMSPH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "DAMSPH_MPI=ON but no MPI for C++ was found (Debian: libopenmpi-dev)")
endif()

include(cmake/warnings.cmake)
include(cmake/version.cmake)
damsph_git_commit(DAMSPH_GIT_COMMIT)

add_library(damsph_core
  src/damsph/core/particles.cpp
  src/damsph/core/version.cpp
  src/damsph/case/case_reader.cpp
  src/damsph/case/lattice.cpp
  src/damsph/geometry/setup.cpp
  src/damsph/geometry/shapes.cpp
  src/damsph/geometry/stl.cpp
  src/damsph/io/checkpoint_file.cpp
  src/damsph/io/files.cpp
  src/damsph/io/json.cpp
  src/damsph/io/vtu.cpp
  src/damsph/nsearch/near_batch.cpp
  src/damsph/output/water_level.cpp
  src/damsph/output/writers.cpp
  src/damsph/parallel/ranks.cpp
  src/damsph/solver/batch.cpp
  src/damsph/solver/floating.cpp
  src/damsph/solver/manifest.cpp
  src/damsph/solver/memory.cpp
  src/damsph/solver/pair_loops/cubic_spline.cpp
  src/damsph/solver/pair_loops/gaussian.cpp
  src/damsph/solver/pair_loops/quadratic.cpp
  src/damsph/solver/pair_loops/wendland.cpp
  src/damsph/solver/simulation.cpp
  src/damsph/solver/decomposition.cpp
  src/damsph/solver/run.cpp
  src/damsph/solver/run_folder.cpp
  src/damsph/solver/study.cpp
  src/damsph/solver/sweep.cpp
  src/damsph/solver/validate.cpp)
add_library(damsph::core ALIAS damsph_core)
target_include_directories(damsph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(damsph_core PUBLIC cxx_std_20)
# Only version.cpp reads these, so a new commit recompiles one file.
set_source_files_properties(src/damsph/core/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "DAMSPH_VERSION=\"${PROJECT_VERSION}\";DAMSPH_GIT_COMMIT=\"${DAMSPH_GIT_COMMIT}\";DAMSPH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
target_link_libraries(damsph_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog tomlplusplus::tomlplusplus)
damsph_set_warnings(damsph_core)
if(DAMSPH_MPI)
  # Only ranks.cpp includes MPI, so MPI's compile flags go on that file
  # alone: the rest of the library compiles the same with and without MPI.
  target_link_libraries(damsph_core PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
  set_source_files_properties(src/damsph/parallel/ranks.cpp PROPERTIES
    COMPILE_DEFINITIONS "DAMSPH_MPI=1;$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_COMPILE_DEFINITIONS>"
    INCLUDE_DIRECTORIES "$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_INCLUDE_DIRECTORIES>"
    COMPILE_OPTIONS "$<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_COMPILE_OPTIONS>")
endif()
# The neighbour-selection kernel is compiled for SSE2, AVX2 and AVX-512 and
# picked at run time; without FMA contraction every clone gives the same bits.
set_source_files_properties(src/damsph/nsearch/near_batch.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# The pair loops' batch maths (physics/rates.hpp) vectorise with sqrt()
# as one instruction (no errno: r^2 >= 0 never sets it) and with the
# selects (kernel support, approaching pairs) as blends, not branches (no
# trapping FP: no FP exception is ever enabled). Neither changes a value.
set_source_files_properties(src/damsph/solver/pair_loops/cubic_spline.cpp src/damsph/solver/pair_loops/gaussian.cpp
  src/damsph/solver/pair_loops/quadratic.cpp src/damsph/solver/pair_loops/wendland.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
# The batch maths are also built for AVX2 and AVX-512 and picked at run time,
# like the neighbour selection; PUBLIC, as the
# tests that include rates.hpp build the same clones.
if(DAMSPH_SIMD_CLONES)
  target_compile_definitions(damsph_core PUBLIC DAMSPH_SIMD_CLONES=1)
  target_compile_options(damsph_core PUBLIC -ffp-contract=off)
else()
  target_compile_definitions(damsph_core PUBLIC DAMSPH_SIMD_CLONES=0)
endif()
if(DAMSPH_NATIVE)
  target_compile_options(damsph_core PUBLIC -march=native)
endif()
if(DAMSPH_CHECKS OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  # PUBLIC: the tests see whether the checks are compiled in.
  target_compile_definitions(damsph_core PUBLIC DAMSPH_CHECKS=1)
endif()
if(DAMSPH_SANITIZE)
  # Undefined behaviour stops the program (a failed test), not only a message.
  target_compile_options(damsph_core PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(damsph_core PUBLIC -fsanitize=address,undefined)
  # No forced inlining of the per-pair callbacks: it is for speed only, and
  # under the sanitizers it made each pair-loop file take 6-7 minutes to
  # compile (85 s without). The checked logic is the same.
  target_compile_definitions(damsph_core PUBLIC "DAMSPH_INLINE=")
endif()

add_executable(damsph apps/damsph.cpp)
target_link_libraries(damsph PRIVATE damsph::core CLI11::CLI11)
# The source tree: where a build-tree binary finds tools/ and cases/ (an
# installed one uses PREFIX/share/damsph/, see below).
target_compile_definitions(damsph PRIVATE DAMSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
damsph_set_warnings(damsph)

# `cmake --install build --prefix P`: P/bin/damsph and, beside it in
# P/share/damsph/, the plotting scripts, the shipped cases and the validation
# data the scripts read (tools/../data), so the tree can move anywhere.
install(TARGETS damsph RUNTIME DESTINATION bin)
install(DIRECTORY tools cases data DESTINATION share/damsph
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)

if(DAMSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DAMSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DAMSPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DAMSPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(fuzz)
  # The readers get coverage instrumentation, so the fuzzer sees their branches.
  target_compile_options(damsph_readers PRIVATE -fsanitize=fuzzer-no-link)
endif()
