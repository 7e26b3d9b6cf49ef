add_library(rbpf_cli STATIC cli.cpp)
target_include_directories(rbpf_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rbpf_cli PRIVATE RBPF_VERSION="${RBPF_VERSION}")
target_link_libraries(rbpf_cli PUBLIC rbpf::mapper CLI11::CLI11 PRIVATE rbpf_warnings)

add_executable(rbpf-slam rbpf_slam.cpp)
target_link_libraries(rbpf-slam PRIVATE rbpf_cli rbpf::mapper rbpf_warnings Threads::Threads)
if(RBPF_HAVE_ROSBAG)
  target_link_libraries(rbpf-slam PRIVATE rbpf::ros_io)
  target_compile_definitions(rbpf-slam PRIVATE RBPF_HAVE_ROSBAG)
endif()

add_executable(rbpf-eval rbpf_eval.cpp)
target_link_libraries(rbpf-eval PRIVATE rbpf_cli rbpf::mapper rbpf::sim rbpf_warnings)

add_executable(rbpf-sim rbpf_sim.cpp)
target_link_libraries(rbpf-sim PRIVATE rbpf_cli rbpf::sim rbpf_warnings)
if(RBPF_HAVE_ROSBAG)
  target_link_libraries(rbpf-sim PRIVATE rbpf::ros_io)
  target_compile_definitions(rbpf-sim PRIVATE RBPF_HAVE_ROSBAG)
endif()

add_executable(rbpf-make-worlds rbpf_make_worlds.cpp)
target_link_libraries(rbpf-make-worlds PRIVATE rbpf_cli rbpf::sim rbpf_warnings)

add_executable(rbpf-explore rbpf_explore.cpp)
target_link_libraries(rbpf-explore PRIVATE rbpf_cli rbpf::loop rbpf_warnings)

add_executable(rbpf-study rbpf_study.cpp)
target_link_libraries(rbpf-study PRIVATE rbpf_cli rbpf::study rbpf::mapper yaml-cpp::yaml-cpp rbpf_warnings)
# rbpf-study runs rbpf-explore from its own folder.
add_dependencies(rbpf-study rbpf-explore)
