# Benchmarks: programs that print figures beside a reference measured in the
# same run. Run by bench/run.sh, never by ctest.
add_executable(bench_planning planning_bench.cc)
target_link_libraries(bench_planning PRIVATE motive_reasoning)
target_include_directories(bench_planning PRIVATE ${PROJECT_SOURCE_DIR}/tests)
motive_set_warnings(bench_planning)
