cmake_minimum_required(VERSION 3.10)
project(ssg_sim)
# No content yet: the package builds and says in package.xml what it is for.
find_package(catkin REQUIRED COMPONENTS ssg_msgs)
catkin_package(CATKIN_DEPENDS ssg_msgs)
