cmake_minimum_required(VERSION 3.10)
project(ssg_planner)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS
  actionlib geometry_msgs kdl_parser roscpp sensor_msgs shape_msgs ssg_msgs std_msgs tf2 tf2_ros trajectory_msgs
  visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
find_package(NLopt REQUIRED)

catkin_python_setup()
# $(env SSG_TOP) in the launch files and tests: the repository's top, symlinks resolved
# (catkin_ws/src links to ../src, and roslaunch folds "src/pkg/../.." without them).
get_filename_component(SSG_PKG_REAL ${CMAKE_CURRENT_SOURCE_DIR} REALPATH)
get_filename_component(SSG_TOP_REAL ${SSG_PKG_REAL}/../.. ABSOLUTE)
catkin_add_env_hooks(50.ssg_top SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ssg_core ssg_ros
  CATKIN_DEPENDS actionlib geometry_msgs kdl_parser roscpp sensor_msgs shape_msgs ssg_msgs std_msgs tf2 tf2_ros
    trajectory_msgs
    visualization_msgs
  DEPENDS EIGEN3 orocos_kdl urdfdom OCTOMAP
)

# ---- ssg_core: the algorithms, with no ROS include -------------------------------
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS}
  ${urdfdom_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})

# ssg_core links no ROS library but kdl_parser (plain C++ on urdfdom and KDL).
add_library(ssg_core
  src/core/collision_fcl.cpp
  src/core/ompl/arm_planner.cpp
  src/core/geometry.cpp
  src/core/graph.cpp
  src/core/manipulation.cpp
  src/core/manipulation_task.cpp
  src/core/meet_point_solver.cpp
  src/core/plan_check.cpp
  src/core/plan_json.cpp
  src/core/reach.cpp
  src/core/report.cpp
  src/core/robot_model.cpp
  src/core/schedule.cpp
  src/core/scene.cpp
  src/core/sequence.cpp
  src/core/voxel_field.cpp
  src/core/world.cpp
)
target_link_libraries(ssg_core ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES} ${kdl_parser_LIBRARIES} yaml-cpp
  fcl ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES} NLopt::nlopt)

# ---- ROS layer --------------------------------------------------------------------
add_library(ssg_ros src/ros/arm_planner_node.cpp src/ros/conversions.cpp src/ros/dssg_node.cpp src/ros/markers.cpp
  src/ros/node_util.cpp src/ros/transfer_planner_node.cpp)
target_link_libraries(ssg_ros ssg_core ${catkin_LIBRARIES})
add_dependencies(ssg_ros ${catkin_EXPORTED_TARGETS})

add_executable(dssg_node src/nodes/dssg_node_main.cpp)
target_link_libraries(dssg_node ssg_ros)

add_executable(arm_planner_node src/nodes/arm_planner_main.cpp)
target_link_libraries(arm_planner_node ssg_ros)

add_executable(transfer_planner_node src/nodes/transfer_planner_main.cpp)
target_link_libraries(transfer_planner_node ssg_ros)

add_executable(scene_obstacles_node src/nodes/scene_obstacles_node.cpp)
target_link_libraries(scene_obstacles_node ssg_ros)

# ---- command-line tools (no master) ----------------------------------------------
add_executable(ssg_graph src/ssg_graph_main.cpp)
target_link_libraries(ssg_graph ssg_core)

add_executable(ssg_plan src/ssg_plan_main.cpp)
target_link_libraries(ssg_plan ssg_core)

add_executable(ssg_check_plan src/ssg_check_plan_main.cpp)
target_link_libraries(ssg_check_plan ssg_core)

add_executable(bench_plan bench/bench_plan.cpp)
target_link_libraries(bench_plan ssg_core)

add_executable(bench_graph bench/bench_graph.cpp)
target_link_libraries(bench_graph ssg_core)

install(TARGETS arm_planner_node bench_graph bench_plan dssg_node scene_obstacles_node ssg_check_plan ssg_core ssg_graph
  ssg_plan ssg_ros
  transfer_planner_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
catkin_install_python(PROGRAMS scripts/execution_monitor_node scripts/run_task scripts/scene_rviz DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/execution_monitor_node scripts/run_task scripts/scene_rviz DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  get_filename_component(SSG_PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR} REALPATH)
  get_filename_component(SSG_TOP ${SSG_PKG_DIR}/../.. ABSOLUTE)
  foreach(t test_scene test_robot_model test_reach test_graph test_sequence test_collision test_arm_planner test_manipulation)
    catkin_add_gtest(${t} test/${t}.cpp)
    target_link_libraries(${t} ssg_core gtest_main)
    target_compile_definitions(${t} PRIVATE SSG_TOP="${SSG_TOP}"
      SSG_TEST_RESOURCES="${CMAKE_CURRENT_SOURCE_DIR}/test/resources")
  endforeach()
  catkin_add_gtest(test_conversions test/test_conversions.cpp)
  target_link_libraries(test_conversions ssg_ros gtest_main)
  target_compile_definitions(test_conversions PRIVATE SSG_TOP="${SSG_TOP}"
    SSG_TEST_RESOURCES="${CMAKE_CURRENT_SOURCE_DIR}/test/resources")

  # roslaunch_add_file_check needs the launch file inside a package; the top-level
  # launch/ files are run for real by the rostests below instead.
  find_package(rostest REQUIRED)
  add_rostest(test/dssg_node.test)
  add_rostest(test/dssg_launch.test)
  add_rostest(test/transfer_planner.test)
  add_rostest(test/transfer_planner_busy.test)
  add_rostest(test/arm_planner.test)
  add_rostest(test/transfer_planner_remote.test)
  add_rostest(test/transfer_planner_tasks.test)
  add_rostest(test/bad_inputs.test)
  add_rostest(test/transfer_planner_perception.test)
endif()
