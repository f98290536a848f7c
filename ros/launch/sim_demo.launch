<!-- The whole ROS path on our simulator (`make ros-demo`, scripts/ros-demo): the bridge owns
     simulated time (/clock) and flies the simulated drone from the node's setpoints. -->
<launch>
  <arg name="suite" default="quick"/>
  <arg name="suite_seed" default=""/>  <!-- "": the suite's own seed; else another draw of the suite -->
  <arg name="episode" default="neighborhood-01"/>
  <arg name="method" default="airhunt"/>
  <arg name="rate" default="2.0"/>
  <arg name="config" default=""/>
  <arg name="result_file" default=""/>
  <arg name="time_limit_s" default="0"/>  <!-- > 0: replaces the suite's sim-time limit [s] -->
  <param name="/use_sim_time" value="true"/>
  <node pkg="airhunt_ros" type="airhunt_sim_bridge" name="airhunt_sim_bridge" output="screen" required="true">
    <param name="suite" value="$(arg suite)"/>
    <param name="suite_seed" type="str" value="$(arg suite_seed)"/>
    <param name="episode" value="$(arg episode)"/>
    <param name="method" value="$(arg method)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="config" value="$(arg config)"/>
    <param name="result_file" value="$(arg result_file)"/>
    <param name="time_limit_s" value="$(arg time_limit_s)"/>
  </node>
  <node pkg="airhunt_ros" type="airhunt_node" name="airhunt_node" output="screen" required="true">
    <param name="method" value="$(arg method)"/>
    <param name="config" value="$(arg config)"/>
    <param name="vlm" value="simulated"/>
    <param name="use_labels" value="true"/>
  </node>
</launch>
