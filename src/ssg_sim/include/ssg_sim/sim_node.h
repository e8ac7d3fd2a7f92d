#pragma once
/// @file sim_node.h
/// The simulator node: a SimWorld stepped in simulated time, published as /clock,
/// /joint_states, tf (world -> "<robot>/<link>") and the objects' ground truth
/// (~ground_truth, for tests only), with a trajectory action and a gripper action per
/// arm, a disturbance service, and the scene's scripted disturbances at their times.
///
/// Private parameters: ~scene (required), ~robots_dir, ~real_time_factor (1: real
/// time; 0: as fast as it can), ~publish_rate (joint states, tf, ground truth per
/// simulated second; 50), ~step (physics step [s]; 0.002), ~gravity (9.81; the planar
/// scenes take 0), ~disturbances (true: the scene's scripted ones), ~base_speed and
/// ~base_turn_rate (how fast a moved base drives to its new pose; 0.2 m/s, 0.5 rad/s),
/// ~contact_depth (0.001 m: arm contacts deeper than this go on ~arm_contacts,
/// ssg_msgs/Contacts, for tests). Also publishes ~world_markers (the bodies and objects
/// as they are, for RViz, 10 Hz of simulated time), and each scene camera's organised
/// cloud on <camera>/depth/points (sensor_msgs/PointCloud2 in "<camera>_optical", whose
/// tf it publishes; at the camera's rate of simulated time, when someone listens;
/// ~cameras false: none).

#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <ssg_msgs/Disturb.h>
#include <ssg_msgs/FollowJointTrajectoryAction.h>
#include <ssg_msgs/GripperAction.h>
#include <tf2_ros/transform_broadcaster.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ssg_core/world.h"
#include "ssg_sim/camera.h"
#include "ssg_sim/sim_world.h"
#include "ssg_sim/trajectory.h"

namespace ssg_sim
{
class SimNode
{
public:
  /// @throws std::runtime_error for a missing parameter or a scene that cannot be loaded.
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Steps and publishes until shutdown (callbacks run on other threads).
  void run();

private:
  using TrajectoryServer = actionlib::SimpleActionServer<ssg_msgs::FollowJointTrajectoryAction>;
  using GripperServer = actionlib::SimpleActionServer<ssg_msgs::GripperAction>;
  struct Arm
  {
    std::unique_ptr<TrajectoryServer> trajectory;
    std::unique_ptr<TrajectoryFollower> follower;
    std::unique_ptr<GripperServer> gripper;
    ssg_msgs::GripperGoal grip;      ///< the running gripper goal
    double grip_started = 0.0;       ///< its start [s]
  };

  /// What the action servers' callbacks report. They only queue it: they run with the
  /// server's lock held, and the loop takes that lock (to end goals) while it holds
  /// mutex_, so taking mutex_ in them could deadlock.
  enum Event
  {
    TRAJECTORY_GOAL,
    TRAJECTORY_CANCEL,
    GRIPPER_GOAL,
    GRIPPER_CANCEL
  };
  void post(std::size_t arm, Event e);
  /// Handles the queued events (mutex_ held).
  void handleEvents();
  void onTrajectoryGoal(std::size_t arm);
  void onTrajectoryCancel(std::size_t arm);
  void onGripperGoal(std::size_t arm);
  void onGripperCancel(std::size_t arm);
  bool onDisturb(ssg_msgs::Disturb::Request& req, ssg_msgs::Disturb::Response& res);
  /// After a physics step: the followers, the grippers, the scripted disturbances, the
  /// arm contacts.
  void afterStep();
  void finishTrajectory(std::size_t arm);
  void gripperStep(std::size_t arm);
  void publish();
  /// A frame as an organised sensor_msgs/PointCloud2 (x, y, z float32; NaN where nothing is in range).
  static sensor_msgs::PointCloud2 cloudMsg(const DepthCloud& cloud, const std::string& frame, const ros::Time& stamp);
  /// The simulated world for RViz (~world_markers): static bodies grey, objects brown.
  void publishWorldMarkers(const ros::Time& stamp);
  /// Carries out a disturbance and keeps bodies_ up to date.
  void applyDisturbance(const ssg::DisturbanceSpec& d);

  ros::NodeHandle nh_, pnh_;
  ssg::World world_;
  std::unique_ptr<SimWorld> sim_;
  std::mutex mutex_;  ///< guards sim_ and arms_' followers and gripper goals
  std::vector<Arm> arms_;
  std::mutex events_mutex_;  ///< guards events_ only
  std::vector<std::pair<std::size_t, Event>> events_;
  std::vector<std::size_t> pending_disturbances_;  ///< indices into the scene's, in time order
  double real_time_factor_ = 1.0, publish_period_ = 0.02, last_publish_ = -1.0;
  double contact_depth_ = 0.001, last_markers_ = -1.0;
  std::map<std::string, ssg::BodySpec> bodies_;
  struct Camera
  {
    std::unique_ptr<DepthCamera> camera;
    ros::Publisher pub;
    double next = 0.0;  ///< when it takes its next frame [s]
  };
  std::vector<Camera> cameras_;  ///< the static bodies as they are now (scene, disturbances)
  std::map<std::pair<std::string, std::string>, double> contacts_;  ///< arm contacts since the last publication
  ros::Publisher clock_pub_, joint_pub_, truth_pub_, contacts_pub_, world_markers_pub_;
  ros::ServiceServer disturb_srv_;
  tf2_ros::TransformBroadcaster tf_;
};
}  // namespace ssg_sim
