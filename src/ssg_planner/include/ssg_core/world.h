#pragma once
/// @file world.h
/// A scene made usable: its robot models loaded (xacro, URDF, KDL), its arms with
/// their reach models and poses, and the D-SSG built over them.

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ssg_core/graph.h"
#include "ssg_core/robot_model.h"
#include "ssg_core/scene.h"
#include "ssg_core/sequence.h"

namespace ssg
{
struct WorldArm
{
  std::string id;                        ///< "<robot>/<arm>"
  std::size_t robot = 0;                 ///< index into Scene::robots
  std::size_t arm = 0;                   ///< index into RobotSpec::arms
  std::shared_ptr<const RobotModel> model;
  std::shared_ptr<const ArmModel> chain;
  Eigen::Isometry3d root_in_base = Eigen::Isometry3d::Identity();  ///< arm root in the robot base, at home
  ReachSphere sphere;                    ///< arm root frame
  std::shared_ptr<const ReachVolume> volume;  ///< arm root frame; set for the volume model
};

struct WorldOptions
{
  std::string robots_dir;   ///< robot models; empty: next to the scene (see loadScene)
  std::string cache_dir = defaultReachCacheDir();  ///< reach volume cache; empty: none
};

class World
{
public:
  /// Loads @p scene_file and everything it names. @throws SceneError naming the key
  /// path of what is wrong (a bad model, link, home configuration...).
  static World load(const std::string& scene_file, const WorldOptions& options = {});

  const Scene& scene() const { return scene_; }
  const std::vector<WorldArm>& arms() const { return arms_; }
  SharedSpaceGraph& graph() { return graph_; }
  const SharedSpaceGraph& graph() const { return graph_; }
  SearchMethod searchMethod() const;
  /// Pose of arm @p i's root in the world for a robot base at @p base_pose.
  Eigen::Isometry3d armPose(std::size_t i, const Eigen::Isometry3d& base_pose) const;
  /// Indices of the arms of robot @p robot.
  std::vector<std::size_t> armsOf(std::size_t robot) const;

  /// Moves every arm of robot @p robot for its base at @p base_pose (world frame).
  GraphChanges moveBase(std::size_t robot, const Eigen::Isometry3d& base_pose);
  /// Carries out a scripted disturbance on the graph: a base move, an obstacle added or
  /// removed, or an object moved (which changes objectPose, not the graph).
  GraphChanges apply(const DisturbanceSpec& disturbance);
  /// How long building the graph took at load [ms].
  double graphBuildMs() const { return graph_build_ms_; }
  /// The current pose of an object (the scene's, unless a disturbance moved it).
  const Eigen::Isometry3d& objectPose(const std::string& object) const;
  /// Puts @p object at @p pose (where perception found it). @throws SceneError for an
  /// object the scene does not have.
  void setObjectPose(const std::string& object, const Eigen::Isometry3d& pose);

private:
  Scene scene_;
  std::vector<Obstacle> obstacles_;
  std::map<std::string, Eigen::Isometry3d> object_poses_;
  double graph_build_ms_ = 0.0;
  std::vector<WorldArm> arms_;
  SharedSpaceGraph graph_;
};

GraphOptions graphOptions(const GraphSpec& spec);
}  // namespace ssg
