# Pure computation: no SQLite, no GL, no video I/O.
file(GLOB MOTIVE_REASONING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER MOTIVE_REASONING_SOURCES EXCLUDE REGEX "_test\\.cc$|rnn_baseline\\.cc$")
motive_add_library(reasoning
  SOURCES ${MOTIVE_REASONING_SOURCES}
  LINK Eigen3::Eigen Threads::Threads
  PRIVATE_LINK ${OMPL_LIBRARIES} fcl Qhull::qhullcpp Qhull::qhull_r nlohmann_json::nlohmann_json)
target_include_directories(motive_reasoning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
