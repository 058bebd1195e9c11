# The motive command line and interactive shell: one command table for both.
file(GLOB MOTIVE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER MOTIVE_APP_SOURCES EXCLUDE REGEX "main\\.cc$")
motive_add_library(app UNITY
  SOURCES ${MOTIVE_APP_SOURCES}
  LINK motive_samples motive_exporters motive_store motive_render motive_reasoning
       CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_LINK ${READLINE_LIBRARY} ${CMAKE_DL_LIBS})
if(TARGET motive_app AND MOTIVE_APP_SOURCES)
  target_include_directories(motive_app PRIVATE ${READLINE_INCLUDE_DIR})
endif()
# The rnn method comes from libmotive_rnn.so (reasoning/CMakeLists.txt),
# loaded with dlopen when used (app/rnn_module.h): motive does not link it,
# but building motive builds it, next to the executable.
# Installed, motive goes to bin/ and the module to lib/motive/; the loader
# finds it there through the path from one to the other.
include(GNUInstallDirs)
set(MOTIVE_RNN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/motive)
file(RELATIVE_PATH MOTIVE_RNN_MODULE_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${MOTIVE_RNN_INSTALL_DIR})
# (Its own translation unit: the definitions are its alone.)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/rnn_module.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
  COMPILE_DEFINITIONS
  "MOTIVE_RNN_MODULE_NAME=\"$<TARGET_FILE_NAME:motive_rnn>\";MOTIVE_RNN_MODULE_BUILD_PATH=\"$<TARGET_FILE:motive_rnn>\";MOTIVE_RNN_MODULE_FROM_BIN=\"${MOTIVE_RNN_MODULE_FROM_BIN}\"")
add_executable(motive main.cc)
target_link_libraries(motive PRIVATE motive_app)
add_dependencies(motive motive_rnn)
motive_set_warnings(motive)
install(TARGETS motive RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS motive_rnn LIBRARY DESTINATION ${MOTIVE_RNN_INSTALL_DIR})
