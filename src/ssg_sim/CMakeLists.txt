cmake_minimum_required(VERSION 3.10)
project(ssg_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS actionlib geometry_msgs rosgraph_msgs roscpp sensor_msgs ssg_msgs ssg_planner
  tf2_ros trajectory_msgs visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet in double precision (Debian builds both; the float64 libraries take
# BT_USE_DOUBLE_PRECISION), so that link poses agree with the planner's kinematics.
pkg_check_modules(BULLET REQUIRED bullet-float64)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ssg_sim_core
  CATKIN_DEPENDS actionlib geometry_msgs rosgraph_msgs roscpp sensor_msgs ssg_msgs ssg_planner tf2_ros
    trajectory_msgs
)

# ---- ssg_sim_core: the simulated world on Bullet, with no ROS include ---------------
include_directories(include src/core)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${BULLET_INCLUDE_DIRS})
add_library(ssg_sim_core src/core/camera.cpp src/core/sim_world.cpp src/core/trajectory.cpp)
target_compile_definitions(ssg_sim_core PUBLIC BT_USE_DOUBLE_PRECISION)
# ssg_core (from ssg_planner) and Bullet; no ROS library
target_link_libraries(ssg_sim_core ssg_core ${BULLET_LIBRARIES})

# ---- ROS layer: the simulator node --------------------------------------------------
add_library(ssg_sim_ros src/ros/sim_node.cpp)
target_link_libraries(ssg_sim_ros ssg_sim_core ${catkin_LIBRARIES})
add_dependencies(ssg_sim_ros ${catkin_EXPORTED_TARGETS})
add_executable(ssg_sim_node src/nodes/ssg_sim_main.cpp)
target_link_libraries(ssg_sim_node ssg_sim_ros)

# ---- benchmark (scripts/bench.sh) ------------------------------------------------------
add_executable(bench_sim bench/bench_sim.cpp)
target_link_libraries(bench_sim ssg_sim_core)

install(TARGETS ssg_sim_core ssg_sim_ros ssg_sim_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests --------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  get_filename_component(SSG_PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR} REALPATH)
  get_filename_component(SSG_TOP ${SSG_PKG_DIR}/../.. ABSOLUTE)
  catkin_add_gtest(test_sim_world test/test_sim_world.cpp)
  target_link_libraries(test_sim_world ssg_sim_core gtest_main)
  target_compile_definitions(test_sim_world PRIVATE SSG_TOP="${SSG_TOP}")
  catkin_add_gtest(test_camera test/test_camera.cpp)
  target_link_libraries(test_camera ssg_sim_core gtest_main)
  target_compile_definitions(test_camera PRIVATE SSG_TOP="${SSG_TOP}")
  find_package(rostest REQUIRED)
  add_rostest(test/sim_node.test)
  add_rostest(test/e2e_movo_two_tables.test)
  add_rostest(test/e2e_planar_6arm.test)
  add_rostest(test/e2e_movo_base_moves.test)
  add_rostest(test/e2e_movo_obstacle_appears.test)
  add_rostest(test/monitor_goals.test)
endif()
