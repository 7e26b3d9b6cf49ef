# Third-party dependencies, all from Debian 12 packages (scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(ompl REQUIRED)
find_package(octomap REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(fmt 9 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(NOT RBPF_FUZZ)
  find_package(CLI11 2.1 REQUIRED CONFIG)  # the tools' command lines
endif()
if(RBPF_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(RBPF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
endif()

# ROS 1 parts, found by plain paths, not the packages' catkin/ament configs (those run Python
# modules that only Debian's own python3 has). rbpf_find_ros(PREFIX OPTION HEADERS h:suffix...
# LIBS l...) sets PREFIX_INCLUDE_DIRS, PREFIX_LIBRARIES and RBPF_HAVE_<OPTION> (ON when all were
# found); OPTION=AUTO builds where the packages are, ON requires them, OFF leaves them out.
function(rbpf_find_ros prefix option)
  cmake_parse_arguments(ARG "" "PACKAGES" "HEADERS;LIBS" ${ARGN})
  set(RBPF_HAVE_${option} OFF PARENT_SCOPE)
  if(RBPF_${option} STREQUAL "OFF" OR RBPF_FUZZ)
    return()
  endif()
  set(includes)
  set(libraries)
  set(missing)
  foreach(spec ${ARG_HEADERS})
    string(REPLACE ":" ";" parts ${spec})
    list(GET parts 0 header)
    list(GET parts 1 suffix)
    string(MAKE_C_IDENTIFIER "RBPF_INC_${header}" var)
    find_path(${var} ${header} PATH_SUFFIXES ${suffix})
    if(${var})
      list(APPEND includes ${${var}})
    else()
      list(APPEND missing ${header})
    endif()
  endforeach()
  foreach(lib ${ARG_LIBS})
    find_library(RBPF_LIB_${lib} ${lib})
    if(RBPF_LIB_${lib})
      list(APPEND libraries ${RBPF_LIB_${lib}})
    else()
      list(APPEND missing lib${lib})
    endif()
  endforeach()
  if(missing)
    if(RBPF_${option} STREQUAL "ON")
      message(FATAL_ERROR "RBPF_${option}=ON, but not found: ${missing} (apt-get install ${ARG_PACKAGES})")
    endif()
    message(STATUS "RBPF_${option} off (not found: ${missing})")
    return()
  endif()
  list(REMOVE_DUPLICATES includes)
  set(${prefix}_INCLUDE_DIRS ${includes} PARENT_SCOPE)
  set(${prefix}_LIBRARIES ${libraries} PARENT_SCOPE)
  set(RBPF_HAVE_${option} ON PARENT_SCOPE)
  message(STATUS "RBPF_${option} on")
endfunction()

set(rbpf_ros_headers rosbag/bag.h:. pluginlib/class_loader.hpp:pluginlib
  class_loader/class_loader.hpp:class_loader rcutils/allocator.h:rcutils
  rcpputils/shared_library.hpp:rcpputils ament_index_cpp/get_resource.hpp:ament_index_cpp
  sensor_msgs/LaserScan.h:. nav_msgs/Odometry.h:. tf2_msgs/TFMessage.h:.)
# ROS 1 bags (rbpf-slam --bag, rbpf-sim --bag, ros_io/).
set(RBPF_ROSBAG AUTO CACHE STRING "ROS 1 bag support: AUTO, ON or OFF")
rbpf_find_ros(RBPF_ROSBAG ROSBAG HEADERS ${rbpf_ros_headers}
  LIBS rosbag_storage roscpp_serialization rostime cpp_common console_bridge
  PACKAGES librosbag-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev)
# The ROS 1 nodes (ros_node/): rbpf_explore_node and rbpf_sim_node.
set(RBPF_ROS AUTO CACHE STRING "ROS 1 nodes: AUTO, ON or OFF")
rbpf_find_ros(RBPF_ROS ROS HEADERS ${rbpf_ros_headers} ros/ros.h:. actionlib/client/simple_action_client.h:.
  move_base_msgs/MoveBaseAction.h:. tf2_ros/transform_listener.h:. visualization_msgs/MarkerArray.h:.
  rosgraph_msgs/Clock.h:. geometry_msgs/PoseArray.h:. std_msgs/Float64MultiArray.h:.
  LIBS roscpp rosconsole roscpp_serialization rostime cpp_common xmlrpcpp tf2_ros tf2 actionlib
  console_bridge boost_system boost_thread
  PACKAGES "libroscpp-dev libactionlib-dev libmove-base-msgs-dev libtf2-ros-dev libvisualization-msgs-dev libros-rosgraph-msgs-dev ros-core")

include(${CMAKE_CURRENT_LIST_DIR}/DependencyTargets.cmake)
