add_library(rbpf_stats src/statistics.cpp)
add_library(rbpf::stats ALIAS rbpf_stats)
target_include_directories(rbpf_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rbpf_stats PRIVATE rbpf_warnings)
