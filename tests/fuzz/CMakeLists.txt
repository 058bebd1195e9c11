# libFuzzer targets for the readers of untrusted input: the bundle files, the
# PLY mesh reader, the shell's command-line splitter and the rest of a shell
# line up to running it, the `find` filter language and --set assignments
# (docs/reliability.md). Those of the command line link the whole app
# (motive_app). Clang only; the
# libraries must be instrumented too, so configure the whole tree with
#   CXX=clang++-14 -DMOTIVE_FUZZ=ON -DMOTIVE_SANITIZE=ON
#   -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link
# as scripts/fuzz.sh does.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOTIVE_FUZZ needs clang (configure with CXX=clang++-14; see scripts/fuzz.sh)")
endif()

set(MOTIVE_FUZZ_TARGETS domain_json demo_json scene_camera scene_gt poses_csv models_info mesh_ply
                        shell_tokenizer shell_line find_query set_param)
set(MOTIVE_FUZZ_APP_TARGETS shell_tokenizer shell_line find_query set_param)
foreach(name ${MOTIVE_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(name IN_LIST MOTIVE_FUZZ_APP_TARGETS)
    target_link_libraries(fuzz_${name} PRIVATE motive_app)
  elseif(name STREQUAL "mesh_ply")
    # ParsePly lives in render and needs nothing above it.
    target_link_libraries(fuzz_${name} PRIVATE motive_render)
  else()
    target_link_libraries(fuzz_${name} PRIVATE motive_exporters)
  endif()
  motive_set_warnings(fuzz_${name})
endforeach()
