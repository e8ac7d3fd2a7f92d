cmake_minimum_required(VERSION 3.10)
project(ssg_perception)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS geometry_msgs nodelet roscpp sensor_msgs ssg_msgs ssg_planner ssg_sim tf2_ros
  visualization_msgs)
find_package(pluginlib REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters search kdtree sample_consensus segmentation)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ssg_perception_core
  CATKIN_DEPENDS nodelet roscpp sensor_msgs ssg_msgs ssg_planner tf2_ros visualization_msgs
)

include_directories(include ${catkin_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS})

# The segmentation (PCL) and the obstacle map (OctoMap), no ROS include.
add_library(ssg_perception_core src/core/obstacle_map.cpp src/core/perceived_obstacles.cpp src/core/segmentation.cpp)
target_link_libraries(ssg_perception_core ${catkin_LIBRARIES} ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES})
# (PCL's headers warn under -Wextra; ours do not)
target_compile_options(ssg_perception_core PRIVATE -Wno-unused-parameter)

# The node (thin: src/ros), and its main.
add_library(ssg_perception_ros src/ros/perception_node.cpp)
target_link_libraries(ssg_perception_ros ssg_perception_core ${catkin_LIBRARIES})
target_compile_options(ssg_perception_ros PRIVATE -Wno-unused-parameter)
add_executable(perception_node src/nodes/perception_main.cpp)
target_link_libraries(perception_node ssg_perception_ros)
# and as a nodelet (nodelet_plugins.xml)
add_library(ssg_perception_nodelet src/ros/perception_nodelet.cpp)
target_include_directories(ssg_perception_nodelet PRIVATE ${pluginlib_INCLUDE_DIRS})
target_link_libraries(ssg_perception_nodelet ssg_perception_ros ${catkin_LIBRARIES})

# The benchmark, on the simulator's clouds.
add_executable(bench_perception bench/bench_perception.cpp)
target_link_libraries(bench_perception ssg_perception_core ${catkin_LIBRARIES})

install(TARGETS ssg_perception_core ssg_perception_ros ssg_perception_nodelet perception_node bench_perception
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Against the simulator's clouds and ground truth.
  get_filename_component(SSG_PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR} REALPATH)
  get_filename_component(SSG_TOP ${SSG_PKG_DIR}/../.. ABSOLUTE)
  catkin_add_gtest(test_segmentation test/test_segmentation.cpp)
  target_link_libraries(test_segmentation ssg_perception_core ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_segmentation PRIVATE SSG_TOP="${SSG_TOP}")
  catkin_add_gtest(test_obstacle_map test/test_obstacle_map.cpp)
  target_link_libraries(test_obstacle_map ssg_perception_core gtest_main)
  catkin_add_gtest(test_perceived_obstacles test/test_perceived_obstacles.cpp)
  target_link_libraries(test_perceived_obstacles ssg_perception_core gtest_main)
  find_package(rostest REQUIRED)
  add_rostest(test/perception.test)
  add_rostest(test/perception_planning.test)
  add_rostest(test/perception_pipeline.test)
  add_rostest(test/perception_nodelet.test)
endif()
