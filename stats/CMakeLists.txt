rbpf_library(stats src/statistics.cpp)
target_link_libraries(rbpf_stats PRIVATE $<BUILD_INTERFACE:rbpf_warnings>)
