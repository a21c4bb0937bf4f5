<!-- The simulator alone (INTERFACE.md "Simulator alone"), for users who bring their own
     controllers: takes /<robot>/mobile_base/cmd_vel, publishes ground_truth, /clock and, in
     ideal mode, pose and TF.
     roslaunch launch/sim.launch robots:=3 profile:=epuck2 speedup:=5
     roslaunch launch/sim.launch initial_poses:="{robot0: {x: 1, y: 0, theta_deg: 90}}" -->
<launch>
  <arg name="robots" default="4" doc="robot count (robot0..) or names 'a b c'"/>
  <arg name="profile" default="generic" doc="generic | epuck2 (config/profiles.yaml)"/>
  <arg name="speedup" default="1" doc="simulated seconds per wall second; 0 = as fast as possible"/>
  <arg name="localization" default="ideal" doc="ideal (pose and TF published) | none"/>
  <arg name="initial_poses" default="{}" doc="YAML: {robot: {x, y, theta_deg}}"/>
  <arg name="clock_period" default="0.01" doc="simulated seconds between /clock messages (0: only with the simulator's outputs)"/>
  <arg name="start_paused" default="false"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="formation_sim" type="sim" name="sim" output="screen" required="true">
    <param name="robots" value="$(arg robots)" type="str"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="speedup" value="$(arg speedup)"/>
    <param name="localization" value="$(arg localization)"/>
    <param name="initial_poses" value="$(arg initial_poses)" type="str"/>
    <param name="clock_period" value="$(arg clock_period)"/>
    <param name="start_paused" value="$(arg start_paused)"/>
  </node>
</launch>
