#pragma once
/// @file markers.h
/// RViz markers of the D-SSG: reach volumes, edges coloured by weight, labels, the
/// current arm sequences and their meet points. All in the graph frame.

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <utility>
#include <vector>

#include "ssg_core/manipulation.h"
#include "ssg_core/sequence.h"

namespace ssg
{
/// A sequence to draw, with its meet points and the object's start and goal [m].
struct DrawnSequence
{
  ArmSequence sequence;
  std::vector<MeetPoint> meet_points;
  Eigen::Vector3d o_init = Eigen::Vector3d::Zero();
  Eigen::Vector3d o_goal = Eigen::Vector3d::Zero();
};

/// Namespaces: reach, edges, labels, sequence, meet_points. Starts with DELETEALL so
/// that markers of arms or edges that are gone disappear.
visualization_msgs::MarkerArray graphMarkers(const SharedSpaceGraph& graph, const std::vector<DrawnSequence>& sequences,
                                             const std::string& frame, const ros::Time& stamp);

/// A marker that deletes every marker of the display it goes to (RViz of Noetic ignores
/// a DELETEALL's namespace): the first of an array that replaces all it showed.
visualization_msgs::Marker deleteAll(const std::string& frame, const ros::Time& stamp);

/// A manipulation plan: each leg's tool path as a line strip in its arm's colour
/// (armColor; namespace planned_paths, dashed where the gripper is empty: every other
/// segment), its meet points (plan_meet_points, white spheres) and the object's start and
/// goal (plan_object: a small cube each). Starts with a DELETEALL.
visualization_msgs::MarkerArray planMarkers(const ManipulationPlanner& planner, const TaskPlan& plan,
                                            const std::string& frame, const ros::Time& stamp);

/// Bodies drawn as what they are (a cube, a cylinder, a sphere) in @p color, namespace
/// @p ns.
visualization_msgs::MarkerArray bodyMarkers(const std::vector<Obstacle>& bodies, const std::string& ns,
                                            const std_msgs::ColorRGBA& color, const std::string& frame,
                                            const ros::Time& stamp);

/// The colour of World arm @p arm in the plan markers: cyan, yellow, blue, red, light
/// green, violet, then again (none is the graph's green, magenta or orange).
std_msgs::ColorRGBA armColor(std::size_t arm);

/// Colour of an edge of weight @p w when weights span [@p w_min, @p w_max]:
/// green for the cheapest through yellow to red for the dearest.
std_msgs::ColorRGBA weightColor(double w, double w_min, double w_max);
}  // namespace ssg
