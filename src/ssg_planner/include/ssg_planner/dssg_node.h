#pragma once
/// @file dssg_node.h
/// The D-SSG node: keeps the dynamic shared space graph of a scene, follows mobile bases
/// through tf and obstacles from a topic, and publishes the graph latched and only on
/// change.
///
/// Parameters (private): scene (required, path of the scene file), robots_dir,
/// world_frame (default: the scene's frame), update_rate [Hz] (tf polling, default 10),
/// graph/position_tolerance [m], graph/angle_tolerance [rad].
/// Topics: publishes graph (ssg_msgs/SharedSpaceGraph, latched), graph_markers
/// (visualization_msgs/MarkerArray, latched); subscribes obstacles (ssg_msgs/ObstacleArray).
/// Service: get_arm_sequence (ssg_msgs/GetArmSequence).

#include <ros/ros.h>
#include <ssg_msgs/GetArmSequence.h>
#include <ssg_msgs/ObstacleArray.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ssg_core/world.h"
#include "ssg_planner/markers.h"

namespace ssg
{
class DssgNode
{
public:
  /// @throws std::runtime_error (with the reason) when a required parameter is missing
  /// or the scene cannot be loaded (see loadWorld).
  DssgNode(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void readParameters();
  void onTimer(const ros::TimerEvent&);
  void onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg);
  bool onGetArmSequence(ssg_msgs::GetArmSequence::Request& req, ssg_msgs::GetArmSequence::Response& res);
  /// Publishes the graph and markers when @p changes is not empty (or @p force).
  void publish(const GraphChanges& changes, const std::vector<GraphEdge>& removed, bool force = false);
  void publishMarkers();
  std::vector<DrawnSequence> taskSequences() const;

  ros::NodeHandle nh_, pnh_;
  std::string world_frame_;
  double update_rate_ = 10.0;
  double position_tolerance_ = 1e-3, angle_tolerance_ = 1e-3;
  std::optional<World> world_;
  std::mutex mutex_;  // guards world_ and last_query_
  std::optional<DrawnSequence> last_query_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher graph_pub_, marker_pub_;
  ros::Subscriber obstacle_sub_;
  ros::ServiceServer sequence_srv_;
  ros::Timer timer_;
};
}  // namespace ssg
