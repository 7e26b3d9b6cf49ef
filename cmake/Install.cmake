# `cmake --install`: the libraries, their headers, the tools, and a package config so that
# another CMake project finds them with find_package(rbpf_explore CONFIG) as namespaced targets
# (rbpf_explore::mapper, rbpf_explore::exploration, ...). tests/install/ builds a consumer
# against an installed tree.
include(CMakePackageConfigHelpers)
set(RBPF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rbpf_explore)
install(TARGETS rbpf_stats rbpf_mapper rbpf_sim rbpf_exploration rbpf_loop rbpf_study
  EXPORT rbpf_exploreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module stats mapper sim exploration loop study)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(NOT RBPF_FUZZ)
  install(TARGETS rbpf-slam rbpf-eval rbpf-sim rbpf-explore rbpf-study rbpf-make-worlds
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT rbpf_exploreTargets NAMESPACE rbpf_explore:: DESTINATION ${RBPF_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rbpf_exploreConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rbpf_exploreConfig.cmake INSTALL_DESTINATION ${RBPF_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rbpf_exploreConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rbpf_exploreConfig.cmake
  ${PROJECT_BINARY_DIR}/rbpf_exploreConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/DependencyTargets.cmake
  DESTINATION ${RBPF_CMAKE_DIR})
