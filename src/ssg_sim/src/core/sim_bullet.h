#pragma once
/// @file sim_bullet.h
/// SimWorld's Bullet state (private to ssg_sim_core): the dynamics world, each
/// robot's multibody with its merged links, joints and motors, the rigid bodies, and
/// the grippers.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ssg_sim/sim_world.h"

namespace ssg_sim
{
inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform toBt(const Eigen::Isometry3d& T);
Eigen::Isometry3d toEigen(const btTransform& T);

/// What a collision object is, for contacts and ray hits: its user index points here.
struct Tag
{
  enum Kind
  {
    LINK,
    BODY
  } kind = BODY;
  std::string name;   ///< "<robot>/<link>" of the body's first link, or the scene body's name
  int robot = -1;     ///< LINK: robot index
  int body = -1;      ///< LINK: body index in the robot (0: base)
  int arm_group = -1; ///< LINK: the world arm the body belongs to (-1: the robot's own body)
  bool object = false; ///< BODY: a scene object (movable), not a static body
  int held_by = -1;   ///< BODY: the world arm that holds it (its links do not collide with it), or -1
  /// LINK: part of a gripper without fingers (the planar arms' last link), the thesis's
  /// abstract end effector: it holds what it touches and, as the planners model it,
  /// passes into the objects it takes, and into another such gripper while one of them
  /// holds (both hold the object at their tool points at a handoff)
  bool rigid_gripper = false;
};

/// One rigid part of a robot: a URDF link with the links fixed to it.
struct RobotBody
{
  std::string link;                   ///< its first URDF link
  int parent = -1;                    ///< parent body (-1 for the base)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< centre of mass in the body frame
  double mass = 0.0;
  std::unique_ptr<btCompoundShape> shape;         ///< collision shapes about the centre of mass
  std::vector<std::unique_ptr<btCollisionShape>> parts;
  std::unique_ptr<btMultiBodyLinkCollider> collider;  ///< null when the body has no collision shape
  int joint = -1;                     ///< index into Impl::joints of its joint (-1: base)
};

struct RobotSim
{
  std::unique_ptr<btMultiBody> mb;
  std::vector<RobotBody> bodies;      ///< bodies[0] is the base; bodies[k] is Bullet link k - 1
  struct LinkRef
  {
    int body = 0;
    Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();
  };
  std::map<std::string, LinkRef> links;  ///< by URDF link name
  /// A drive under way (driveBase): from, to, and how far along [0, 1] at what rate per s.
  struct Drive
  {
    Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
    double s = 0.0, rate = 0.0;
  };
  std::optional<Drive> drive;
};

struct JointSim
{
  std::string name;                   ///< "<robot>/<joint>"
  int robot = 0, link = 0;            ///< Bullet link index in the robot's multibody
  ssg::JointLimits limits;
  double effort = 0.0;
  int mimic_of = -1;                  ///< joint this one follows (URDF mimic), or -1
  double multiplier = 1.0, offset = 0.0;
  std::vector<int> mimics;            ///< joints that follow this one
  std::unique_ptr<btMultiBodyJointMotor> motor;
  std::unique_ptr<btMultiBodyJointLimitConstraint> limit;
};

struct RigidSim
{
  bool movable = false;               ///< a scene object (its tag says so too, for the contact walk)
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
};

struct GripperSim
{
  GripperState state;
  int robot = 0;
  int tip_body = 0;                   ///< body of the arm's tip link
  std::vector<int> bodies;            ///< the tip body and every body below it (fingers)
  std::vector<int> fingers;           ///< joint indices of the moving, non-mimic fingers
  std::unique_ptr<btMultiBodyFixedConstraint> hold;
};

struct SimWorld::Impl
{
  btDefaultCollisionConfiguration config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> dynamics;
  std::unique_ptr<btOverlapFilterCallback> filter;

  std::vector<RobotSim> robots;
  std::vector<JointSim> joints;
  std::vector<std::string> joint_names;
  std::map<std::string, int> joint_index;
  std::vector<std::vector<int>> arm_joints;   ///< per world arm
  std::vector<GripperSim> grippers;           ///< per world arm
  std::map<std::string, RigidSim> rigid;      ///< static bodies and objects by name
  std::vector<std::string> object_names;      ///< the scene's objects, in its order
  std::vector<std::unique_ptr<Tag>> tags;

  double time = 0.0;
  long steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  /// World pose of body @p b of robot @p r (its frame, not its centre of mass).
  Eigen::Isometry3d bodyPose(int r, int b) const;
  /// Recomputes robot @p r's link transforms and colliders from its joint positions.
  void updateKinematics(int r);
  /// The tag of a collision object (null for one without).
  const Tag* tagOf(const btCollisionObject* o) const;
  /// A gripper without fingers holds or lets go: its links' pairs are filtered anew (two
  /// such grippers pass into each other while one holds, as at a planar handoff).
  void refreshRigidGripper(std::size_t arm);
  /// Keeps @p t; @return its index (a collision object's user index).
  int addTag(Tag t);
  /// Adds a scene body: an object (mass, friction, never asleep) or a static body.
  /// The name must be free.
  void addRigid(const ssg::BodySpec& body, bool object, const SimOptions& options);
  /// Calls @p f(a, b, distance, point on a) for each pair of tagged objects whose
  /// deepest contact point is within @p margin (distance < 0: penetration).
  template <class F>
  void forEachContact(double margin, F&& f) const
  {
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i)
    {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      const Tag* a = tagOf(m->getBody0());
      const Tag* b = tagOf(m->getBody1());
      if (!a || !b || m->getNumContacts() == 0)
        continue;
      int deepest = 0;
      for (int p = 1; p < m->getNumContacts(); ++p)
        if (m->getContactPoint(p).getDistance() < m->getContactPoint(deepest).getDistance())
          deepest = p;
      const btManifoldPoint& cp = m->getContactPoint(deepest);
      if (cp.getDistance() <= margin)
        f(*a, *b, static_cast<double>(cp.getDistance()), cp.getPositionWorldOnA());
    }
  }
};
}  // namespace ssg_sim
