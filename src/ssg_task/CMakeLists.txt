cmake_minimum_required(VERSION 3.10)
project(ssg_task)

find_package(catkin REQUIRED COMPONENTS rospy actionlib ssg_msgs ssg_planner geometry_msgs visualization_msgs)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rospy actionlib ssg_msgs ssg_planner geometry_msgs visualization_msgs)

catkin_install_python(PROGRAMS scripts/plan_tasks scripts/bench_task scripts/knowledge_base_node DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY pddl DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The core's tests are plain pytest (test/unit, run by test/run_tests.sh); the node's a rostest.
  find_package(rostest REQUIRED)
  add_rostest(test/knowledge_base.test)
endif()
