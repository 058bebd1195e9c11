# Small helpers that keep each folder's CMakeLists a few lines long.

# Warnings for motive's own targets (never for third-party headers, which are
# included as SYSTEM by their imported targets).
function(motive_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(MOTIVE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# motive_add_library(NAME SOURCES a.cc b.cc LINK dep1 dep2 [PRIVATE_LINK ...])
# Creates the static library motive_NAME; headers are included as
# "NAME/header.h" from the project root.
function(motive_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK;PRIVATE_LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    # A module whose sources are still to come: header-only until then.
    add_library(motive_${name} INTERFACE)
    target_include_directories(motive_${name} INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(motive_${name} INTERFACE ${ARG_LINK})
    return()
  endif()
  add_library(motive_${name} STATIC ${ARG_SOURCES})
  target_include_directories(motive_${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(motive_${name} PUBLIC ${ARG_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  motive_set_warnings(motive_${name})
endfunction()

# motive_add_test(MODULE NAME SOURCES a_test.cc LINK deps)
# One GoogleTest executable per call; each TEST is registered in ctest as
# MODULE/Suite.Name.
function(motive_add_test module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LINK} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    MOTIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MOTIVE_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MOTIVE_EXE="${PROJECT_BINARY_DIR}/app/motive")
  motive_set_warnings(${target})
  gtest_discover_tests(${target} TEST_PREFIX "${module}/" DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "MOTIVE_TEST=1")
endfunction()
