#pragma once
/// @file sim_world.h
/// The simulated world, on Bullet and with no ROS include: a scene's robots as
/// articulated bodies (btMultiBody, one per robot, fixed joints merged into their
/// parent link) driven by joint motors, its static bodies and objects as rigid bodies
/// under gravity, grippers that hold an object only while they touch it, and the
/// scene's disturbances. Time advances in fixed steps. Names: joints "<robot>/<joint>",
/// links "<robot>/<link>" (the URDF's), bodies and objects by their scene names.
/// Lengths in m, angles in rad, times in s.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ssg_core/world.h"

namespace ssg_sim
{
/// A request the simulated world cannot carry out (unknown name, bad value); what()
/// names what is wrong.
class SimError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct SimOptions
{
  double step = 0.002;          ///< physics step [s]
  double gravity = 9.81;        ///< [m/s^2], along -z of the world
  double friction = 0.9;        ///< of every body and link
  double default_effort = 200;  ///< joint effort where the URDF gives none (0) [N m or N]
  double min_link_mass = 0.05;  ///< lighter moving links are made this heavy [kg] (stiff motors need it)
  /// Joint motors: the fraction of the position error removed per step, and the gain
  /// on the velocity error (Bullet's btMultiBodyJointMotor kp, kd).
  double position_gain = 0.2, velocity_gain = 1.0;
  double touch_distance = 0.003;  ///< a gripper touches an object nearer than this [m]
  /// How fast a mobile base drives to a new pose (driveBase, and the MOVE_BASE
  /// disturbance): along the straight line and about the vertical [m/s, rad/s].
  double base_speed = 0.2, base_turn_rate = 0.5;
};

/// Two things in contact: links ("<robot>/<link>") or bodies and objects (scene names).
struct Contact
{
  std::string a, b;
  int arm_a = -1, arm_b = -1;  ///< the world arm each belongs to (-1: none, or a robot's own body)
  bool a_is_object = false, b_is_object = false;  ///< a scene object (not a static body or a link)
  double depth = 0.0;  ///< penetration [m] (>= 0)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on a, world frame
};

/// One robot arm's gripper as the simulator sees it.
struct GripperState
{
  std::string held;                      ///< the object it holds, or empty
  std::vector<std::string> finger_joints;  ///< its moving finger joints (none: a rigid gripper)
};

class SimWorld
{
public:
  /// Builds the simulated world of @p world's scene (which must outlive it): robots at their base poses, arms
  /// and the robots' other joints at home, static bodies, objects at their poses.
  /// @throws SimError for a model the simulator cannot build (a floating or planar joint).
  explicit SimWorld(const ssg::World& world, const SimOptions& options = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  const ssg::World& world() const { return world_; }
  const SimOptions& options() const { return options_; }

  /// Advances @p n physics steps.
  void step(int n = 1);
  /// Simulated time since the start [s].
  double time() const;
  /// Physics steps taken since the start.
  long steps() const;

  // ---- joints -----------------------------------------------------------------------
  /// Every movable joint of every robot, "<robot>/<joint>", in a fixed order.
  const std::vector<std::string>& jointNames() const;
  /// Index of @p name in jointNames(), or -1.
  int jointIndex(const std::string& name) const;
  /// Limits of joint @p j (velocity 0 where the URDF gives none).
  const ssg::JointLimits& jointLimits(int j) const;
  /// Current positions and velocities, in jointNames() order.
  std::vector<double> jointPositions() const;
  std::vector<double> jointVelocities() const;
  /// Joint indices of world arm @p arm (index into world().arms()), in chain order.
  const std::vector<int>& armJoints(std::size_t arm) const;
  /// Drives joint @p j's motor to @p position at @p velocity (feed-forward).
  void setJointTarget(int j, double position, double velocity = 0.0);
  /// Puts joint @p j at @p position at rest, at once (and its motor's target there).
  void resetJoint(int j, double position);

  // ---- poses --------------------------------------------------------------------------
  /// World pose of a robot link, "<robot>/<link>" (any URDF link, fixed ones too).
  /// @throws SimError for an unknown link.
  Eigen::Isometry3d linkPose(const std::string& link) const;
  /// Every robot link: its name and world pose.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> linkPoses() const;
  /// The scene's objects (movable bodies), by name, and their world poses.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> objectPoses() const;
  /// World pose of an object or static body. @throws SimError for an unknown name.
  Eigen::Isometry3d bodyPose(const std::string& name) const;
  /// Base pose of robot @p robot (index into the scene's robots).
  Eigen::Isometry3d basePose(std::size_t robot) const;

  // ---- rays -----------------------------------------------------------------------
  /// Casts rays from @p origin (world) along the unit directions @p dirs (world) into the
  /// world as it is now (robots, static bodies, objects): @p hit [i] is the distance to
  /// the first surface along ray i within [@p range_min, @p range_max], or NaN. One call
  /// casts them all (the depth cameras' batch).
  void castRays(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& dirs, double range_min,
                double range_max, std::vector<float>& hit) const;
  /// One ray by Bullet's own btCollisionWorld::rayTest: the distance to the first
  /// surface within @p range along @p dir, or NaN (the reference castRays is checked against).
  double firstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range) const;

  // ---- grippers -------------------------------------------------------------------
  /// World arm @p arm's gripper.
  const GripperState& gripper(std::size_t arm) const;
  /// Moves the fingers of arm @p arm's gripper: @p closure 0 open, 1 closed (rigid
  /// grippers have none to move).
  void setFingers(std::size_t arm, double closure);
  /// The object that arm @p arm's gripper (the tip link, its fixed parts and fingers)
  /// touches, or empty (the nearest when several).
  std::string touchedObject(std::size_t arm) const;
  /// Holds @p object in arm @p arm's gripper where it is now (a fixed constraint); the
  /// fingers stop where they are.
  /// @throws SimError when the gripper holds something, or does not touch @p object.
  void attach(std::size_t arm, const std::string& object);
  /// Lets go of what arm @p arm holds (nothing when it holds nothing).
  void release(std::size_t arm);

  // ---- contacts -------------------------------------------------------------------
  /// Every pair in contact now (penetration or within @p margin), from the narrow phase.
  std::vector<Contact> contacts(double margin = 0.0) const;
  /// The first contact deeper than @p depth between a link of world arm @p arm and
  /// anything but an object (another arm, a robot, a static body), or none.
  std::optional<Contact> collision(std::size_t arm, double depth) const;
  /// Every contact deeper than @p depth between an arm's link and anything but an object.
  std::vector<Contact> armContacts(double depth) const;

  // ---- disturbances ---------------------------------------------------------------
  /// Puts robot @p robot's base at @p pose (world), at once.
  void moveBase(std::size_t robot, const Eigen::Isometry3d& pose);
  /// Drives robot @p robot's base to @p pose (world) over the next steps, at
  /// SimOptions::base_speed and base_turn_rate (position and heading arriving together);
  /// what it holds comes with it. A new drive replaces the one under way.
  void driveBase(std::size_t robot, const Eigen::Isometry3d& pose);
  /// Whether robot @p robot's base is still driving.
  bool baseDriving(std::size_t robot) const;
  /// Puts an object at @p pose, at rest (it is released first when held).
  void moveObject(const std::string& object, const Eigen::Isometry3d& pose);
  /// Adds a static body. @throws SimError when the name is taken.
  void addObstacle(const ssg::BodySpec& body);
  /// Removes a static body. @throws SimError for an unknown name.
  void removeObstacle(const std::string& name);
  /// Carries out a scripted disturbance (MOVE_BASE drives the base there: driveBase).
  void apply(const ssg::DisturbanceSpec& disturbance);

  /// Index of robot @p name in the scene, or -1.
  int robotIndex(const std::string& name) const;
  /// Index of arm "<robot>/<arm>" in world().arms(), or -1.
  int armIndex(const std::string& id) const;

  /// The Bullet state (src/core/sim_bullet.h, private to ssg_sim_core).
  struct Impl;

private:
  const ssg::World& world_;
  SimOptions options_;
  std::unique_ptr<Impl> impl_;
};
}  // namespace ssg_sim
