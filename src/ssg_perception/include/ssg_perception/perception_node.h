#pragma once
/// @file perception_node.h
/// The perception node: each camera cloud (sensor_msgs/PointCloud2, organised, x y z
/// float32) in the world frame by tf, the robots' own points removed by their links'
/// shapes where tf has them, segmented (ssg_perception::segment), the objects' ids kept
/// from frame to frame, and all but the objects to be manipulated (the detections that
/// match a scene object's shape, matchingModel) put into the obstacle map.
///
/// Parameters (private): ~scene (required: the robots, the world frame, and the arms'
/// reach spheres, whose box the cloud is cropped to), ~robots_dir, ~voxel (0.01),
/// ~resolution (0.02), ~max_range (3.0), ~self_padding (0.03), ~supports_in_octree
/// (false: the supports' tops, within a voxel of their height, are left out of the
/// octree: an object resting there would be inside their voxels; the tables are the
/// scene's bodies), ~tip_clearance (0.15: what is within this of an arm's tip, a held
/// object, stays out of the octree) [m].
/// ~publish_obstacles (true: the scene's bodies, the map, and the obstacles perceived,
/// PerceivedObstacles, on obstacles, for the D-SSG's weights and the planner: in place of
/// scene_obstacles_node).
/// ~clouds (["cloud"]: the cameras' cloud topics; the objects each sees are merged, and
/// every cloud goes into the one octree from its own camera).
/// Subscribes: the clouds. Publishes: detected_objects (ssg_msgs/DetectedObjects: every
/// camera's latest objects, each named by the scene object it matches, if any), octomap
/// (ssg_msgs/OctomapBinary),
/// obstacles (ssg_msgs/ObstacleArray, latched, on change), perception_markers
/// (visualization_msgs/MarkerArray: the objects, the occupied voxels). A cloud that is empty, all NaN, unorganised, without x
/// y z float32 fields, or in a frame tf cannot place gets a warning, and the last good
/// outputs go out again marked stale, with the reason.

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <ssg_msgs/DetectedObjects.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ssg_core/world.h"
#include "ssg_perception/obstacle_map.h"
#include "ssg_perception/perceived_obstacles.h"
#include "ssg_perception/segmentation.h"

namespace ssg_perception
{
class PerceptionNode
{
public:
  /// @throws std::runtime_error on a missing or bad parameter, or a scene that does not load.
  PerceptionNode(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  /// What one camera's cloud gives: its latest good detections, their ids kept from its
  /// frame before, its obstacles kept steady.
  struct View
  {
    std::string topic;
    ros::Subscriber sub;
    ObjectTracker tracker;
    PerceivedObstacles perceived;
    std::vector<ssg::Obstacle> objects;  // the latest good cloud's, ids prefixed when there are several views
    std::vector<std::string> models;     // per object: the scene object it is, or ""
    std::vector<double> support_heights;
  };

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg, std::size_t view);
  /// The last good outputs again, stale, saying @p why.
  void stale(const std_msgs::Header& header, std::size_t view, const std::string& why);
  /// Every view's latest objects in one message (one seen by two cameras once).
  void publishObjects(const ros::Time& stamp, bool is_stale, const std::string& why);
  void publishMap(const ros::Time& stamp, bool is_stale);
  void publishObstacles(const ros::Time& stamp);

  ros::NodeHandle nh_, pnh_;
  ssg::World world_;
  std::string frame_;
  SegmentOptions seg_;
  std::unique_ptr<ObstacleMap> map_;
  std::deque<View> views_;          // (a deque: the subscribers' callbacks hold their view's index)
  bool supports_in_octree_ = false;
  double tip_clearance_ = 0.15;
  std::vector<ssg::Obstacle> map_bodies_;  // the scene's bodies
  std::map<std::string, ssg::Obstacle> last_found_;  // each scene object (its model) where last found
  ros::Time last_stamp_;            // of the newest good cloud
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_{tf_};
  ros::Publisher objects_pub_, map_pub_, markers_pub_, obstacles_pub_;
};
}  // namespace ssg_perception
