<!-- The AirHunt node against a real drone's topics (README "Running the ROS node"). Remap the
     inputs to your drivers' topics; the setpoint goes to your flight-controller bridge. -->
<launch>
  <arg name="config" default=""/>
  <arg name="method" default="airhunt"/>
  <arg name="vlm" default="openai"/>
  <arg name="vlm_url" default="http://localhost:8000/v1"/>
  <arg name="vlm_model" default="Qwen2.5-VL-7B-Instruct"/>
  <arg name="flight_volume_min" default="[-100.0, -100.0, 1.0]"/>
  <arg name="flight_volume_max" default="[100.0, 100.0, 30.0]"/>
  <arg name="odometry" default="/Odometry"/>
  <arg name="lidar" default="/cloud_registered"/>
  <arg name="rviz" default="false"/>
  <node pkg="airhunt_ros" type="airhunt_node" name="airhunt_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="method" value="$(arg method)"/>
    <param name="vlm" value="$(arg vlm)"/>
    <param name="vlm_url" value="$(arg vlm_url)"/>
    <param name="vlm_model" value="$(arg vlm_model)"/>
    <param name="use_labels" value="false"/>
    <rosparam param="flight_volume_min" subst_value="true">$(arg flight_volume_min)</rosparam>
    <rosparam param="flight_volume_max" subst_value="true">$(arg flight_volume_max)</rosparam>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="lidar/points" to="$(arg lidar)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find airhunt_ros)/rviz/airhunt.rviz"/>
</launch>
