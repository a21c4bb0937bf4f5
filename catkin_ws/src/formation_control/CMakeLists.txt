cmake_minimum_required(VERSION 3.0.2)
project(formation_control)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

catkin_python_setup()

add_message_files(FILES
  RoleTable.msg
  Heartbeat.msg
  LeaderState.msg
  ControllerState.msg
  Heard.msg
  TeamPoses.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

file(GLOB NODE_SCRIPTS LIST_DIRECTORIES false ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config scenarios
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
