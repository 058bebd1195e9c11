# The motive command line and interactive shell: one command table for both.
file(GLOB MOTIVE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER MOTIVE_APP_SOURCES EXCLUDE REGEX "main\\.cc$")
motive_add_library(app
  SOURCES ${MOTIVE_APP_SOURCES}
  LINK motive_samples motive_exporters motive_store motive_render motive_rnn motive_reasoning
       CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_LINK ${READLINE_LIBRARY})
if(TARGET motive_app AND MOTIVE_APP_SOURCES)
  target_include_directories(motive_app PRIVATE ${READLINE_INCLUDE_DIR})
endif()
add_executable(motive main.cc)
target_link_libraries(motive PRIVATE motive_app)
motive_set_warnings(motive)
