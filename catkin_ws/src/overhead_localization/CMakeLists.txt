cmake_minimum_required(VERSION 3.0.2)
project(overhead_localization)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

file(GLOB NODE_SCRIPTS LIST_DIRECTORIES false ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
