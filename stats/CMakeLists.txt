add_library(rbpf_stats src/statistics.cpp)
add_library(rbpf::stats ALIAS rbpf_stats)
set_target_properties(rbpf_stats PROPERTIES EXPORT_NAME stats)
target_include_directories(rbpf_stats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rbpf_stats PRIVATE $<BUILD_INTERFACE:rbpf_warnings>)
