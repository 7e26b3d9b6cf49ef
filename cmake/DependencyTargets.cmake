# Targets for the Debian 12 packages that export none (included by Dependencies.cmake, and by
# the installed package's config, whose static libraries link them).
# OMPL 1.5.2 exports no target; newer releases export ompl::ompl themselves.
if(NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED)
  target_include_directories(ompl::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ompl::ompl INTERFACE ${OMPL_LIBRARIES} Eigen3::Eigen)
endif()
if(NOT TARGET octomap::octomap)
  add_library(octomap::octomap INTERFACE IMPORTED)
  target_link_libraries(octomap::octomap INTERFACE octomap octomath)
endif()
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp INTERFACE IMPORTED)
  target_link_libraries(yaml-cpp::yaml-cpp INTERFACE yaml-cpp)
endif()
