#pragma once
/// @file robot_model.h
/// Robot models from URDF: the KDL tree of a robot and its arms as KDL chains with
/// joint limits and forward kinematics. Lengths in m, angles in rad.

#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/tree.hpp>
#include <urdf_model/model.h>
#include <urdf_world/types.h>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg
{
/// A model that cannot be built (bad URDF, unknown link, xacro failure).
class ModelError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A KDL frame as an Eigen isometry.
Eigen::Isometry3d toEigen(const KDL::Frame& frame);
/// A URDF pose as an Eigen isometry.
Eigen::Isometry3d toEigen(const urdf::Pose& pose);

/// A URDF link's collision primitives (boxes, cylinders, spheres; meshes are skipped),
/// each with its origin in the link frame, in the URDF's order.
std::vector<std::pair<Shape, Eigen::Isometry3d>> collisionShapes(const urdf::Link& link);

/// Expands a xacro file with arguments ("name:=value") by running the xacro program
/// (SSG_XACRO, else `xacro` on PATH). @throws ModelError with xacro's own message.
std::string expandXacro(const std::string& file, const std::map<std::string, std::string>& args);

struct JointLimits
{
  double lower = 0.0;       ///< [rad or m]
  double upper = 0.0;       ///< [rad or m]
  double velocity = 0.0;    ///< [rad/s or m/s]
  bool continuous = false;  ///< no position limits
};

/// One arm: a serial chain from a root link to a tool point.
class ArmModel
{
public:
  /// One segment of the chain, as the fast kinematics walk it (in the segment's parent
  /// frame): its joint, a rotation about `axis` through `origin` or a translation along
  /// `axis` (or none), then `tip`, the segment's tip frame at joint value 0.
  struct Segment
  {
    enum Type
    {
      FIXED,
      REVOLUTE,
      PRISMATIC
    } type = FIXED;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), origin = Eigen::Vector3d::Zero();
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
    Eigen::Vector3d tip_from_origin = Eigen::Vector3d::Zero();  ///< tip.translation() - origin
  };

  /// @throws ModelError for a joint whose motion the fast kinematics would get wrong
  /// (checked against KDL's solver).
  ArmModel(KDL::Chain chain, std::vector<std::string> joint_names, std::vector<JointLimits> limits,
           std::string root, std::string tip);

  const KDL::Chain& chain() const { return chain_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::vector<JointLimits>& limits() const { return limits_; }
  const std::string& root() const { return root_; }
  const std::string& tip() const { return tip_; }
  std::size_t dof() const { return joint_names_.size(); }

  const std::vector<Segment>& segments() const { return segments_; }
  /// Pose of the tip link in the root link frame at configuration @p q (size dof()).
  Eigen::Isometry3d forward(const std::vector<double>& q) const;
  /// Every segment's tip frame at @p q (dof() values), with the root at @p root:
  /// frames[s] after segment s, the last the tip. No allocation once @p frames is sized.
  void segmentFrames(const double* q, const Eigen::Isometry3d& root, std::vector<Eigen::Isometry3d>& frames) const;
  /// Poses in the root frame of every movable joint's frame, then the tip, at @p q.
  std::vector<Eigen::Isometry3d> jointFrames(const std::vector<double>& q) const;
  /// Joint axes in the root frame at @p q, one per movable joint (unit vectors).
  std::vector<Eigen::Vector3d> jointAxes(const std::vector<double>& q) const;
  /// True when every value of @p q lies within its joint's limits (+ tol).
  bool withinLimits(const std::vector<double>& q, double tol = 1e-9) const;
  /// A configuration drawn uniformly within the limits (continuous joints in [-pi, pi]).
  std::vector<double> randomConfiguration(std::mt19937_64& rng) const;
  /// The tip pose and the geometric Jacobian at @p q, both in the root frame: column j
  /// is joint j's [linear; angular] velocity of the tip point (as KDL's).
  void jacobian(const std::vector<double>& q, Eigen::Isometry3d& tip,
                Eigen::Matrix<double, 6, Eigen::Dynamic>& J) const;
  /// One local inverse-kinematics solve: damped least squares (Levenberg-Marquardt) on
  /// the forward kinematics and Jacobian, from @p seed toward the tip pose @p target
  /// (root frame). The orientation error counts @p rot_weight m per rad (0: position
  /// only). @p q holds where it stopped; @return true when it converged (the caller
  /// checks limits and tolerances). @p iterations, when given, counts the steps.
  bool localIk(const std::vector<double>& seed, const Eigen::Isometry3d& target, double rot_weight,
               std::vector<double>& q, int max_iterations = 100, int* iterations = nullptr) const;

private:
  /// The tip pose and, when @p J is given, the Jacobian, in one walk of the chain.
  void kinematics(const double* q, Eigen::Isometry3d& tip, Eigen::Matrix<double, 6, Eigen::Dynamic>* J) const;

  KDL::Chain chain_;
  std::vector<Segment> segments_;
  std::vector<std::string> joint_names_;
  std::vector<JointLimits> limits_;
  std::string root_, tip_;
};

/// A robot: the URDF's KDL tree.
class RobotModel
{
public:
  /// @throws ModelError when the URDF does not parse or has no tree.
  explicit RobotModel(const std::string& urdf_xml);

  const std::string& name() const { return name_; }
  const std::string& rootLink() const { return root_link_; }
  const std::string& urdf() const { return urdf_; }
  /// The parsed URDF (links with their collision geometry).
  const urdf::ModelInterface& urdfModel() const { return *model_; }
  const KDL::Tree& tree() const { return tree_; }
  bool hasLink(const std::string& link) const;
  bool hasJoint(const std::string& joint) const;

  /// The arm from @p root to @p tip. @throws ModelError on an unknown link or no chain.
  ArmModel arm(const std::string& root, const std::string& tip) const;
  /// Pose of @p link in the root link's frame, movable joints at @p joints (others 0).
  Eigen::Isometry3d linkPose(const std::string& link, const std::map<std::string, double>& joints) const;

private:
  std::string urdf_, name_, root_link_;
  KDL::Tree tree_;
  urdf::ModelInterfaceSharedPtr model_;
  std::map<std::string, JointLimits> limits_;
};
}  // namespace ssg
