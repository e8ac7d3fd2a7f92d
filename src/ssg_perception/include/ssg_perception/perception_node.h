#pragma once
/// @file perception_node.h
/// The perception node: each camera cloud (sensor_msgs/PointCloud2, organised, x y z
/// float32) in the world frame by tf, the robots' own points removed by their links'
/// shapes where tf has them, segmented (ssg_perception::segment), the objects' ids kept
/// from frame to frame, and all but the objects to be manipulated (the detections that
/// match a scene object's shape, matchesModel) put into the obstacle map.
///
/// Parameters (private): ~scene (required: the robots, the world frame, and the arms'
/// reach spheres, whose box the cloud is cropped to), ~robots_dir, ~voxel (0.01),
/// ~resolution (0.02), ~max_range (3.0), ~self_padding (0.03), ~supports_in_octree
/// (false: the supports' tops, within a voxel of their height, are left out of the
/// octree: an object resting there would be inside their voxels; the tables are the
/// scene's bodies).
/// Subscribes: cloud. Publishes: detected_objects (ssg_msgs/DetectedObjects), octomap
/// (ssg_msgs/OctomapBinary), perception_markers (visualization_msgs/MarkerArray: the
/// objects, the occupied voxels). A cloud that is empty, all NaN, unorganised, without x
/// y z float32 fields, or in a frame tf cannot place gets a warning, and the last good
/// outputs go out again marked stale, with the reason.

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <ssg_msgs/DetectedObjects.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>
#include <vector>

#include "ssg_core/world.h"
#include "ssg_perception/obstacle_map.h"
#include "ssg_perception/segmentation.h"

namespace ssg_perception
{
class PerceptionNode
{
public:
  /// @throws std::runtime_error on a missing or bad parameter, or a scene that does not load.
  PerceptionNode(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  /// The last good outputs again, stale, saying @p why.
  void stale(const std_msgs::Header& header, const std::string& why);
  void publishMap(const ros::Time& stamp, bool is_stale);

  ros::NodeHandle nh_, pnh_;
  ssg::World world_;
  std::string frame_;
  SegmentOptions seg_;
  std::unique_ptr<ObstacleMap> map_;
  ObjectTracker tracker_;
  std::vector<ssg::Shape> models_;  // the scene's objects' shapes: the objects to be manipulated
  bool supports_in_octree_ = false;
  ssg_msgs::DetectedObjects last_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_{tf_};
  ros::Subscriber cloud_sub_;
  ros::Publisher objects_pub_, map_pub_, markers_pub_;
};
}  // namespace ssg_perception
