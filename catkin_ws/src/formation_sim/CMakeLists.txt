cmake_minimum_required(VERSION 3.0.2)
project(formation_sim)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

catkin_python_setup()

add_message_files(FILES
  Contact.msg
  SimStats.msg
  TruthBatch.msg
)
add_service_files(FILES
  RobotFault.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs formation_control)

file(GLOB NODE_SCRIPTS LIST_DIRECTORIES false ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
