# File formats in and out: the dataset bundle reader, decisions, goals, PDDL,
# overlay video, BOP poses.
file(GLOB MOTIVE_EXPORTERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motive_add_library(exporters
  SOURCES ${MOTIVE_EXPORTERS_SOURCES}
  LINK motive_store motive_render motive_reasoning nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc
  PRIVATE_LINK PkgConfig::LIBAV PkgConfig::LIBPNG)
