#pragma once
/// @file collision_world.h
/// The collision world on FCL: every arm link as the primitive shapes of its URDF
/// collision model, the robots' bodies, static obstacles, an OctoMap octree, objects
/// held by grippers, and allowed-collision pairs. Poses in the world frame [m].

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ssg_core/geometry.h"
#include "ssg_core/robot_model.h"

namespace octomap
{
class OcTree;
}

namespace ssg
{
/// One clearance channel of an arm (CollisionWorld::sweepChannels).
struct SweepChannel
{
  /// Per joint: how far that joint's motion can move the channel's two parts against
  /// each other, per unit, whatever the configuration [m/rad, m/m].
  std::vector<double> radii;
  bool world = false;  ///< one part is everything but the arm (other arms included)
};

/// Collision checking of the arms against each other, themselves and the world.
/// Every collision element has an owner name: "<robot>/<link>" for robot links,
/// "obstacle/<id>" for obstacles, "object/<id>" for objects (free or held), "octree".
class CollisionWorld
{
public:
  struct Options
  {
    int acm_samples = 300;             ///< random configurations for the always-colliding test
    double link_padding = 0.0;         ///< robot link shapes grow by this much all round [m]
    double always_fraction = 0.95;     ///< pairs colliding in this share of them are allowed
    std::uint64_t seed = 1;
  };

  CollisionWorld();
  explicit CollisionWorld(Options options);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Adds a robot: its links' collision shapes, with the joints outside @p arms at
  /// @p joints (others 0), its base at @p base_pose. Pairs of adjacent links and pairs
  /// that collide in nearly every configuration are allowed. @return the robot index.
  int addRobot(const std::string& name, std::shared_ptr<const RobotModel> model, const Eigen::Isometry3d& base_pose,
               const std::map<std::string, double>& joints,
               const std::vector<std::pair<std::string, std::shared_ptr<const ArmModel>>>& arms);
  /// Index of an arm by its id (the name given to addRobot), -1 if none.
  int arm(const std::string& id) const;
  std::size_t armCount() const;
  const ArmModel& armModel(int arm) const;
  /// The arm's root link in the world [m].
  const Eigen::Isometry3d& armBase(int arm) const;

  void setBasePose(int robot, const Eigen::Isometry3d& base_pose);
  void setConfiguration(int arm, const std::vector<double>& q);
  const std::vector<double>& configuration(int arm) const;
  /// Pose of the arm's tip (tool point) in the world at @p q.
  Eigen::Isometry3d toolPose(int arm, const std::vector<double>& q) const;

  void addObstacle(const Obstacle& obstacle);
  bool removeObstacle(const std::string& id);
  void clearObstacles();
  /// A free object (something to pick): an obstacle named "object/<id>".
  void addObject(const Obstacle& object);
  bool removeObject(const std::string& id);
  /// Occupied voxels of @p tree are obstacles; nullptr removes the octree. Its inner
  /// nodes' occupancy must be their children's greatest (OcTree::updateInnerOccupancy
  /// after lazy updates), as FCL assumes too. Set it after the robots: it builds a
  /// distance field (VoxelField) reaching as far as their links need.
  void setOctree(std::shared_ptr<const octomap::OcTree> tree);

  /// The arm holds object @p id (removed from the free objects if it was one) at
  /// @p object_in_tool, the object's pose in the tip frame. Contacts between the object
  /// and the links of the arm beyond its last joint are allowed.
  void attach(int arm, const std::string& id, const Shape& shape, const Eigen::Isometry3d& object_in_tool);
  /// Lets the arm's held object go; @return its pose in the world (an object again
  /// when @p keep_as_object).
  Eigen::Isometry3d detach(int arm, bool keep_as_object = true);
  bool holding(int arm) const;
  /// What arm @p arm holds: the object's id and shape, and its pose in the tool frame.
  /// @return false when it holds nothing.
  bool heldObject(int arm, Obstacle& object_in_tool) const;
  /// The free objects (not held) where they are.
  std::vector<Obstacle> objects() const;

  /// Allows (or forbids again) contacts between two owners, e.g. a gripper link and
  /// "object/<id>" while it grasps.
  void allow(const std::string& owner_a, const std::string& owner_b, bool allowed = true);
  bool allowed(const std::string& owner_a, const std::string& owner_b) const;
  /// The allowed pairs as they are now, to put back with restoreAllowed().
  struct AllowedSnapshot
  {
    std::vector<std::uint64_t> pairs;
  };
  AllowedSnapshot allowedSnapshot() const;
  void restoreAllowed(const AllowedSnapshot& snapshot);
  /// The pairs allowed now that @p snapshot did not allow, as owner names.
  std::vector<std::pair<std::string, std::string>> allowedBeyond(const AllowedSnapshot& snapshot) const;
  /// Allows the grippers of arms @p a and @p b to touch (at a handoff). @return the pairs
  /// that were not allowed before, for revokeAllowed().
  std::vector<std::pair<std::string, std::string>> allowGrippers(int a, int b);
  /// Forbids again pairs that allowGrippers() (or allow()) granted.
  void revokeAllowed(const std::vector<std::pair<std::string, std::string>>& pairs);
  /// The links of an arm beyond its last joint (its gripper), as owner names.
  std::vector<std::string> gripperOwners(int arm) const;

  /// True when arm @p arm at @p q (others where they are) touches anything not allowed.
  bool inCollision(int arm, const std::vector<double>& q) const;
  /// True when the current state of every arm has a contact that is not allowed.
  bool inCollision() const;
  /// Colliding owner pairs of arm @p arm at @p q, for messages and tests.
  std::vector<std::pair<std::string, std::string>> contacts(int arm, const std::vector<double>& q) const;
  /// For a message that arm @p arm at @p q is in collision: ": <owner> with <owner>", its
  /// first colliding pair, or empty when contacts() names none.
  std::string contactNote(int arm, const std::vector<double>& q) const;
  /// Least distance from arm @p arm at @p q (links and held object) to everything it may
  /// not touch [m], exact; 0 when in contact; @p cap when it is at least that.
  double clearance(int arm, const std::vector<double>& q,
                   double cap = std::numeric_limits<double>::infinity()) const;
  /// Least distance between the parts (links and held objects) of arms @p a and @p b at
  /// their configurations [m], exact; @p cap when it is at least that; 0 in contact.
  /// Allowed pairs are left out.
  double armsDistance(int a, int b, double cap = std::numeric_limits<double>::infinity()) const;
  /// The same between arm @p a's parts and the free object @p id (@p cap when there is none).
  double objectDistance(int a, const std::string& id, double cap = std::numeric_limits<double>::infinity()) const;
  /// For certified space-time checks of arms that move at once. An arm's parts are the
  /// shapes of its links, in order, then its held object; each moves with one of its
  /// sweepChannels(): the world channel of its link (or of the held object), the one that
  /// bounds how far it moves.
  struct PartGap
  {
    int part_a = -1, part_b = -1;        ///< the parts (-1: the free object)
    int channel_a = -1, channel_b = -1;  ///< their channels (-1: the free object)
    double distance = 0.0;               ///< [m], exact; 0 in contact
  };
  /// The pairs of parts of arms @p a and @p b at their configurations nearer than
  /// reach_a[channel_a] + reach_b[channel_b] [m] (both indexed as sweepChannels()), with
  /// their distance. Allowed pairs are left out.
  std::vector<PartGap> nearParts(int a, int b, const std::vector<double>& reach_a,
                                 const std::vector<double>& reach_b) const;
  /// The same between arm @p a's parts and the free object @p id (none when there is none).
  std::vector<PartGap> nearObject(int a, const std::string& id, const std::vector<double>& reach_a) const;
  /// The distance of one such pair, as the arms are now, up to @p cap [m]: arm @p a's
  /// part @p part_a and arm @p b's part @p part_b (@p b -1: the free object @p id).
  double partDistance(int a, int part_a, int b, int part_b, const std::string& id, double cap) const;
  /// For certified motion checks: -1 when arm @p arm at @p q touches anything it may not,
  /// else a lower bound on its clearance() that is at most @p cap [m] (0 when it is free
  /// but too close to bound). Cheaper than clearance(); with @p cap 0, inCollision().
  double clearanceBound(int arm, const std::vector<double>& q, double cap) const;
  /// For each joint of arm @p arm, how far any point of its links and held object can
  /// move per unit of that joint's motion, whatever the configuration [m/rad, m/m]: a
  /// straight joint-space move by dq moves no point by more than sum_j radii[j] |dq_j|.
  std::vector<double> sweepRadii(int arm) const;
  /// Finer certificates: the clearance of arm @p arm split into channels, one per pair
  /// of parts that move rigidly (everything else and a link, two links, the held object
  /// and a link). Only the joints between a channel's parts move them against each other,
  /// so a close pair that hardly moves (two wrist links) no longer shortens every step.
  std::vector<SweepChannel> sweepChannels(int arm) const;
  /// -1 when arm @p arm at @p q touches anything it may not; else lowers each bounds[c]
  /// (on entry, channel c's cap [m]) to a lower bound on channel c's clearance, and
  /// returns the least. @p bounds has one entry per sweepChannels() channel.
  double channelClearances(int arm, const std::vector<double>& q, std::vector<double>& bounds) const;
  /// The owner names of what a solid @p shape at @p pose (world) would touch: obstacles,
  /// free objects, the octree, the robots' bodies, and (with @p arms) the arms where they are.
  std::vector<std::string> shapeContacts(const Shape& shape, const Eigen::Isometry3d& pose, bool arms = true) const;
  /// Least distance from the point @p p to any obstacle, object, octree or robot link [m];
  /// @p cap when it is at least that.
  double pointClearance(const Eigen::Vector3d& p, double cap = std::numeric_limits<double>::infinity()) const;

  /// Collision pairs tested so far (for benchmarks).
  std::size_t checks() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace ssg
