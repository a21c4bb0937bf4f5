<!-- One robot's nodes: its controller and, when not simulated (sim:=hil or false), its e-puck2
     driver /<robot>/epuck2_driver (package epuck2_driver; in hil it connects to the simulator's
     firmware emulator, on real robots to the roster's address). Used by team.launch for every robot (through
     /team/bringup), and by hand or by the scenario runner to bring a failed robot back:
       roslaunch launch/robot.launch robot:=robot0 scenario:=s4_leader_failure -->
<launch>
  <arg name="robot" doc="the robot's name, as in the scenario/roster"/>
  <arg name="scenario" default="$(find formation_control)/scenarios/s4_nominal.yaml"/>
  <arg name="robots" default="0" doc="robot count override (0 = the scenario's robots)"/>
  <arg name="static_roles" default="false" doc="true without a role manager: join-order roles"/>
  <arg name="roster" default="" doc="roster file: the team's robots (see team.launch)"/>
  <arg name="formations" default="" doc="formations file (default config/formations.yaml)"/>
  <arg name="formation" default="" doc="a formation name from it, instead of the scenario's"/>
  <arg name="machine" default="" doc="a roslaunch machine declared by the includer (roster)"/>
  <arg name="sim" default="true" doc="true | hil | false, as team.launch"/>
  <arg name="localization" default="" doc="ideal | camera; empty: the scenario's"/>
  <arg name="checked" default="false" doc="true when the includer (team.launch) has already run the check"/>

  <!-- simulated time only when the simulator runs -->
  <param name="/use_sim_time" value="$(eval str(sim).lower() != 'false')"/>
  <!-- a robot brought back by hand: the same check as team.launch (unknown robot, bad file,
       missing mode), before any node starts -->
  <param unless="$(arg checked)" name="/team/config_$(arg robot)" command="$(find formation_control)/check_team --scenario '$(arg scenario)' --robots '$(arg robots)' --roster '$(arg roster)' --formations '$(arg formations)' --formation '$(arg formation)' --sim '$(arg sim)' --localization '$(arg localization)' --robot '$(arg robot)'"/>
  <group ns="$(arg robot)">
    <!-- the driver's parameters (address, port, the profile's wheel geometry) from the team's
         files, loaded as its private namespace: launch_modes.driver_params -->
    <param if="$(eval str(sim).lower() != 'true')" name="epuck2_driver" type="yaml" command="$(find formation_control)/check_team --scenario '$(arg scenario)' --robots '$(arg robots)' --roster '$(arg roster)' --formations '$(arg formations)' --formation '$(arg formation)' --sim '$(arg sim)' --localization '$(arg localization)' --robot '$(arg robot)' --driver"/>
    <node if="$(eval str(sim).lower() != 'true')" pkg="epuck2_driver" type="epuck2_driver" name="epuck2_driver"
          output="log" machine="$(arg machine)"/>
    <node pkg="formation_control" type="controller" name="controller" output="log"
          machine="$(arg machine)">
      <param name="robot" value="$(arg robot)"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="roster" value="$(arg roster)"/>
      <param name="formations" value="$(arg formations)"/>
      <param name="formation" value="$(arg formation)"/>
      <param name="static_roles" value="$(arg static_roles)"/>
      <param name="localization" value="$(arg localization)" type="str"/>
      <!-- [s wall] wait for a tick's inputs still owed (README "Tick order"); with the
           simulator only: a real team's time does not stop while we wait -->
      <param name="input_wait" value="$(eval 0.5 if str(sim).lower() != 'false' else 0.0)"/>
    </node>
  </group>
</launch>
