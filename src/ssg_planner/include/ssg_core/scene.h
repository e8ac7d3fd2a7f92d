#pragma once
/// @file scene.h
/// Scene files (config/scenes/*.yaml): robots, static bodies, objects, cameras, tasks
/// and scripted disturbances. The schema is in the README. Every pose is in the scene's
/// world frame unless its field says otherwise; lengths in m, angles in rad, times in s.

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg
{
/// A scene file that cannot be used. what() reads "<file>: <key path>: <reason>".
class SceneError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// One kinematic chain of a robot that the planners treat as an arm.
struct ArmSpec
{
  std::string name;           ///< unique within its robot
  std::string root;           ///< root link of the chain (URDF link name)
  std::string tip;            ///< tip link: the gripper's tool point
  std::vector<double> home;   ///< home configuration, one value per movable joint of the chain [rad or m]
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  ///< gripper approach axis in the tip frame (unit)
};

struct RobotSpec
{
  std::string name;                           ///< unique in the scene
  std::string model;                          ///< robot model: config/robots/<model>.urdf.xacro
  std::map<std::string, std::string> args;    ///< xacro arguments of the model
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< base link in the world frame
  bool mobile = false;                        ///< true when the base may move (followed through tf)
  std::string base_frame;                     ///< tf frame of the base link; default "<name>/base_link"
  std::map<std::string, double> joints;       ///< home values of joints outside the arms (e.g. the torso) [rad or m]
  std::vector<ArmSpec> arms;
};

/// A static body (obstacle) or a manipulable object.
struct BodySpec
{
  std::string name;
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< pose of the shape's centre in the world frame
  double mass = 0.0;                                        ///< [kg]; 0 for static bodies
};

/// A simulated depth camera.
struct CameraSpec
{
  std::string name;
  std::string parent;        ///< frame the pose is relative to: "world" or "<robot>/<link>"
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< optical frame (REP 103) in parent
  int width = 0, height = 0;                               ///< image size [pixels]
  double fov = 0.0;          ///< horizontal field of view [rad]
  double range_min = 0.0, range_max = 0.0;                 ///< valid depth range [m]
  double rate = 0.0;         ///< frames per second [Hz]
  double noise = 0.0;        ///< standard deviation of the depth noise [m]
};

/// Carry an object to a goal pose.
struct TaskSpec
{
  std::string name;
  std::string object;        ///< name of an object of the scene
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();  ///< goal pose of the object in the world frame
};

/// Something the simulator does to the world at a time.
struct DisturbanceSpec
{
  enum Action
  {
    MOVE_BASE,        ///< move a mobile robot's base to pose
    MOVE_OBJECT,      ///< put an object at pose
    ADD_OBSTACLE,     ///< add body as a static obstacle
    REMOVE_OBSTACLE   ///< remove the obstacle named target
  };
  double t = 0.0;     ///< simulated time [s]
  Action action = MOVE_BASE;
  std::string target; ///< robot, object or obstacle name (for ADD_OBSTACLE: body.name)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< MOVE_BASE, MOVE_OBJECT: new pose (world)
  std::optional<BodySpec> body;                             ///< ADD_OBSTACLE: the new body
  static const char* actionName(Action a);
};

/// How the D-SSG is built for this scene.
struct GraphSpec
{
  enum ReachModel { SPHERE, VOLUME };
  enum Weight { HOPS, OBSTACLE_COUNT, OBSTACLE_VOLUME };
  ReachModel reach_model = SPHERE;
  Weight weight = HOPS;
  double voxel_size = 0.05;      ///< reach voxel edge [m]
  int samples = 200000;          ///< forward-kinematics samples of a reach volume
  double volume_gain = 10.0;     ///< gain of the obstacle-volume weight [1]
};

struct Scene
{
  std::string file;         ///< path the scene was read from
  std::string name;
  std::string frame = "world";
  GraphSpec graph;
  std::vector<RobotSpec> robots;
  std::vector<BodySpec> bodies;      ///< static obstacles (tables, boxes, cylinders)
  std::vector<BodySpec> objects;     ///< objects to manipulate
  std::vector<CameraSpec> cameras;
  std::vector<TaskSpec> tasks;
  std::vector<DisturbanceSpec> disturbances;

  const RobotSpec* robot(const std::string& name) const;
  const BodySpec* object(const std::string& name) const;
  /// The static bodies as obstacles.
  std::vector<Obstacle> obstacles() const;
};

/// Reads and validates a scene file. @p robots_dir holds the models
/// (<model>.urdf.xacro); empty means "<directory of the file>/../robots".
/// @throws SceneError naming the file, the key path and the reason.
Scene loadScene(const std::string& file, const std::string& robots_dir = "");

/// Directory of the robot models for a scene file (see loadScene).
std::string robotsDirFor(const std::string& scene_file, const std::string& robots_dir = "");
}  // namespace ssg
