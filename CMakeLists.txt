cmake_minimum_required(VERSION 3.25)
project(damsph VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DAMSPH_NATIVE "Tune for this machine's CPU (-march=native); off for portable builds" OFF)
option(DAMSPH_BUILD_TESTS "Build the tests" ON)
option(DAMSPH_BUILD_BENCH "Build the benchmarks" ON)
option(DAMSPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

include(cmake/warnings.cmake)

add_library(damsph_core
  src/damsph/core/particles.cpp
  src/damsph/case/case_reader.cpp
  src/damsph/geometry/setup.cpp
  src/damsph/geometry/shapes.cpp
  src/damsph/geometry/stl.cpp
  src/damsph/io/files.cpp
  src/damsph/io/vtu.cpp
  src/damsph/output/water_level.cpp
  src/damsph/solver/floating.cpp
  src/damsph/solver/memory.cpp
  src/damsph/solver/simulation.cpp
  src/damsph/solver/run.cpp
  src/damsph/solver/run_folder.cpp
  src/damsph/solver/study.cpp
  src/damsph/solver/sweep.cpp
  src/damsph/solver/validate.cpp)
add_library(damsph::core ALIAS damsph_core)
target_include_directories(damsph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(damsph_core PUBLIC cxx_std_20)
target_compile_definitions(damsph_core PRIVATE DAMSPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(damsph_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt PRIVATE spdlog::spdlog tomlplusplus::tomlplusplus)
damsph_set_warnings(damsph_core)
if(DAMSPH_NATIVE)
  target_compile_options(damsph_core PUBLIC -march=native)
endif()
if(DAMSPH_SANITIZE)
  target_compile_options(damsph_core PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(damsph_core PUBLIC -fsanitize=address,undefined)
endif()

add_executable(damsph apps/damsph.cpp)
target_link_libraries(damsph PRIVATE damsph::core CLI11::CLI11)
# Where the plotting scripts live: the study commands call them for their PNGs.
target_compile_definitions(damsph PRIVATE DAMSPH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                                          DAMSPH_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
damsph_set_warnings(damsph)

if(DAMSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DAMSPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
