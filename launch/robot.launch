<!-- One robot's nodes: its controller (and, when not simulated, its e-puck2 driver, which
     arrives with the driver issue). Used by team.launch for every robot, and by hand or by
     the scenario runner to bring a failed robot back:
       roslaunch launch/robot.launch robot:=robot0 scenario:=s4_leader_failure -->
<launch>
  <arg name="robot" doc="the robot's name, as in the scenario/roster"/>
  <arg name="scenario" default="$(find formation_control)/scenarios/s4_nominal.yaml"/>
  <arg name="robots" default="0" doc="robot count override (0 = the scenario's robots)"/>
  <arg name="static_roles" default="false" doc="true without a role manager: join-order roles"/>
  <param name="/use_sim_time" value="true"/>
  <group ns="$(arg robot)">
    <node pkg="formation_control" type="controller" name="controller" output="log">
      <param name="robot" value="$(arg robot)"/>
      <param name="scenario" value="$(arg scenario)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="static_roles" value="$(arg static_roles)"/>
    </node>
  </group>
</launch>
