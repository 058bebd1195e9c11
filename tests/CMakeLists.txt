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
# A test source that checks pictures or videos with OpenCV's own reader and
# writer (independently of motive's libav-based ones: it includes
# opencv2/imgcodecs.hpp or opencv2/videoio.hpp) goes to a second executable
# of its module, test_MODULE_io, the only ones to link those two libraries:
# what they load (GDAL, GStreamer and some hundred more) costs every test
# process about 0.1 s of CPU at start, and ctest starts one process a test.
# (A source that starts to include one needs cmake to run again.)
foreach(module reasoning rnn store render exporters samples app e2e reliability)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  set(io_sources)
  foreach(source ${sources})
    file(STRINGS ${source} io_includes REGEX "^#include <opencv2/(imgcodecs|videoio)\\.hpp>")
    if(io_includes)
      list(APPEND io_sources ${source})
    endif()
  endforeach()
  if(io_sources)
    list(REMOVE_ITEM sources ${io_sources})
  endif()
  foreach(kind all io)
    set(kind_sources ${sources})
    if(kind STREQUAL "io")
      set(kind_sources ${io_sources})
    endif()
    if(NOT kind_sources)
      continue()
    endif()
    set(target test_${module}_${kind})
    motive_add_test(${module} ${kind} SOURCES ${kind_sources} LINK ${MOTIVE_TEST_LINK_${module}})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(kind STREQUAL "io")
      target_link_libraries(${target} PRIVATE opencv_imgcodecs opencv_videoio)
    endif()
    if(module STREQUAL "reasoning")
      # grid_neighbors_test.cc checks the planner's neighbour structure against OMPL's GNAT,
      # collision_decisive_test.cc the collision shortcuts against FCL alone.
      target_include_directories(${target} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
      target_link_libraries(${target} PRIVATE ${OMPL_LIBRARIES} fcl)
    endif()
    if(module STREQUAL "app" OR module STREQUAL "e2e" OR module STREQUAL "reliability")
      add_dependencies(${target} motive)
    endif()
  endforeach()
endforeach()
