<?xml version="1.0"?>
<!-- Lets roslaunch find the node and the bridge (scripts/ros-demo links the built binaries next
     to this file in a temporary package directory; see README "Running the ROS node"). -->
<package format="2">
  <name>airhunt_ros</name>
  <version>0.1.0</version>
  <description>AirHunt mission core as a ROS 1 node, and the simulator bridge</description>
  <maintainer email="airhunt@example.org">AirHunt</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_msgs</depend>
</package>
