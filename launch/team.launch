<!-- The whole team (docs/INTERFACE.md "Launch"). From the repository root:
       roslaunch launch/team.launch                              # the S4 setup, real time
       roslaunch launch/team.launch scenario:=s3_1 speedup:=5 rviz:=true
       roslaunch launch/team.launch robots:=6                    # quick start, no file
     The per-robot part (launch/robot.launch per robot) is generated from the scenario by
     /team/bringup: roslaunch XML cannot loop. -->
<launch>
  <arg name="scenario" default="$(find formation_control)/scenarios/s4_nominal.yaml"
       doc="scenario file (path, or the name of one in formation_control/scenarios)"/>
  <arg name="robots" default="0" doc="robot count robot0..N-1 instead of the scenario's (0 = file)"/>
  <arg name="roster" default="" doc="roster file (YAML): the robots (join order) and the computers they run on"/>
  <arg name="formations" default="" doc="formations file (YAML; default formation_control/config/formations.yaml)"/>
  <arg name="formation" default="" doc="a formation name from the formations file, instead of the scenario's"/>
  <arg name="sim" default="true" doc="true: the simulator moves the robots | hil: every robot through its e-puck2 driver, TCP and a firmware emulator, bodies in the simulator | false: real robots (drivers for the roster's addresses, overhead camera)"/>
  <arg name="localization" default="" doc="ideal | camera; empty: the scenario's localization"/>
  <arg name="camera_pose" default="" doc="localization camera: the camera-pose YAML of `rosrun overhead_localization calibrate`; empty: calibrate from the scenario camera's reference tags"/>
  <arg name="rviz" default="false"/>
  <arg name="speedup" default="" doc="simulated seconds per wall second; 0 = as fast as possible; empty: the scenario's sim.speedup, else 1 (real time)"/>
  <arg name="clock_period" default="" doc="simulated seconds between /clock messages (0: only with the simulator's outputs); empty: the scenario's sim.clock_period, else 0.01"/>
  <arg name="start_paused" default="false" doc="hold simulated time at 0 until /sim/resume"/>
  <arg name="role_manager" default="true" doc="false: static roles from the join order"/>
  <arg name="sync" default="true" doc="lockstep: simulated time waits for the controllers' answers and the role manager (no false failures when the computer cannot keep up with speedup; false: free-running clock)"/>

  <!-- simulated time only when the simulator runs (sim true or hil); wall time on real robots.
       (In $(eval), roslaunch turns an arg "true"/"false" into a Python bool: hence str().lower()
       wherever sim, which may also be "hil", is compared.) -->
  <param name="/use_sim_time" value="$(eval str(sim).lower() != 'false')"/>
  <!-- Checked while roslaunch reads this file, before any node starts: a bad scenario, roster,
       formation or mode stops roslaunch (non-zero exit) with the file, the key and the fix. -->
  <param name="/team/config" command="$(find formation_control)/check_team --scenario '$(arg scenario)' --robots '$(arg robots)' --roster '$(arg roster)' --formations '$(arg formations)' --formation '$(arg formation)' --sim '$(arg sim)' --localization '$(arg localization)'"/>

  <!-- ... and the simulator's options as /sim will read them (the scenario's sim: section,
       speedup, clock_period) -->
  <param if="$(eval str(sim).lower() != 'false')" name="/sim/checked" command="$(find formation_sim)/check_sim --scenario '$(arg scenario)' --robots '$(arg robots)' --roster '$(arg roster)' --formations '$(arg formations)' --formation '$(arg formation)' --sim '$(arg sim)' --localization '$(arg localization)' --speedup '$(arg speedup)' --clock_period '$(arg clock_period)'"/>

  <node if="$(eval str(sim).lower() != 'false')" pkg="formation_sim" type="sim" name="sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="roster" value="$(arg roster)"/>
    <param name="formations" value="$(arg formations)"/>
    <param name="formation" value="$(arg formation)"/>
    <param name="localization" value="$(arg localization)" type="str"/>
    <param name="speedup" value="$(arg speedup)" type="str"/>
    <param name="clock_period" value="$(arg clock_period)" type="str"/>
    <param name="start_paused" value="$(arg start_paused)"/>
    <param name="sync" value="$(arg sync)"/>
    <!-- driver/status: the simulator's (always OK) only where no driver publishes it; in hil
         the robots' bodies move from what their firmware emulators receive -->
    <param name="driver_status" value="$(eval str(sim).lower() == 'true')"/>
    <param name="hil" value="$(eval str(sim).lower() == 'hil')"/>
    <!-- time starts when every robot is up (unless a runner holds and resumes it) -->
    <param name="wait_for_team" value="$(eval 0 if start_paused else 60)"/>
  </node>

  <group ns="team">
    <node pkg="formation_control" type="team_bringup" name="bringup" output="screen" required="true">
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="roster" value="$(arg roster)"/>
      <param name="formations" value="$(arg formations)"/>
      <param name="formation" value="$(arg formation)"/>
      <param name="sim" value="$(arg sim)" type="str"/>
      <param name="localization" value="$(arg localization)" type="str"/>
      <param name="robot_launch" value="$(dirname)/robot.launch"/>
      <param name="static_roles" value="$(eval not role_manager)"/>
      <param name="camera_pose" value="$(arg camera_pose)"/>
    </node>
    <node if="$(arg role_manager)" pkg="formation_control" type="role_manager" name="role_manager"
          output="screen" respawn="true">
      <param name="wall_grace" value="$(eval 0 if sync else 0.1)"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="roster" value="$(arg roster)"/>
      <param name="formations" value="$(arg formations)"/>
      <param name="formation" value="$(arg formation)"/>
    </node>
    <!-- reference path, obstacles, trails, failed robots for rviz (only with rviz: see its docstring) -->
    <node if="$(arg rviz)" pkg="formation_sim" type="monitor" name="monitor" output="log">
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="roster" value="$(arg roster)"/>
      <param name="formations" value="$(arg formations)"/>
      <param name="formation" value="$(arg formation)"/>
    </node>
  </group>

  <!-- output="screen": rviz's warnings and errors show in the terminal (tests/ros/test_rviz.py reads them) -->
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/team.rviz"
        output="screen"/>
</launch>
