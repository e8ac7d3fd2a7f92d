#pragma once
/// @file markers.h
/// RViz markers of the D-SSG: reach volumes, edges coloured by weight, labels, the
/// current arm sequences and their meet points. All in the graph frame.

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <utility>
#include <vector>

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

/// Colour of an edge of weight @p w when weights span [@p w_min, @p w_max]:
/// green for the cheapest through yellow to red for the dearest.
std_msgs::ColorRGBA weightColor(double w, double w_min, double w_max);
}  // namespace ssg
