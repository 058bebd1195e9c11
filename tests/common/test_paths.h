// Where the tests find the source tree, the build tree and the motive
// binary. The paths are compiled into one generated file per test
// executable (cmake/MotiveHelpers.cmake, generated/test_paths.cc), not into
// every translation unit as -D flags, so that a compiler cache (ccache with
// CCACHE_BASEDIR) serves the test sources of every checkout alike. Every
// test translation unit includes this header (-include).
#pragma once

const char* MotiveTestSourceDir();  ///< the repository root
const char* MotiveTestBinaryDir();  ///< the build folder
const char* MotiveTestExe();        ///< the build folder's app/motive

#define MOTIVE_SOURCE_DIR MotiveTestSourceDir()
#define MOTIVE_BINARY_DIR MotiveTestBinaryDir()
#define MOTIVE_EXE MotiveTestExe()
