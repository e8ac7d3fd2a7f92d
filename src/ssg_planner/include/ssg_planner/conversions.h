#pragma once
/// @file conversions.h
/// The one bridge between ssg_core types and ROS messages (toMsg / fromMsg).

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>
#include <ssg_msgs/ArmSequence.h>
#include <ssg_msgs/ManipulationPlan.h>
#include <ssg_msgs/MeetPoint.h>
#include <ssg_msgs/ObstacleArray.h>
#include <ssg_msgs/PlanArmMotion.h>
#include <ssg_msgs/SharedSpaceGraph.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ssg_core/graph.h"
#include "ssg_core/manipulation.h"
#include "ssg_core/sequence.h"
#include "ssg_core/world.h"

namespace ssg
{
geometry_msgs::Pose toMsg(const Eigen::Isometry3d& pose);
geometry_msgs::Point toMsg(const Eigen::Vector3d& p);
Eigen::Vector3d fromMsg(const geometry_msgs::Point& p);

/// A pose as a tf transform, and back (the quaternion normalised).
geometry_msgs::Transform toTransform(const Eigen::Isometry3d& pose);
Eigen::Isometry3d fromMsg(const geometry_msgs::Transform& t);

/// A pose from a message. @return false (and why in @p error) on a non-finite value or
/// a quaternion whose norm is not 1 within 1e-3 (a near-unit one is normalised).
bool fromMsg(const geometry_msgs::Pose& msg, Eigen::Isometry3d& pose, std::string& error);

/// The graph as a message: nodes, edges, and what @p changes says changed since the
/// previous version (edges_removed from @p removed, the edges as they were).
ssg_msgs::SharedSpaceGraph toMsg(const SharedSpaceGraph& graph, const GraphChanges& changes,
                                 const std::vector<GraphEdge>& removed, const std::string& frame,
                                 const ros::Time& stamp);
ssg_msgs::SharedSpaceEdge toMsg(const GraphEdge& edge);
ssg_msgs::ArmSequence toMsg(const SharedSpaceGraph& graph, const ArmSequence& sequence);
ssg_msgs::MeetPoint toMsg(const SharedSpaceGraph& graph, const MeetPoint& mp);

/// Obstacles from a message, poses in msg.header.frame_id. @return false (and a message
/// naming the obstacle and field in @p error) when any obstacle is malformed; then
/// @p out is left as it was.
bool fromMsg(const ssg_msgs::ObstacleArray& msg, std::vector<Obstacle>& out, std::string& error);
ssg_msgs::Obstacle toMsg(const Obstacle& obstacle);

/// The base poses of a D-SSG message, by node index (@p find: an arm id's index, -1 if
/// none); nodes it does not know or whose pose is malformed are left out and reported in
/// @p warnings.
std::vector<std::pair<int, Eigen::Isometry3d>> basePoses(const ssg_msgs::SharedSpaceGraph& msg,
                                                         const std::function<int(const std::string&)>& find,
                                                         std::string& warnings);
/// Moves the World's arms to the base poses of a D-SSG message (see basePoses).
/// @return true when the graph changed.
bool applyGraph(World& world, const ssg_msgs::SharedSpaceGraph& msg, std::string& warnings);
/// The obstacles of a message in @p frame (the graph frame; an empty frame_id is taken
/// for it). @return false (why in @p error) on a malformed message or another frame;
/// @p out is then left as it was.
bool obstaclesIn(const std::string& frame, const ssg_msgs::ObstacleArray& msg, std::vector<Obstacle>& out,
                 std::string& error);
/// Replaces the World's obstacles by a message's (graph frame). @return false (why in
/// @p error) on a malformed message or another frame; the World is then unchanged.
bool applyObstacles(World& world, const ssg_msgs::ObstacleArray& msg, std::string& error);

/// A trajectory as a message, its joint names prefixed with @p name_prefix.
trajectory_msgs::JointTrajectory toMsg(const Trajectory& trajectory, const std::string& name_prefix = "");
/// A trajectory from a message, its joint names as they are; velocities (Trajectory::v)
/// only when a point gives them, then one entry per point (empty where one does not).
Trajectory fromMsg(const trajectory_msgs::JointTrajectory& msg);
/// A task plan as a message: arm ids from @p world, one JointTrajectory per leg.
ssg_msgs::ManipulationPlan toMsg(const World& world, const TaskPlan& plan);
/// Where a plan starts (ManipulationOptions::Start) from a PlanTransfer goal's fields:
/// @p joints named "<robot>/<joint>" (a whole /joint_states will do: the names that are
/// no arm's joints, fingers or a head, are left out; an arm with none of its joints
/// named stays at home), @p holder an arm id or empty, @p grasp the object in the
/// holder's tip frame. @return false (why in @p error, naming the joint or field) on an
/// arm given only some of its joints, a joint named twice, a non-finite value, or an
/// unknown holder.
bool startFromMsg(const World& world, const sensor_msgs::JointState& joints, const std::string& holder,
                  const geometry_msgs::Pose& grasp, ManipulationOptions::Start& start, std::string& error);
/// The ssg_msgs/ResultCode value of a task code.
int resultCode(TaskCode code);

/// The ssg_msgs/ResultCode value of a motion planning code.
int resultCode(PlanCode code);
/// A leg's motion as a PlanArmMotion request: the arms' configurations, the held
/// objects, the free objects and the contacts allowed beyond the built ones, as
/// @p planner's collision world has them now.
ssg_msgs::PlanArmMotion::Request toPlanArmMotion(const World& world, const ManipulationPlanner& planner,
                                                 const std::vector<double>& start, const std::vector<double>& goal,
                                                 const PlanOptions& options);
/// The answer as a PlanResult (its path: the trajectory's points).
PlanResult fromPlanArmMotion(const ssg_msgs::PlanArmMotion::Response& res);
/// Puts a request's planning scene (held objects, free objects, allowed contacts) into
/// @p planner's collision world; ManipulationPlanner::restore() takes it out. @return
/// false (why in @p error, naming the field) when it names an unknown arm or object or
/// is malformed; the world is then as built.
bool applyPlanningScene(const World& world, ManipulationPlanner& planner, const ssg_msgs::PlanArmMotion::Request& req,
                        std::string& error);
}  // namespace ssg
