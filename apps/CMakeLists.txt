add_library(rbpf_cli STATIC cli.cpp)
target_include_directories(rbpf_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbpf_cli PUBLIC rbpf::mapper PRIVATE rbpf_warnings)

add_executable(rbpf-slam rbpf_slam.cpp)
target_link_libraries(rbpf-slam PRIVATE rbpf_cli rbpf::mapper rbpf_warnings Threads::Threads)

add_executable(rbpf-eval rbpf_eval.cpp)
target_link_libraries(rbpf-eval PRIVATE rbpf_cli rbpf::mapper rbpf_warnings)
