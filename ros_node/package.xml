<?xml version="1.0"?>
<!-- Makes the installed share/rbpf_explore a ROS package, so that roslaunch finds its nodes with
     ROS_PACKAGE_PATH=PREFIX/share (README, "On a robot"). -->
<package format="2">
  <name>rbpf_explore</name>
  <version>0.1.0</version>
  <description>Information-gain exploration on a Rao-Blackwellized particle filter: the explorer
    node (own RBPF SLAM or someone else's map, goals to move_base) and the simulator node.</description>
  <maintainer email="rbpf-explore@users.noreply.github.com">rbpf-explore</maintainer>
  <license>BSD-3-Clause</license>
</package>
