include(GoogleTest)

add_executable(mapper_tests
  mapper/carmen_log_test.cpp
  mapper/consistency_test.cpp
  mapper/drift_test.cpp
  mapper/grid_ray_test.cpp
  mapper/json_test.cpp
  mapper/laser_odometry_test.cpp
  mapper/map_io_test.cpp
  mapper/motion_model_test.cpp
  mapper/odometry_calibration_test.cpp
  mapper/occupancy_grid_test.cpp
  mapper/options_test.cpp
  mapper/output_dir_test.cpp
  mapper/proposal_test.cpp
  mapper/rbpf_test.cpp
  mapper/relations_test.cpp
  mapper/resampling_test.cpp
  mapper/scan_matcher_test.cpp
  mapper/trajectory_tree_test.cpp
  mapper/worker_pool_test.cpp
  mapper/yaml_config_test.cpp)
target_include_directories(mapper_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mapper_tests PRIVATE
  RBPF_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  RBPF_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(mapper_tests PRIVATE rbpf::mapper rbpf_warnings octomap::octomap PNG::PNG GTest::gmock
  GTest::gtest_main)
gtest_discover_tests(mapper_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

add_executable(sim_tests
  sim/map_server_test.cpp
  sim/metrics_test.cpp
  sim/robot_test.cpp
  sim/simulator_test.cpp
  sim/world_test.cpp)
target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sim_tests PRIVATE
  RBPF_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sim_tests PRIVATE rbpf::sim rbpf::mapper rbpf_warnings GTest::gtest_main)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The decision library's tests; the simulator builds some of their fixtures (worlds, scans).
add_executable(exploration_tests exploration/frontier_test.cpp exploration/path_planner_test.cpp
  exploration/planner_test.cpp exploration/navigation_test.cpp
  exploration/entropy_test.cpp exploration/information_gain_test.cpp
  exploration/goal_supervisor_test.cpp
  exploration/suggest_test.cpp exploration/streaming_test.cpp)
target_include_directories(exploration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(exploration_tests PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(exploration_tests PRIVATE rbpf::exploration rbpf::sim rbpf_warnings
  GTest::gtest_main)
gtest_discover_tests(exploration_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

if(RBPF_HAVE_ROSBAG)
  add_executable(ros_io_tests ros_io/bag_test.cpp)
  target_include_directories(ros_io_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(ros_io_tests SYSTEM PRIVATE ${RBPF_ROSBAG_INCLUDE_DIRS})
  target_compile_definitions(ros_io_tests PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(ros_io_tests PRIVATE rbpf::ros_io rbpf::sim ${RBPF_ROSBAG_LIBRARIES}
    rbpf_warnings GTest::gtest_main)
  gtest_discover_tests(ros_io_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
endif()

# The simulated loop: the run, its record, the simulator's navigation, the strategy kit.
add_executable(loop_tests loop/exploration_run_test.cpp loop/sim_navigation_test.cpp
  loop/strategy_kit_test.cpp loop/trajectory_entropy_test.cpp)
target_include_directories(loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(loop_tests PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(loop_tests PRIVATE rbpf::loop rbpf_warnings GTest::gtest_main)
gtest_discover_tests(loop_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# The command-line tools: bad input is one clear line and exit code 2.
function(rbpf_app_test name code pattern)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh ${code} "${pattern}" ${ARGN})
endfunction()
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(bin ${CMAKE_CURRENT_BINARY_DIR}/app_tests)
set(worlds ${PROJECT_SOURCE_DIR}/worlds)
rbpf_app_test(apps.slam_missing_log 2 "no_such.clf: cannot open log file"
  $<TARGET_FILE:rbpf-slam> --log ${bin}/no_such.clf --out ${bin}/missing)
rbpf_app_test(apps.slam_unknown_key 2 "unknown key 'nosuchkey'"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --set nosuchkey=1 --out ${bin}/key)
rbpf_app_test(apps.slam_bad_estimate 2 "trajectoryEstimate' must be 'mean' or 'sample', got 'best'"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --set trajectoryEstimate=best --out ${bin}/est)
rbpf_app_test(apps.slam_strict_bad_line 2 "tiny.clf:6: "
  $<TARGET_FILE:rbpf-slam> --strict --log ${data}/tiny.clf --out ${bin}/strict)
rbpf_app_test(apps.slam_tiny_log 0 "scans read 3, processed [0-9]+, malformed 1"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --particles 3 --out ${bin}/tiny)
rbpf_app_test(apps.eval_missing_file 2 "none.relations: cannot open file"
  $<TARGET_FILE:rbpf-eval> --relations ${bin}/none.relations --trajectory ${bin}/none.txt)
rbpf_app_test(apps.sim_missing_world 2 "nowhere.yaml: cannot open world file"
  $<TARGET_FILE:rbpf-sim> --world ${bin}/nowhere.yaml --route ${worlds}/tiny/route.yaml --out ${bin}/sim0)
rbpf_app_test(apps.sim_bad_set 2 "key 'laser.noise' must be in \\[0, 10\\]"
  $<TARGET_FILE:rbpf-sim> --world ${worlds}/tiny/world.yaml --route ${worlds}/tiny/route.yaml
  --set laser.noise=-1 --out ${bin}/sim1)
rbpf_app_test(apps.sim_bad_seed 2 "--seed x: must be an integer in \\[0, 9223372036854775807\\]"
  $<TARGET_FILE:rbpf-sim> --world ${worlds}/tiny/world.yaml --route ${worlds}/tiny/route.yaml
  --seed x --out ${bin}/sim2)
rbpf_app_test(apps.sim_tiny 0 "route reached after [0-9.]+ s, [0-9.]+ m, [0-9]+ scans, 0 collisions"
  $<TARGET_FILE:rbpf-sim> --world ${worlds}/tiny/world.yaml --route ${worlds}/tiny/route.yaml
  --out ${bin}/sim_tiny)
# SLAM on the simulated log, scored against its ground truth (depends on the run above).
rbpf_app_test(apps.slam_on_sim 0 "scans read [0-9]+"
  $<TARGET_FILE:rbpf-slam> --log ${bin}/sim_tiny/log.clf --particles 5 --out ${bin}/slam_tiny)
rbpf_app_test(apps.eval_truth 0 "ATE [0-9.]+ m RMSE"
  $<TARGET_FILE:rbpf-eval> --truth ${bin}/sim_tiny/truth.txt --trajectory ${bin}/slam_tiny/trajectory.txt)
# The filter's stated uncertainty against the simulator's truth (NEES, stats.json).
rbpf_app_test(apps.slam_truth 0 "NEES \\(3 DOF, consistent: 3\\) median [0-9.e+]+.*truth in the 95 % region"
  $<TARGET_FILE:rbpf-slam> --log ${bin}/sim_tiny/log.clf --truth ${bin}/sim_tiny/truth.txt
  --particles 5 --out ${bin}/slam_tiny_truth)
# Bad truth files: one message naming the file (and line), exit 2.
rbpf_app_test(apps.slam_truth_nan 2 "truth_nan.txt:3: not a number"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --truth ${data}/truth_nan.txt --out ${bin}/truth_nan)
rbpf_app_test(apps.slam_truth_columns 2 "truth_columns.txt:1: expected 4 numbers \\(timestamp x y theta\\), found 3"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --truth ${data}/truth_columns.txt --out ${bin}/truth_columns)
rbpf_app_test(apps.slam_truth_missing 2 "truth_missing.txt: no pose at timestamp 103.000000 \\(the scan at .*tiny.clf:7\\)"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --truth ${data}/truth_missing.txt --out ${bin}/truth_missing)
rbpf_app_test(apps.slam_relations_absent 2 "no.relations: cannot open file"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --relations ${bin}/no.relations --out ${bin}/relations_absent)
rbpf_app_test(apps.slam_relations_unused 2 "none of its [0-9]+ relations has both timestamps"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --relations ${data}/one.relations --out ${bin}/relations_unused)
rbpf_app_test(apps.slam_truth_absent 2 "no_truth.txt: cannot open file"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --truth ${bin}/no_truth.txt --out ${bin}/truth_absent)
set_tests_properties(apps.slam_truth PROPERTIES DEPENDS apps.sim_tiny)
set_tests_properties(apps.slam_on_sim PROPERTIES DEPENDS apps.sim_tiny)
set_tests_properties(apps.eval_truth PROPERTIES DEPENDS apps.slam_on_sim)
# Agreement between runs of one log (here the filter's path and the truth), and a missing file.
rbpf_app_test(apps.eval_agreement 0 "worst [0-9.]+ m"
  $<TARGET_FILE:rbpf-eval> --agreement ${bin}/sim_tiny/truth.txt ${bin}/slam_tiny/trajectory.txt)
set_tests_properties(apps.eval_agreement PROPERTIES DEPENDS apps.slam_on_sim)
rbpf_app_test(apps.eval_agreement_missing 2 "nope3.txt: cannot open file"
  $<TARGET_FILE:rbpf-eval> --agreement ${bin}/sim_tiny/truth.txt ${bin}/nope3.txt)
if(RBPF_HAVE_ROSBAG)
  # One simulated run as a CARMEN log and as a bag: the same trajectory.txt from each.
  add_test(NAME apps.slam_bag_equals_log COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros_io/bag_vs_log_test.sh
    $<TARGET_FILE_DIR:rbpf-slam> ${PROJECT_SOURCE_DIR}/worlds/tiny/world.yaml
    ${PROJECT_SOURCE_DIR}/worlds/tiny/route.yaml ${CMAKE_CURRENT_BINARY_DIR}/app_tests/bag_vs_log)
  rbpf_app_test(apps.slam_bag_not_a_bag 2 "tiny.clf: cannot read as a ROS bag"
    $<TARGET_FILE:rbpf-slam> --bag ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.clf --out ${CMAKE_CURRENT_BINARY_DIR}/app_tests/notbag)
endif()
if(RBPF_HAVE_ROS AND RBPF_HAVE_ROSBAG)
  # Exploration through ROS alone: a master, the simulator node with its minimal move_base, the
  # explorer node with its own SLAM, on simulated time (tests/ros/closed_loop_test.sh).
  add_test(NAME ros.closed_loop_tiny COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/closed_loop_test.sh
    ${PROJECT_BINARY_DIR}/ros_node ${PROJECT_SOURCE_DIR}/worlds/tiny/world.yaml
    ${CMAKE_CURRENT_BINARY_DIR}/app_tests/ros_tiny slam 0.99)
  # The same on someone else's /map (mode map; a second node that only maps stands in for it).
  add_test(NAME ros.closed_loop_tiny_on_a_map COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/closed_loop_test.sh
    ${PROJECT_BINARY_DIR}/ros_node ${PROJECT_SOURCE_DIR}/worlds/tiny/world.yaml
    ${CMAKE_CURRENT_BINARY_DIR}/app_tests/ros_tiny_map map 0.99)
  # The installed package: roslaunch finds explore.launch and the node under PREFIX/share.
  add_test(NAME ros.launch_installed COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros/launch_test.sh
    ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/app_tests/ros_launch)
  set_tests_properties(ros.closed_loop_tiny ros.closed_loop_tiny_on_a_map ros.launch_installed
    PROPERTIES LABELS ros SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK ros)
endif()
rbpf_app_test(apps.slam_log_and_bag 2 "excludes"
  $<TARGET_FILE:rbpf-slam> --log ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.clf --bag x.bag --out ${CMAKE_CURRENT_BINARY_DIR}/app_tests/both)
rbpf_app_test(apps.slam_no_input 2 "one of --log and --bag is required"
  $<TARGET_FILE:rbpf-slam> --out ${CMAKE_CURRENT_BINARY_DIR}/app_tests/none)
rbpf_app_test(apps.eval_truth_missing 2 "nope.txt: cannot open file"
  $<TARGET_FILE:rbpf-eval> --truth ${bin}/nope.txt --trajectory ${bin}/nope2.txt)

rbpf_app_test(apps.explore_bad_strategy 2 "unknown strategy 'magic'"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --strategy magic --out ${bin}/ex0)
rbpf_app_test(apps.explore_bad_world_key 2 "unknown key 'laser.colour'"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --set laser.colour=1 --out ${bin}/ex1)
# Command lines (CLI11): --help with the defaults, --version, --print-config, usage errors.
rbpf_app_test(apps.explore_help 0 "--strategy TEXT .*\\(default frontier\\)"
  $<TARGET_FILE:rbpf-explore> --help)
rbpf_app_test(apps.slam_help 0 "--particles TEXT .*\\(default 30\\)" $<TARGET_FILE:rbpf-slam> --help)
rbpf_app_test(apps.study_help 0 "--jobs TEXT" $<TARGET_FILE:rbpf-study> run --help)
rbpf_app_test(apps.explore_version 0 "^rbpf-explore [0-9]+\\.[0-9]+\\.[0-9]+"
  $<TARGET_FILE:rbpf-explore> --version)
rbpf_app_test(apps.explore_print_config 0 "    alpha: 250"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --set explore.ig.alpha=250
  --print-config)
rbpf_app_test(apps.slam_print_config 0 "^particles: 7"
  $<TARGET_FILE:rbpf-slam> --log ${data}/tiny.clf --particles 7 --print-config)
rbpf_app_test(apps.explore_unknown_option 2 "usage: The following argument was not expected: --bogus"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --bogus)
rbpf_app_test(apps.explore_no_world 2 "usage: --world is required"
  $<TARGET_FILE:rbpf-explore> --out ${bin}/ex2)
rbpf_app_test(apps.explore_set_suggests 2 "unknown key 'explore.maxDistanc' \\(did you mean 'explore.maxDistance'\\?\\)"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --set explore.maxDistanc=5 --out ${bin}/ex3)
rbpf_app_test(apps.study_no_command 2 "usage: A subcommand is required" $<TARGET_FILE:rbpf-study>)
rbpf_app_test(apps.explore_tiny 0 "frontier: complete, coverage (0.9[0-9]+|1.000)"
  $<TARGET_FILE:rbpf-explore> --world ${worlds}/tiny/world.yaml --set mapper.particles=10 --out ${bin}/ex_tiny)

if(RBPF_BUILD_BENCHMARKS)
  add_executable(mapper_bench bench/mapper_bench.cpp)
  target_link_libraries(mapper_bench PRIVATE rbpf::mapper benchmark::benchmark_main)
  add_executable(sim_bench bench/sim_bench.cpp)
  target_compile_definitions(sim_bench PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(sim_bench PRIVATE rbpf::sim benchmark::benchmark_main)
  add_executable(exploration_bench bench/exploration_bench.cpp)
  target_compile_definitions(exploration_bench PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(exploration_bench PRIVATE rbpf::loop benchmark::benchmark_main)
endif()

add_executable(stats_tests stats/statistics_test.cpp)
target_link_libraries(stats_tests PRIVATE rbpf::stats rbpf_warnings GTest::gtest_main)
gtest_discover_tests(stats_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

add_executable(study_tests study/study_test.cpp study/runner_test.cpp study/report_test.cpp
  study/cluster_test.cpp)
target_include_directories(study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(commit-outputs study/commit_outputs.cpp)
target_link_libraries(commit-outputs PRIVATE rbpf::mapper rbpf_warnings)
target_compile_definitions(study_tests PRIVATE RBPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RBPF_EXPLORE_BIN="$<TARGET_FILE:rbpf-explore>"
  RBPF_COMMIT_OUTPUTS_BIN="$<TARGET_FILE:commit-outputs>")
target_link_libraries(study_tests PRIVATE rbpf::study rbpf::stats rbpf::mapper yaml-cpp::yaml-cpp rbpf_warnings
  GTest::gtest_main)
add_dependencies(study_tests rbpf-explore commit-outputs)
gtest_discover_tests(study_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)

# Studies on a cluster, end to end: a live single-node Slurm started by a fixture (ctest label
# `slurm`; skipped with the reason where Slurm is not installed or this is not root), and GNU
# parallel's shards on the local host (`:`).
add_executable(csv-diff csv_diff.cpp)
target_link_libraries(csv-diff PRIVATE rbpf_warnings)
set(slurm_state ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set(slurm_fixture ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_fixture.sh)
add_test(NAME study.slurm_start COMMAND bash ${slurm_fixture} start ${slurm_state})
add_test(NAME study.slurm_stop COMMAND bash ${slurm_fixture} stop ${slurm_state})
set_tests_properties(study.slurm_start PROPERTIES FIXTURES_SETUP slurm LABELS slurm)
set_tests_properties(study.slurm_stop PROPERTIES FIXTURES_CLEANUP slurm LABELS slurm)
foreach(mode submit resume)
  add_test(NAME study.slurm_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_test.sh
    ${mode} $<TARGET_FILE_DIR:rbpf-study> ${PROJECT_SOURCE_DIR} ${bin}/slurm_${mode}
    $<TARGET_FILE:csv-diff> ${slurm_state})
  set_tests_properties(study.slurm_${mode} PROPERTIES FIXTURES_REQUIRED slurm LABELS slurm
    SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK slurm_node)
endforeach()
add_test(NAME study.parallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study/parallel_test.sh
  $<TARGET_FILE_DIR:rbpf-study> ${PROJECT_SOURCE_DIR} ${bin}/parallel $<TARGET_FILE:csv-diff>)
set_tests_properties(study.parallel PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# Installed like any CMake package: a consumer project finds it and calls the planner.
set(consumer_flags "")
if(RBPF_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${bin}/install "${consumer_flags}")
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)

# Hostile input end to end (tests/reliability_test.sh): every defect of the reliability review
# reproduced against the built tools, each with the exit code and message it must give.
add_executable(json-check json_check.cpp)
target_link_libraries(json-check PRIVATE nlohmann_json::nlohmann_json rbpf_warnings)
add_test(NAME apps.reliability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh
  $<TARGET_FILE_DIR:rbpf-slam> $<TARGET_FILE:json-check> ${PROJECT_SOURCE_DIR} ${bin}/reliability)
set_tests_properties(apps.reliability PROPERTIES TIMEOUT 600)

# rbpf-study: a bad study file is one clear line and exit code 2, before any run starts.
set(studies ${CMAKE_CURRENT_SOURCE_DIR}/data/studies)
rbpf_app_test(apps.study_unknown_world 2 "unknown_world.yaml:3: unknown world 'atlantis'"
  $<TARGET_FILE:rbpf-study> run ${studies}/unknown_world.yaml --out ${bin}/study_bad)
rbpf_app_test(apps.study_unknown_strategy 2 "unknown strategy 'magic'"
  $<TARGET_FILE:rbpf-study> run ${studies}/unknown_strategy.yaml --out ${bin}/study_bad)
rbpf_app_test(apps.study_unknown_key 2 "unknown_key.yaml:5: unknown key 'seed'"
  $<TARGET_FILE:rbpf-study> run ${studies}/unknown_key.yaml --out ${bin}/study_bad)
rbpf_app_test(apps.study_empty 2 "empty.yaml: key 'seeds' is empty: the study has no runs"
  $<TARGET_FILE:rbpf-study> run ${studies}/empty.yaml --out ${bin}/study_bad)
rbpf_app_test(apps.study_bad_shard 2 "--shard 3/2: expected K/N"
  $<TARGET_FILE:rbpf-study> run ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --shard 3/2 --out ${bin}/study_bad)
rbpf_app_test(apps.study_list 0 "tiny.frontier.s1"
  $<TARGET_FILE:rbpf-study> list ${PROJECT_SOURCE_DIR}/studies/smoke.yaml)
rbpf_app_test(apps.study_submit_dry_run 0
  "would run: sbatch --parsable --job-name=rbpf-study-smoke --array=1-2%1 --cpus-per-task=2 "
  $<TARGET_FILE:rbpf-study> submit ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --out ${bin}/submit_dry
  --tasks 2 --throttle 1 --dry-run)
rbpf_app_test(apps.study_submit_too_many_tasks 2 "--tasks 9: must be an integer from 1 to 8"
  $<TARGET_FILE:rbpf-study> submit ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --out ${bin}/submit_bad
  --tasks 9 --dry-run)
rbpf_app_test(apps.study_submit_bad_time 2 "--time '4 h': must be one word"
  $<TARGET_FILE:rbpf-study> submit ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --out ${bin}/submit_bad
  --time "4 h" --dry-run)
rbpf_app_test(apps.study_submit_no_slurm 2 "sbatch is not on the PATH"
  /usr/bin/env PATH=/nonexistent $<TARGET_FILE:rbpf-study> submit
  ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --out ${bin}/submit_bad)
rbpf_app_test(apps.study_resume_takes_no_study 2 "takes no STUDY and no --out"
  $<TARGET_FILE:rbpf-study> submit ${PROJECT_SOURCE_DIR}/studies/smoke.yaml --resume ${bin}/x --dry-run)
rbpf_app_test(apps.study_status_not_submitted 2 "not a submitted study"
  $<TARGET_FILE:rbpf-study> status ${studies})
rbpf_app_test(apps.study_report_nothing 2 "no finished runs"
  $<TARGET_FILE:rbpf-study> report ${studies} --out ${bin}/study_report_bad)
