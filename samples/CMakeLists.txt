# The mockup-kitchen dataset generator.
file(GLOB MOTIVE_SAMPLES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motive_add_library(samples UNITY
  SOURCES ${MOTIVE_SAMPLES_SOURCES}
  LINK motive_exporters motive_render motive_reasoning nlohmann_json::nlohmann_json
       opencv_core opencv_imgproc)
