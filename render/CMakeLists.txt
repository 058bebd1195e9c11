# The only module with GL.
file(GLOB MOTIVE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motive_add_library(render UNITY
  SOURCES ${MOTIVE_RENDER_SOURCES}
  LINK motive_reasoning opencv_core opencv_imgproc
  PRIVATE_LINK PkgConfig::EGL PkgConfig::GLESV2 assimp::assimp)
