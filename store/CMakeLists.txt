# The only module with SQL.
file(GLOB MOTIVE_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
motive_add_library(store UNITY
  SOURCES ${MOTIVE_STORE_SOURCES}
  LINK motive_reasoning SQLite::SQLite3
  PRIVATE_LINK nlohmann_json::nlohmann_json)
