#pragma once
/// @file transfer_planner_node.h
/// The integration node: actionlib servers that plan transfers (arm sequence, meet
/// points, every arm's motion) on the latest D-SSG, one at a time or several together
/// (scheduled to run at the same time where that is safe). Goals that arrive together
/// are queued and planned one at a time; every goal ends with a status and a result code.
/// Goals and cancels are answered while a plan runs; what graphs and obstacles bring
/// meanwhile (each arm's latest base pose, the latest obstacles) is applied before the
/// next plan. A canceled goal ends at once when queued; while planned, at the planner's
/// next check (within its search, or before its next leg: a leg on a remote arm planner
/// runs to its end), with code CANCELED.
///
/// Parameters (private): scene (required), robots_dir; remote_arm_planners (false): plan
/// each leg's motion on the arm's planner node (service <arm_planners_ns><arm>/plan_arm_motion,
/// arm_planners_ns "/" by default) instead of here; use_octomap (false): the occupied
/// voxels of octomap (ssg_msgs/OctomapBinary, from perception) are obstacles too;
/// objects_from_perception (false): each scene object is where perception last found it
/// (detected_objects, ssg_msgs/DetectedObjects: the detection named by its model, the one
/// nearest to where the object was before), not where the scene file has it, and a goal
/// for one not found within object_wait (3 s) ends OBJECT_NOT_SEEN (unless an arm holds it).
/// Actions: plan_transfer (ssg_msgs/PlanTransfer), plan_transfers (ssg_msgs/PlanTransfers).
/// Subscribes: graph (ssg_msgs/SharedSpaceGraph: the arms' base poses),
/// obstacles (ssg_msgs/ObstacleArray, in the graph frame). Publishes plan_markers
/// (visualization_msgs/MarkerArray, latched): the latest plan's tool paths by arm, its
/// meet points, the object's start and goal.

#include <actionlib/server/action_server.h>
#include <ros/ros.h>
#include <ssg_msgs/DetectedObjects.h>
#include <ssg_msgs/ObstacleArray.h>
#include <ssg_msgs/OctomapBinary.h>
#include <ssg_msgs/PlanTransferAction.h>
#include <ssg_msgs/PlanTransfersAction.h>
#include <ssg_msgs/SharedSpaceGraph.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <variant>

#include "ssg_core/manipulation.h"

namespace octomap
{
class OcTree;
}

namespace ssg
{
class TransferPlannerNode
{
public:
  /// @throws std::runtime_error when ~scene is missing or cannot be loaded.
  TransferPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TransferPlannerNode();

private:
  using Server = actionlib::ActionServer<ssg_msgs::PlanTransferAction>;
  using GoalHandle = Server::GoalHandle;
  using TasksServer = actionlib::ActionServer<ssg_msgs::PlanTransfersAction>;
  using TasksHandle = TasksServer::GoalHandle;
  using AnyGoal = std::variant<GoalHandle, TasksHandle>;

  template <typename Feedback, typename Handle>
  void onGoal(Handle gh);
  template <typename Result, typename Handle>
  void onCancel(Handle gh);
  void onGraph(const ssg_msgs::SharedSpaceGraph::ConstPtr& msg);
  void onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg);
  void onOctomap(const ssg_msgs::OctomapBinary::ConstPtr& msg);
  void onDetectedObjects(const ssg_msgs::DetectedObjects::ConstPtr& msg);
  /// Takes the latest sightings and puts each scene object that perception found where
  /// it was found (the sighting nearest to where it was before), the planner's objects too.
  void applySightings();
  /// Whether perception has found @p object, waiting up to ~object_wait for it.
  bool waitToSee(const std::string& object);
  void work();
  /// Applies the base poses, graph version and obstacles that came since the last plan
  /// (each may be empty).
  void applyPending(const std::map<int, Eigen::Isometry3d>& bases, std::optional<std::uint64_t> graph_version,
                    std::optional<std::vector<Obstacle>> obstacles);
  void plan(GoalHandle gh);
  void planSeveral(TasksHandle gh);
  /// The planner, built at the first goal.
  ManipulationPlanner& planner();
  /// A leg's motion planned by World arm @p arm's planner node.
  PlanResult planRemotely(std::size_t arm, const std::vector<double>& start, const std::vector<double>& goal,
                          const PlanOptions& options);

  ros::NodeHandle nh_, pnh_;
  // The world and its planner are the worker thread's alone (after construction).
  std::optional<World> world_;
  std::unique_ptr<ManipulationPlanner> planner_;  // built at the first goal, updated as the world changes
  std::uint64_t graph_version_ = 0;
  std::string frame_;                   // the graph frame
  // Graph node index of each arm id, for the callbacks (the graph is the worker's).
  std::map<std::string, int> node_index_;
  bool remote_ = false;
  std::string arm_planners_ns_ = "/";
  std::map<std::size_t, ros::ServiceClient> arm_clients_;

  // Goals, and the latest graph and obstacles not yet applied, under queue_mutex_.
  std::deque<AnyGoal> queue_;
  std::map<int, Eigen::Isometry3d> pending_bases_;  // by graph node, the latest good pose of each
  std::optional<std::uint64_t> pending_graph_version_;
  std::optional<std::vector<Obstacle>> pending_obstacles_;  // checked, in the graph frame
  std::optional<std::map<std::string, std::vector<Eigen::Isometry3d>>> pending_sightings_;  // by scene object
  bool objects_from_perception_ = false;
  double object_wait_ = 3.0;  // [s]
  std::set<std::string> seen_;  // the scene objects perception has found (objects_from_perception)
  std::shared_ptr<octomap::OcTree> pending_octree_;         // the latest octomap read, not yet applied
  std::shared_ptr<const octomap::OcTree> octree_, applied_octree_;  // the worker's: the latest, and the planner's
  std::optional<AnyGoal> active_;  // the goal being planned
  std::atomic<bool> cancel_active_{false};
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  bool stopping_ = false;

  ros::Subscriber graph_sub_, obstacle_sub_, octomap_sub_, objects_sub_;
  ros::Publisher plan_markers_pub_;  // the latest plan's markers (planMarkers), latched
  std::unique_ptr<Server> server_;
  std::unique_ptr<TasksServer> tasks_server_;
  std::thread worker_;
};
}  // namespace ssg
