# File formats in and out: the dataset bundle reader, decisions, goals, PDDL,
# overlay video, BOP poses.
file(GLOB MOTIVE_EXPORTERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motive_add_library(exporters UNITY
  SOURCES ${MOTIVE_EXPORTERS_SOURCES}
  LINK motive_store motive_render motive_reasoning nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc
  PRIVATE_LINK PkgConfig::LIBAV PkgConfig::LIBPNG)
# The video reader's libav state types live in its anonymous namespace, which
# GCC only accepts in the file that defines them (-Wsubobject-linkage).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/video_reader.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
