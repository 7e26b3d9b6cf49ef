# The ROS 1 nodes (Debian 12's roscpp, actionlib, tf2_ros and message packages): rbpf_explore_node
# (the explorer, with its own SLAM or on someone else's /map, sending goals to move_base) and
# rbpf_sim_node (the simulator with a minimal move_base, for closed-loop tests through ROS). ROS
# headers stay in these files.
add_library(rbpf_ros_node_common STATIC src/ros_types.cpp src/move_base_navigation.cpp)
target_include_directories(rbpf_ros_node_common SYSTEM PUBLIC ${RBPF_ROS_INCLUDE_DIRS})
target_include_directories(rbpf_ros_node_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rbpf_ros_node_common PUBLIC rbpf::ros_io rbpf::exploration rbpf::mapper ${RBPF_ROS_LIBRARIES}
  PRIVATE rbpf_warnings)

add_executable(rbpf_explore_node src/explore_node.cpp)
target_link_libraries(rbpf_explore_node PRIVATE rbpf_ros_node_common rbpf::stats rbpf_warnings)
add_executable(rbpf_sim_node src/sim_node.cpp)
target_link_libraries(rbpf_sim_node PRIVATE rbpf_ros_node_common rbpf::loop rbpf::sim rbpf_warnings)
install(TARGETS rbpf_explore_node rbpf_sim_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# PREFIX/share/rbpf_explore as a ROS package (package.xml, launch/, and the nodes where roslaunch
# looks for them: under the package's folder).
install(TARGETS rbpf_explore_node rbpf_sim_node
  RUNTIME DESTINATION ${CMAKE_INSTALL_DATADIR}/rbpf_explore/bin)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/rbpf_explore)
install(FILES launch/explore.launch DESTINATION ${CMAKE_INSTALL_DATADIR}/rbpf_explore/launch)
