# Pure computation: no SQLite, no GL, no video I/O.
file(GLOB MOTIVE_REASONING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER MOTIVE_REASONING_SOURCES EXCLUDE REGEX "_test\\.cc$|rnn_baseline\\.cc$")
motive_add_library(reasoning UNITY
  SOURCES ${MOTIVE_REASONING_SOURCES}
  LINK Eigen3::Eigen Threads::Threads
  PRIVATE_LINK ${OMPL_LIBRARIES} fcl Qhull::qhullcpp Qhull::qhull_r nlohmann_json::nlohmann_json)
target_include_directories(motive_reasoning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# The rnn baseline: the only code with LibTorch, compiled once, in one
# translation unit, into the shared library libmotive_rnn.so. The reasoning
# tests link it; the motive executable does not: it dlopens the library only
# when the rnn method is used (app/rnn_module.h), since loading LibTorch's
# libraries costs every process about a second. It is written next to the
# executable, where the program looks for it.
#
# The library carries its own copy of the motive_reasoning objects it uses
# (hence -fPIC for motive_reasoning; -fno-semantic-interposition keeps that
# from costing the executable inlining between the library's own
# functions). --exclude-libs,ALL and hidden visibility keep that copy, and
# everything else but what rnn_baseline.h marks MOTIVE_RNN_API, out of the
# dynamic symbol table: the copy in the library and the one in the program
# that loads or links it never interpose on each other, so each side calls
# its own (identical: same sources, same build) code, and the objects passed
# between them are checked for the same layout (kRnnModuleAbi).
set_target_properties(motive_reasoning PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(motive_reasoning PRIVATE -fno-semantic-interposition)
find_package(Torch REQUIRED)
add_library(motive_rnn SHARED ${CMAKE_CURRENT_SOURCE_DIR}/rnn_baseline.cc)
target_link_libraries(motive_rnn PUBLIC motive_reasoning PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(motive_rnn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
set_target_properties(motive_rnn PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
target_link_options(motive_rnn PRIVATE -Wl,--exclude-libs,ALL)
if(NOT MOTIVE_SANITIZE)
  # Every symbol resolved at link time, not at dlopen (the sanitizer runtimes
  # live in the executable, so a sanitized build cannot ask for this).
  target_link_options(motive_rnn PRIVATE -Wl,--no-undefined)
endif()
motive_set_warnings(motive_rnn)
