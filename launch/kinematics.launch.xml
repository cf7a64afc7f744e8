<?xml version="1.0"?>
<!--
  kinematics_node with a params file; optionally the serpenoid gait driver on the same chain.

    ros2 launch planar_kinematics kinematics.launch.xml
    ros2 launch planar_kinematics kinematics.launch.xml config:=/path/to/my_chain.yaml gait:=true
-->
<launch>
  <arg name="config" default="$(find-pkg-share planar_kinematics)/config/three_link_swimmer.yaml"
       description="params file of the chain, body frame and outputs (see config/)"/>
  <arg name="namespace" default="" description="namespace of the node's topics"/>
  <arg name="gait" default="false" description="also start gait_driver with the same params file"/>

  <node pkg="planar_kinematics" exec="kinematics_node" name="planar_kinematics"
        namespace="$(var namespace)" output="screen">
    <param from="$(var config)"/>
  </node>

  <node pkg="planar_kinematics" exec="gait_driver" name="gait_driver"
        namespace="$(var namespace)" output="screen" if="$(var gait)">
    <param from="$(var config)"/>
  </node>
</launch>
