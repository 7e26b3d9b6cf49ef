# ROS 1 bags in and out (ros_io/bag.h), on Debian 12's librosbag-dev and message packages. Found
# by plain paths: the packages' catkin and ament CMake configs run Python modules that only
# Debian's own python3 has.
rbpf_library(ros_io src/bag.cpp src/messages.cpp)
target_include_directories(rbpf_ros_io SYSTEM PUBLIC ${RBPF_ROSBAG_INCLUDE_DIRS})
target_link_libraries(rbpf_ros_io
  PUBLIC rbpf::mapper
  PRIVATE ${RBPF_ROSBAG_LIBRARIES} $<BUILD_INTERFACE:rbpf_warnings>)
