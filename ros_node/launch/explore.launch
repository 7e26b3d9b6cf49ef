<!-- rbpf_explore_node beside a robot's navigation stack (move_base). mode slam: maps with its own
     RBPF from /scan and tf odom -> base_link, publishes /map and map -> odom; mode map: explores
     the /map of another SLAM system. The parameters and their defaults: README, "On a robot".
     Installed as PREFIX/share/rbpf_explore/launch/explore.launch:
       ROS_PACKAGE_PATH=PREFIX/share roslaunch rbpf_explore explore.launch mode:=map -->
<launch>
  <arg name="mode" default="slam"/>
  <arg name="strategy" default="frontier"/>
  <arg name="robot_base_frame" default="base_link"/>
  <node pkg="rbpf_explore" type="rbpf_explore_node" name="rbpf_explore" output="screen">
    <param name="mode" value="$(arg mode)"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="alpha" value="300.0"/>
    <param name="planner_frequency" value="1.0"/>
    <param name="progress_timeout" value="30.0"/>
    <param name="potential_scale" value="0.001"/>
    <param name="gain_scale" value="1.0"/>
    <param name="min_frontier_size" value="0.5"/>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <param name="costmap_topic" value="map"/>
    <param name="visualize" value="true"/>
  </node>
</launch>
