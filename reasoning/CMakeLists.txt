# Pure computation: no SQLite, no GL, no video I/O.
file(GLOB MOTIVE_REASONING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER MOTIVE_REASONING_SOURCES EXCLUDE REGEX "_test\\.cc$|rnn_baseline\\.cc$")
motive_add_library(reasoning
  SOURCES ${MOTIVE_REASONING_SOURCES}
  LINK Eigen3::Eigen Threads::Threads
  PRIVATE_LINK ${OMPL_LIBRARIES} fcl Qhull::qhullcpp Qhull::qhull_r nlohmann_json::nlohmann_json)
target_include_directories(motive_reasoning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# The rnn baseline: the only code with LibTorch, in a library of its own so
# that its (large) headers are compiled once, in one translation unit.
find_package(Torch REQUIRED)
add_library(motive_rnn STATIC ${CMAKE_CURRENT_SOURCE_DIR}/rnn_baseline.cc)
target_link_libraries(motive_rnn PUBLIC motive_reasoning PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(motive_rnn SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
motive_set_warnings(motive_rnn)
