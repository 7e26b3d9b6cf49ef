# Sourced by the ROS tests: ros_local_master DIR picks a free local port and points ROS at a
# master of its own there (ROS_MASTER_URI, ROS_IP, ROS_HOME under DIR); the port is in $port.
ros_local_master() {
  port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOME=$1/ros ROS_LOG_DIR=$1/ros/log
  unset ROS_HOSTNAME
}
