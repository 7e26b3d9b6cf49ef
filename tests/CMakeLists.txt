include(GoogleTest)

add_executable(mapper_tests
  mapper/carmen_log_test.cpp
  mapper/map_io_test.cpp
  mapper/motion_model_test.cpp
  mapper/occupancy_grid_test.cpp
  mapper/options_test.cpp
  mapper/proposal_test.cpp
  mapper/rbpf_test.cpp
  mapper/relations_test.cpp
  mapper/resampling_test.cpp
  mapper/scan_matcher_test.cpp
  mapper/trajectory_tree_test.cpp)
target_include_directories(mapper_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mapper_tests PRIVATE
  RBPF_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  RBPF_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(mapper_tests PRIVATE rbpf::mapper rbpf_warnings octomap::octomap GTest::gmock GTest::gtest_main)
gtest_discover_tests(mapper_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The command-line tools: bad input is one clear line and exit code 2.
add_test(NAME apps.slam_missing_log
  COMMAND rbpf-slam --log ${CMAKE_CURRENT_BINARY_DIR}/no_such.clf --out ${CMAKE_CURRENT_BINARY_DIR}/out_missing)
set_tests_properties(apps.slam_missing_log PROPERTIES
  PASS_REGULAR_EXPRESSION "no_such.clf: cannot open log file")
add_test(NAME apps.slam_unknown_key
  COMMAND rbpf-slam --log ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.clf --set nosuchkey=1 --out ${CMAKE_CURRENT_BINARY_DIR}/out_key)
set_tests_properties(apps.slam_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "unknown key 'nosuchkey'")
add_test(NAME apps.slam_strict_bad_line
  COMMAND rbpf-slam --strict --log ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.clf --out ${CMAKE_CURRENT_BINARY_DIR}/out_strict)
set_tests_properties(apps.slam_strict_bad_line PROPERTIES PASS_REGULAR_EXPRESSION "tiny.clf:6: ")
add_test(NAME apps.slam_tiny_log
  COMMAND rbpf-slam --log ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.clf --particles 3 --out ${CMAKE_CURRENT_BINARY_DIR}/out_tiny)
set_tests_properties(apps.slam_tiny_log PROPERTIES PASS_REGULAR_EXPRESSION "scans read 3, processed [0-9]+, malformed 1")
add_test(NAME apps.eval_missing_file
  COMMAND rbpf-eval --relations ${CMAKE_CURRENT_BINARY_DIR}/none.relations --trajectory ${CMAKE_CURRENT_BINARY_DIR}/none.txt)
set_tests_properties(apps.eval_missing_file PROPERTIES PASS_REGULAR_EXPRESSION "none.relations: cannot open file")
foreach(t apps.slam_missing_log apps.slam_unknown_key apps.slam_strict_bad_line apps.eval_missing_file)
  # PASS_REGULAR_EXPRESSION ignores the exit code; a wrapper checks it is exactly 2.
  add_test(NAME ${t}.exit2 COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh 2 $<TARGET_FILE:rbpf-slam> $<TARGET_FILE:rbpf-eval> ${t} ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

if(RBPF_BUILD_BENCHMARKS)
  add_executable(mapper_bench bench/mapper_bench.cpp)
  target_link_libraries(mapper_bench PRIVATE rbpf::mapper benchmark::benchmark_main)
endif()
