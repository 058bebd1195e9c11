cmake_minimum_required(VERSION 3.20)
project(motive VERSION 0.1.0 LANGUAGES C CXX)

# Qhull's C++ headers do not compile as C++20 with GCC 12: stay on C++17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MOTIVE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MOTIVE_BUILD_BENCH "Build the benchmarks" ON)
# The test executables and most libraries compile their sources eight to a
# translation unit (CMake's unity build): the GoogleTest, JSON, Eigen and
# OpenCV templates they share are parsed and instantiated once a batch
# rather than once a file, which halves the tests' compile time
# (docs/performance.md, "Build and CI"). Sources therefore keep their
# file-local names distinct within a folder; OFF builds one translation unit
# per file (the same program).
option(MOTIVE_UNITY "Compile the tests' and libraries' sources in batches of 8 (unity build)" ON)
option(MOTIVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOTIVE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
option(MOTIVE_WERROR "Treat warnings in motive's own targets as errors" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MotiveHelpers)

if(MOTIVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# imgcodecs and videoio only for the tests, which check pictures and videos
# with OpenCV independently of motive's own PNG and libav code.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
# The overlay video's encoder and muxer (exporters/mp4_writer).
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
# PNG pictures (exporters/png_io): OpenCV's imgcodecs stays out of the tool.
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng16)
find_path(READLINE_INCLUDE_DIR readline/readline.h REQUIRED)
find_library(READLINE_LIBRARY readline REQUIRED)

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/motive/version.h @ONLY)

add_subdirectory(reasoning)
add_subdirectory(store)
add_subdirectory(render)
add_subdirectory(exporters)
add_subdirectory(samples)
add_subdirectory(app)

if(MOTIVE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MOTIVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MOTIVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
