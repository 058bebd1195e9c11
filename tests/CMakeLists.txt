# One GoogleTest executable per module folder; ctest names read module/Suite.Test.
set(MOTIVE_TEST_LINK_reasoning motive_reasoning)
# The rnn baseline's tests have their own executable: it alone loads
# LibTorch, so the reasoning suite (run under the sanitizers in CI) builds
# and starts without it.
set(MOTIVE_TEST_LINK_rnn motive_rnn)
set(MOTIVE_TEST_LINK_store motive_store)
set(MOTIVE_TEST_LINK_render motive_render)
set(MOTIVE_TEST_LINK_exporters motive_exporters)
set(MOTIVE_TEST_LINK_samples motive_samples)
set(MOTIVE_TEST_LINK_app motive_app)
set(MOTIVE_TEST_LINK_e2e motive_app)
set(MOTIVE_TEST_LINK_reliability motive_app)
foreach(module reasoning rnn store render exporters samples app e2e reliability)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(sources)
    motive_add_test(${module} all SOURCES ${sources} LINK ${MOTIVE_TEST_LINK_${module}})
    target_include_directories(test_${module}_all PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # Tests check videos with OpenCV's reader and writer, independently of
    # motive's own libav-based ones.
    target_link_libraries(test_${module}_all PRIVATE opencv_imgcodecs opencv_videoio)
    if(module STREQUAL "reasoning")
      # grid_neighbors_test.cc checks the planner's neighbour structure against OMPL's GNAT,
      # collision_decisive_test.cc the collision shortcuts against FCL alone.
      target_include_directories(test_${module}_all SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
      target_link_libraries(test_${module}_all PRIVATE ${OMPL_LIBRARIES} fcl)
    endif()
    if(module STREQUAL "app" OR module STREQUAL "e2e" OR module STREQUAL "reliability")
      add_dependencies(test_${module}_all motive)
    endif()
  endif()
endforeach()
