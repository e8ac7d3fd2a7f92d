#include "sim_bullet.h"

#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <urdf_model/model.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssg_sim
{
btTransform toBt(const Eigen::Isometry3d& T)
{
  const Eigen::Quaterniond q(T.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), toBt(Eigen::Vector3d(T.translation())));
}

Eigen::Isometry3d toEigen(const btTransform& T)
{
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = toEigen(T.getOrigin());
  return out;
}

namespace
{
/// A Bullet shape for a scene or URDF primitive.
std::unique_ptr<btCollisionShape> makeShape(const ssg::Shape& s)
{
  std::unique_ptr<btCollisionShape> out;
  switch (s.type)
  {
    case ssg::Shape::BOX:
      out = std::make_unique<btBoxShape>(btVector3(s.dimensions[0] / 2, s.dimensions[1] / 2, s.dimensions[2] / 2));
      break;
    case ssg::Shape::CYLINDER:
      out = std::make_unique<btCylinderShapeZ>(btVector3(s.dimensions[0], s.dimensions[0], s.dimensions[1] / 2));
      break;
    case ssg::Shape::SPHERE:
      out = std::make_unique<btSphereShape>(s.dimensions[0]);
      break;
  }
  // Bullet keeps a box's and a cylinder's margin inside their sizes; a small one keeps
  // small parts (fingers, 2 cm capsules) from rounding off.
  if (s.type != ssg::Shape::SPHERE)
    out->setMargin(std::min(0.002, 0.25 * *std::min_element(s.dimensions.begin(), s.dimensions.end())));
  return out;
}

/// Mass properties gathered for one body: point masses with their own inertia, in
/// the body frame.
struct MassParts
{
  std::vector<double> m;
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Matrix3d> I;
};

/// Collects what a robot is made of: its URDF links merged into bodies across fixed
/// joints, in depth-first order.
struct RobotBuilder
{
  const urdf::ModelInterface& model;
  RobotSim& robot;
  std::vector<MassParts> mass;
  std::vector<std::vector<std::pair<ssg::Shape, Eigen::Isometry3d>>> shapes;
  /// per body but the base: the joint into it and its origin in the parent body frame
  std::vector<urdf::JointConstSharedPtr> joint;
  std::vector<Eigen::Isometry3d> joint_origin;

  int newBody(const std::string& link, int parent)
  {
    RobotBody b;
    b.link = link;
    b.parent = parent;
    robot.bodies.push_back(std::move(b));
    mass.emplace_back();
    shapes.emplace_back();
    joint.emplace_back();
    joint_origin.push_back(Eigen::Isometry3d::Identity());
    return static_cast<int>(robot.bodies.size()) - 1;
  }

  void visit(const urdf::LinkConstSharedPtr& link, int body, const Eigen::Isometry3d& in_body)
  {
    robot.links[link->name] = {body, in_body};
    if (link->inertial && link->inertial->mass > 0.0)
    {
      const auto& in = *link->inertial;
      const Eigen::Isometry3d T = in_body * ssg::toEigen(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      mass[body].m.push_back(in.mass);
      mass[body].p.push_back(T.translation());
      mass[body].I.push_back(T.linear() * I * T.linear().transpose());
    }
    for (auto& [shape, origin] : ssg::collisionShapes(*link))
      shapes[body].emplace_back(std::move(shape), in_body * origin);
    for (const auto& j : link->child_joints)
    {
      const auto child = model.getLink(j->child_link_name);
      const Eigen::Isometry3d origin = in_body * ssg::toEigen(j->parent_to_joint_origin_transform);
      switch (j->type)
      {
        case urdf::Joint::FIXED:
          visit(child, body, origin);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
        {
          const int nb = newBody(child->name, body);
          joint[nb] = j;
          joint_origin[nb] = origin;
          visit(child, nb, Eigen::Isometry3d::Identity());
          break;
        }
        default:
          throw SimError("model '" + model.getName() + "': joint '" + j->name +
                         "' is floating or planar, which the simulator does not build");
      }
    }
  }
};

struct PairFilter : btOverlapFilterCallback
{
  const SimWorld::Impl* impl = nullptr;
  bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override
  {
    if (!(a->m_collisionFilterGroup & b->m_collisionFilterMask) || !(b->m_collisionFilterGroup & a->m_collisionFilterMask))
      return false;
    const Tag* ta = impl->tagOf(static_cast<const btCollisionObject*>(a->m_clientObject));
    const Tag* tb = impl->tagOf(static_cast<const btCollisionObject*>(b->m_clientObject));
    if (!ta || !tb)
      return true;
    if (ta->kind == Tag::LINK && tb->kind == Tag::LINK && ta->rigid_gripper && tb->rigid_gripper &&
        ta->arm_group != tb->arm_group &&
        (impl->grippers.at(ta->arm_group).hold || impl->grippers.at(tb->arm_group).hold))
      return false;  // two grippers without fingers at a handoff (both hold the object at their tips)
    if (ta->kind == Tag::LINK && tb->kind == Tag::LINK && ta->robot == tb->robot)
      // within one robot, only two different arms collide (an arm's links overlap at
      // their joints, and the arms' mounts overlap the torso)
      return ta->arm_group >= 0 && tb->arm_group >= 0 && ta->arm_group != tb->arm_group;
    if ((ta->kind == Tag::LINK && ta->rigid_gripper && tb->object) ||
        (tb->kind == Tag::LINK && tb->rigid_gripper && ta->object))
      return false;
    if (ta->kind == Tag::LINK && tb->kind == Tag::BODY && tb->held_by >= 0)
      return ta->arm_group != tb->held_by;
    if (tb->kind == Tag::LINK && ta->kind == Tag::BODY && ta->held_by >= 0)
      return tb->arm_group != ta->held_by;
    return true;
  }
};

struct TouchCallback : btCollisionWorld::ContactResultCallback
{
  double nearest = std::numeric_limits<double>::infinity();
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int, const btCollisionObjectWrapper*,
                           int, int) override
  {
    nearest = std::min(nearest, static_cast<double>(cp.getDistance()));
    return 0;
  }
};
}  // namespace

Eigen::Isometry3d SimWorld::Impl::bodyPose(int r, int b) const
{
  const RobotSim& rs = robots[r];
  const btTransform T = b == 0 ? rs.mb->getBaseWorldTransform() : rs.mb->getLink(b - 1).m_cachedWorldTransform;
  return toEigen(T) * Eigen::Translation3d(-rs.bodies[b].com);
}

void SimWorld::Impl::updateKinematics(int r)
{
  robots[r].mb->forwardKinematics(scratch_q, scratch_m);
  robots[r].mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

const Tag* SimWorld::Impl::tagOf(const btCollisionObject* o) const
{
  const int i = o ? o->getUserIndex() : -1;
  return i >= 0 && i < static_cast<int>(tags.size()) ? tags[i].get() : nullptr;
}

int SimWorld::Impl::addTag(Tag t)
{
  tags.push_back(std::make_unique<Tag>(std::move(t)));
  return static_cast<int>(tags.size()) - 1;
}

void SimWorld::Impl::addRigid(const ssg::BodySpec& spec, bool object, const SimOptions& options)
{
  RigidSim& rb = rigid[spec.name];
  rb.movable = object;
  rb.shape = makeShape(spec.shape);
  const double m = !object ? 0.0 : spec.mass > 0.0 ? spec.mass : 0.1;
  btVector3 inertia(0, 0, 0);
  if (object)
    rb.shape->calculateLocalInertia(m, inertia);
  rb.motion = std::make_unique<btDefaultMotionState>(toBt(spec.pose));
  btRigidBody::btRigidBodyConstructionInfo info(m, rb.motion.get(), rb.shape.get(), inertia);
  info.m_friction = options.friction;
  if (object)
  {
    info.m_rollingFriction = 0.001;
    info.m_spinningFriction = 0.001;
  }
  rb.body = std::make_unique<btRigidBody>(info);
  if (object)
    rb.body->setActivationState(DISABLE_DEACTIVATION);
  Tag t;
  t.name = spec.name;
  t.object = object;
  rb.body->setUserIndex(addTag(t));
  dynamics->addRigidBody(rb.body.get());
  if (object)
    object_names.push_back(spec.name);
}

SimWorld::SimWorld(const ssg::World& world, const SimOptions& options)
  : world_(world), options_(options), impl_(std::make_unique<Impl>())
{
  Impl& im = *impl_;
  im.dispatcher = std::make_unique<btCollisionDispatcher>(&im.config);
  im.broadphase = std::make_unique<btDbvtBroadphase>();
  im.solver = std::make_unique<btMultiBodyConstraintSolver>();
  im.dynamics = std::make_unique<btMultiBodyDynamicsWorld>(im.dispatcher.get(), im.broadphase.get(), im.solver.get(),
                                                           &im.config);
  im.dynamics->setGravity(btVector3(0, 0, -options_.gravity));
  auto filter = std::make_unique<PairFilter>();
  filter->impl = &im;
  im.dynamics->getPairCache()->setOverlapFilterCallback(filter.get());
  im.filter = std::move(filter);

  const ssg::Scene& scene = world.scene();

  // ---- robots ----------------------------------------------------------------------
  im.robots.reserve(scene.robots.size());
  // every robot has an arm (loadScene requires one), and the arms hold its model
  std::vector<std::shared_ptr<const ssg::RobotModel>> models(scene.robots.size());
  for (const auto& wa : world.arms())
    models[wa.robot] = wa.model;
  for (std::size_t r = 0; r < scene.robots.size(); ++r)
  {
    const ssg::RobotSpec& spec = scene.robots[r];
    const urdf::ModelInterface& model = models[r]->urdfModel();
    im.robots.emplace_back();
    RobotSim& rs = im.robots.back();
    RobotBuilder b{model, rs, {}, {}, {}, {}};
    b.newBody(model.getRoot()->name, -1);
    b.visit(model.getRoot(), 0, Eigen::Isometry3d::Identity());

    // mass properties: centre of mass and the diagonal of the inertia about it
    std::vector<Eigen::Vector3d> inertia(rs.bodies.size());
    for (std::size_t k = 0; k < rs.bodies.size(); ++k)
    {
      const MassParts& mp = b.mass[k];
      double m = 0.0;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < mp.m.size(); ++i)
      {
        m += mp.m[i];
        c += mp.m[i] * mp.p[i];
      }
      if (m > 0.0)
        c /= m;
      Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < mp.m.size(); ++i)
      {
        const Eigen::Vector3d d = mp.p[i] - c;
        I += mp.I[i] + mp.m[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
      if (k == 0)
        c.setZero();  // the base is fixed: its frame is its Bullet frame
      const double floor_mass = std::max(m, options_.min_link_mass);
      // a link lighter than the floor is scaled up with its inertia; a link with no
      // inertia gets that of a 5 cm sphere
      const double scale = m > 0.0 ? floor_mass / m : 0.0;
      for (int a = 0; a < 3; ++a)
        inertia[k][a] = std::max(scale * I(a, a), 0.4 * floor_mass * 0.025 * 0.025);
      rs.bodies[k].mass = floor_mass;
      rs.bodies[k].com = c;
    }

    const int n_links = static_cast<int>(rs.bodies.size()) - 1;
    rs.mb = std::make_unique<btMultiBody>(n_links, rs.bodies[0].mass, toBt(inertia[0]), true, false);
    rs.mb->setBaseWorldTransform(toBt(spec.base_pose));
    for (int k = 1; k <= n_links; ++k)
    {
      RobotBody& body = rs.bodies[k];
      const urdf::Joint& j = *b.joint[k];
      const Eigen::Isometry3d& origin = b.joint_origin[k];
      const Eigen::Quaterniond q(origin.linear());
      const btQuaternion rot_parent_to_this = btQuaternion(q.x(), q.y(), q.z(), q.w()).inverse();
      const Eigen::Vector3d pivot = origin.translation() - rs.bodies[body.parent].com;
      const Eigen::Vector3d axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
      if (j.type == urdf::Joint::PRISMATIC)
        rs.mb->setupPrismatic(k - 1, body.mass, toBt(inertia[k]), body.parent - 1, rot_parent_to_this, toBt(axis),
                              toBt(pivot), toBt(body.com), true);
      else
        rs.mb->setupRevolute(k - 1, body.mass, toBt(inertia[k]), body.parent - 1, rot_parent_to_this, toBt(axis),
                             toBt(pivot), toBt(body.com), true);
      JointSim js;
      js.name = spec.name + "/" + j.name;
      js.robot = static_cast<int>(r);
      js.link = k - 1;
      js.limits.continuous = j.type == urdf::Joint::CONTINUOUS || !j.limits;
      if (j.limits)
      {
        js.limits.lower = j.limits->lower;
        js.limits.upper = j.limits->upper;
        js.limits.velocity = j.limits->velocity;
      }
      js.effort = j.limits && j.limits->effort > 0.0 ? j.limits->effort : options_.default_effort;
      if (j.mimic)
      {
        // the joint it follows is found below, once every joint is known
        js.multiplier = j.mimic->multiplier;
        js.offset = j.mimic->offset;
      }
      body.joint = static_cast<int>(im.joints.size());
      im.joint_index[js.name] = body.joint;
      im.joint_names.push_back(js.name);
      im.joints.push_back(std::move(js));
    }
    // mimic joints: the joint each one follows
    for (int k = 1; k <= n_links; ++k)
    {
      const urdf::Joint& j = *b.joint[k];
      if (!j.mimic)
        continue;
      const auto it = im.joint_index.find(spec.name + "/" + j.mimic->joint_name);
      if (it != im.joint_index.end())
      {
        im.joints[rs.bodies[k].joint].mimic_of = it->second;
        im.joints[it->second].mimics.push_back(rs.bodies[k].joint);
      }
    }
    rs.mb->finalizeMultiDof();
    rs.mb->setHasSelfCollision(true);
    rs.mb->setLinearDamping(0.0);
    rs.mb->setAngularDamping(0.0);
    im.dynamics->addMultiBody(rs.mb.get());

    // colliders
    for (int k = 0; k <= n_links; ++k)
    {
      RobotBody& body = rs.bodies[k];
      if (b.shapes[k].empty())
        continue;
      body.shape = std::make_unique<btCompoundShape>();
      for (const auto& [shape, pose] : b.shapes[k])
      {
        body.parts.push_back(makeShape(shape));
        body.shape->addChildShape(toBt(Eigen::Translation3d(-body.com) * pose), body.parts.back().get());
      }
      body.collider = std::make_unique<btMultiBodyLinkCollider>(rs.mb.get(), k - 1);
      body.collider->setCollisionShape(body.shape.get());
      body.collider->setFriction(options_.friction);
      Tag t;
      t.kind = Tag::LINK;
      t.name = spec.name + "/" + body.link;
      t.robot = static_cast<int>(r);
      t.body = k;
      body.collider->setUserIndex(im.addTag(t));
      if (k == 0)
      {
        body.collider->setCollisionFlags(body.collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
        im.dynamics->addCollisionObject(body.collider.get(), btBroadphaseProxy::StaticFilter,
                                        btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
        rs.mb->setBaseCollider(body.collider.get());
      }
      else
      {
        im.dynamics->addCollisionObject(body.collider.get(), btBroadphaseProxy::DefaultFilter,
                                        btBroadphaseProxy::AllFilter);
        rs.mb->getLink(k - 1).m_collider = body.collider.get();
      }
    }

    // motors and limits
    for (int k = 1; k <= n_links; ++k)
    {
      JointSim& js = im.joints[rs.bodies[k].joint];
      js.motor = std::make_unique<btMultiBodyJointMotor>(rs.mb.get(), js.link, 0.0, js.effort * options_.step);
      js.motor->setPositionTarget(0.0, options_.position_gain);
      js.motor->setVelocityTarget(0.0, options_.velocity_gain);
      im.dynamics->addMultiBodyConstraint(js.motor.get());
      if (!js.limits.continuous)
      {
        js.limit = std::make_unique<btMultiBodyJointLimitConstraint>(rs.mb.get(), js.link, js.limits.lower,
                                                                     js.limits.upper);
        im.dynamics->addMultiBodyConstraint(js.limit.get());
      }
    }
  }

  // ---- arms and grippers --------------------------------------------------------------
  im.arm_joints.resize(world.arms().size());
  im.grippers.resize(world.arms().size());
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const ssg::WorldArm& wa = world.arms()[a];
    const ssg::RobotSpec& spec = scene.robots[wa.robot];
    RobotSim& rs = im.robots[wa.robot];
    for (const auto& n : wa.chain->jointNames())
      im.arm_joints[a].push_back(im.joint_index.at(spec.name + "/" + n));
    GripperSim& g = im.grippers[a];
    g.robot = static_cast<int>(wa.robot);
    g.tip_body = rs.links.at(spec.arms[wa.arm].tip).body;
    const int root_body = rs.links.at(spec.arms[wa.arm].root).body;
    for (int k = 0; k < static_cast<int>(rs.bodies.size()); ++k)
    {
      // the bodies below the arm's root body are the arm's; those below its tip body
      // (and the tip's) are the gripper's
      bool in_arm = false, in_gripper = false;
      for (int p = k; p >= 0; p = rs.bodies[p].parent)
      {
        if (p == g.tip_body)
          in_gripper = true;
        if (p == root_body)
        {
          in_arm = p != k;
          break;
        }
      }
      if (in_arm && rs.bodies[k].collider)
        im.tags[rs.bodies[k].collider->getUserIndex()]->arm_group = static_cast<int>(a);
      if (in_gripper)
      {
        g.bodies.push_back(k);
        if (k != g.tip_body && im.joints[rs.bodies[k].joint].mimic_of < 0)
        {
          g.fingers.push_back(rs.bodies[k].joint);
          g.state.finger_joints.push_back(im.joints[rs.bodies[k].joint].name);
        }
      }
    }
    if (g.fingers.empty())
      for (int k : g.bodies)
        if (rs.bodies[k].collider)
          im.tags[rs.bodies[k].collider->getUserIndex()]->rigid_gripper = true;
  }

  // ---- home configuration ----------------------------------------------------------------
  for (std::size_t j = 0; j < im.joints.size(); ++j)
  {
    const JointSim& js = im.joints[j];
    resetJoint(static_cast<int>(j), js.limits.continuous ? 0.0 : std::clamp(0.0, js.limits.lower, js.limits.upper));
  }
  for (std::size_t r = 0; r < scene.robots.size(); ++r)
    for (const auto& [joint, value] : scene.robots[r].joints)
      resetJoint(im.joint_index.at(scene.robots[r].name + "/" + joint), value);
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const auto& home = scene.robots[world.arms()[a].robot].arms[world.arms()[a].arm].home;
    for (std::size_t i = 0; i < home.size() && i < im.arm_joints[a].size(); ++i)
      resetJoint(im.arm_joints[a][i], home[i]);
  }

  // ---- static bodies and objects ---------------------------------------------------------
  for (const auto& b : scene.bodies)
    addObstacle(b);
  for (const auto& o : scene.objects)
    im.addRigid(o, true, options_);
  for (std::size_t r = 0; r < im.robots.size(); ++r)
    im.updateKinematics(static_cast<int>(r));
}

SimWorld::~SimWorld()
{
  Impl& im = *impl_;
  for (auto& g : im.grippers)
    if (g.hold)
      im.dynamics->removeMultiBodyConstraint(g.hold.get());
  for (auto& j : im.joints)
  {
    if (j.motor)
      im.dynamics->removeMultiBodyConstraint(j.motor.get());
    if (j.limit)
      im.dynamics->removeMultiBodyConstraint(j.limit.get());
  }
  for (auto& [name, rb] : im.rigid)
    im.dynamics->removeRigidBody(rb.body.get());
  for (auto& rs : im.robots)
  {
    for (auto& b : rs.bodies)
      if (b.collider)
        im.dynamics->removeCollisionObject(b.collider.get());
    im.dynamics->removeMultiBody(rs.mb.get());
  }
}

void SimWorld::step(int n)
{
  Impl& im = *impl_;
  for (int i = 0; i < n; ++i)
  {
    // the arms' controllers hold them against gravity (as the real robots' do); the
    // objects they carry still weigh on them
    for (std::size_t r = 0; r < im.robots.size(); ++r)
    {
      RobotSim& rs = im.robots[r];
      for (int k = 0; k < rs.mb->getNumLinks(); ++k)
        rs.mb->addLinkForce(k, btVector3(0, 0, options_.gravity * rs.mb->getLinkMass(k)));
      if (rs.drive)
      {
        RobotSim::Drive& d = *rs.drive;
        d.s = std::min(1.0, d.s + d.rate * options_.step);
        Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
        x.translation() = (1.0 - d.s) * d.from.translation() + d.s * d.to.translation();
        x.linear() = Eigen::Quaterniond(d.from.linear()).slerp(d.s, Eigen::Quaterniond(d.to.linear())).toRotationMatrix();
        rs.mb->setBaseWorldTransform(toBt(x));
        if (d.s >= 1.0)
          rs.drive.reset();
      }
    }
    im.dynamics->stepSimulation(options_.step, 0, options_.step);
    im.time += options_.step;
    ++im.steps;
  }
  for (std::size_t r = 0; r < im.robots.size(); ++r)
    im.updateKinematics(static_cast<int>(r));
}

double SimWorld::time() const { return impl_->time; }
long SimWorld::steps() const { return impl_->steps; }

const std::vector<std::string>& SimWorld::jointNames() const { return impl_->joint_names; }

int SimWorld::jointIndex(const std::string& name) const
{
  const auto it = impl_->joint_index.find(name);
  return it == impl_->joint_index.end() ? -1 : it->second;
}

const ssg::JointLimits& SimWorld::jointLimits(int j) const { return impl_->joints.at(j).limits; }

std::vector<double> SimWorld::jointPositions() const
{
  std::vector<double> q;
  q.reserve(impl_->joints.size());
  for (const auto& j : impl_->joints)
    q.push_back(impl_->robots[j.robot].mb->getJointPos(j.link));
  return q;
}

std::vector<double> SimWorld::jointVelocities() const
{
  std::vector<double> v;
  v.reserve(impl_->joints.size());
  for (const auto& j : impl_->joints)
    v.push_back(impl_->robots[j.robot].mb->getJointVel(j.link));
  return v;
}

const std::vector<int>& SimWorld::armJoints(std::size_t arm) const { return impl_->arm_joints.at(arm); }

void SimWorld::setJointTarget(int j, double position, double velocity)
{
  JointSim& js = impl_->joints.at(j);
  js.motor->setPositionTarget(position, options_.position_gain);
  js.motor->setVelocityTarget(velocity, options_.velocity_gain);
  for (int m : js.mimics)
    setJointTarget(m, impl_->joints[m].multiplier * position + impl_->joints[m].offset,
                   impl_->joints[m].multiplier * velocity);
}

void SimWorld::resetJoint(int j, double position)
{
  JointSim& js = impl_->joints.at(j);
  btMultiBody& mb = *impl_->robots[js.robot].mb;
  mb.setJointPos(js.link, position);
  mb.setJointVel(js.link, 0.0);
  js.motor->setPositionTarget(position, options_.position_gain);
  js.motor->setVelocityTarget(0.0, options_.velocity_gain);
  for (int m : js.mimics)
    resetJoint(m, impl_->joints[m].multiplier * position + impl_->joints[m].offset);
  impl_->updateKinematics(js.robot);
}

Eigen::Isometry3d SimWorld::linkPose(const std::string& link) const
{
  const auto slash = link.find('/');
  const int r = slash == std::string::npos ? -1 : robotIndex(link.substr(0, slash));
  if (r >= 0)
  {
    const auto& links = impl_->robots[r].links;
    const auto it = links.find(link.substr(slash + 1));
    if (it != links.end())
      return impl_->bodyPose(r, it->second.body) * it->second.in_body;
  }
  throw SimError("no link '" + link + "' (links are \"<robot>/<URDF link>\")");
}

std::vector<std::pair<std::string, Eigen::Isometry3d>> SimWorld::linkPoses() const
{
  std::vector<std::pair<std::string, Eigen::Isometry3d>> out;
  for (std::size_t r = 0; r < impl_->robots.size(); ++r)
  {
    const RobotSim& rs = impl_->robots[r];
    std::vector<Eigen::Isometry3d> body(rs.bodies.size());
    for (std::size_t k = 0; k < rs.bodies.size(); ++k)
      body[k] = impl_->bodyPose(static_cast<int>(r), static_cast<int>(k));
    for (const auto& [name, ref] : rs.links)
      out.emplace_back(world_.scene().robots[r].name + "/" + name, body[ref.body] * ref.in_body);
  }
  return out;
}

std::vector<std::pair<std::string, Eigen::Isometry3d>> SimWorld::objectPoses() const
{
  std::vector<std::pair<std::string, Eigen::Isometry3d>> out;
  for (const auto& name : impl_->object_names)
    out.emplace_back(name, toEigen(impl_->rigid.at(name).body->getWorldTransform()));
  return out;
}

Eigen::Isometry3d SimWorld::bodyPose(const std::string& name) const
{
  const auto it = impl_->rigid.find(name);
  if (it == impl_->rigid.end())
    throw SimError("no object or static body '" + name + "'");
  return toEigen(it->second.body->getWorldTransform());
}

Eigen::Isometry3d SimWorld::basePose(std::size_t robot) const
{
  return impl_->bodyPose(static_cast<int>(robot), 0);
}

const GripperState& SimWorld::gripper(std::size_t arm) const { return impl_->grippers.at(arm).state; }

void SimWorld::setFingers(std::size_t arm, double closure)
{
  closure = std::clamp(closure, 0.0, 1.0);
  for (int j : impl_->grippers.at(arm).fingers)
  {
    const auto& l = impl_->joints[j].limits;
    setJointTarget(j, l.lower + closure * (l.upper - l.lower));
  }
}

std::string SimWorld::touchedObject(std::size_t arm) const
{
  const Impl& im = *impl_;
  const GripperSim& g = im.grippers.at(arm);
  const RobotSim& rs = im.robots[g.robot];
  std::string best;
  double nearest = options_.touch_distance;
  for (const auto& name : im.object_names)
  {
    btRigidBody* rb = im.rigid.at(name).body.get();
    for (int k : g.bodies)
    {
      if (!rs.bodies[k].collider)
        continue;
      TouchCallback cb;
      cb.m_closestDistanceThreshold = static_cast<btScalar>(options_.touch_distance);
      im.dynamics->contactPairTest(rs.bodies[k].collider.get(), rb, cb);
      if (cb.nearest <= nearest)
      {
        nearest = cb.nearest;
        best = name;
      }
    }
  }
  return best;
}

void SimWorld::attach(std::size_t arm, const std::string& object)
{
  Impl& im = *impl_;
  GripperSim& g = im.grippers.at(arm);
  const std::string& id = world_.arms()[arm].id;
  if (g.hold)
    throw SimError(id + " already holds '" + g.state.held + "'");
  const auto it = im.rigid.find(object);
  if (it == im.rigid.end() || !it->second.movable)
    throw SimError("no object '" + object + "'");
  // touching: this object, or one nearer than it
  const std::string touched = touchedObject(arm);
  if (touched != object)
    throw SimError(id + "'s gripper does not touch '" + object + "'" +
                   (touched.empty() ? std::string() : " (it touches '" + touched + "')"));
  btMultiBody* mb = im.robots[g.robot].mb.get();
  btRigidBody* rb = it->second.body.get();
  const int link = g.tip_body - 1;
  const btTransform link_com = link < 0 ? mb->getBaseWorldTransform() : mb->getLink(link).m_cachedWorldTransform;
  const btTransform rel = link_com.inverse() * rb->getWorldTransform();
  g.hold = std::make_unique<btMultiBodyFixedConstraint>(mb, link, rb, rel.getOrigin(), btVector3(0, 0, 0),
                                                        rel.getBasis(), btMatrix3x3::getIdentity());
  g.hold->setMaxAppliedImpulse(1e3);
  im.dynamics->addMultiBodyConstraint(g.hold.get());
  g.state.held = object;
  // the fingers stay where they closed on it (they no longer collide with it)
  const auto q = jointPositions();
  for (int j : g.fingers)
    setJointTarget(j, q[j]);
  im.tags[rb->getUserIndex()]->held_by = static_cast<int>(arm);
  im.dynamics->refreshBroadphaseProxy(rb);
  im.refreshRigidGripper(arm);
}

void SimWorld::release(std::size_t arm)
{
  Impl& im = *impl_;
  GripperSim& g = im.grippers.at(arm);
  if (!g.hold)
    return;
  im.dynamics->removeMultiBodyConstraint(g.hold.get());
  g.hold.reset();
  btRigidBody* rb = im.rigid.at(g.state.held).body.get();
  // another arm may hold it too (at a handoff): its links keep ignoring it
  Tag& tag = *im.tags[rb->getUserIndex()];
  tag.held_by = -1;
  for (std::size_t a = 0; a < im.grippers.size(); ++a)
    if (im.grippers[a].hold && im.grippers[a].state.held == g.state.held)
      tag.held_by = static_cast<int>(a);
  g.state.held.clear();
  im.dynamics->refreshBroadphaseProxy(rb);
  im.refreshRigidGripper(arm);
}

void SimWorld::Impl::refreshRigidGripper(std::size_t arm)
{
  const GripperSim& g = grippers.at(arm);
  if (!g.fingers.empty())
    return;
  for (int k : g.bodies)
    if (robots[g.robot].bodies[k].collider)
      dynamics->refreshBroadphaseProxy(robots[g.robot].bodies[k].collider.get());
}

namespace
{
Contact makeContact(const Tag& a, const Tag& b, double distance, const btVector3& point)
{
  Contact c;
  c.a = a.name;
  c.b = b.name;
  c.arm_a = a.kind == Tag::LINK ? a.arm_group : -1;
  c.arm_b = b.kind == Tag::LINK ? b.arm_group : -1;
  c.a_is_object = a.object;
  c.b_is_object = b.object;
  c.depth = std::max(0.0, -distance);
  c.point = toEigen(point);
  return c;
}
}  // namespace

std::vector<Contact> SimWorld::contacts(double margin) const
{
  std::vector<Contact> out;
  impl_->forEachContact(margin, [&](const Tag& a, const Tag& b, double distance, const btVector3& point) {
    out.push_back(makeContact(a, b, distance, point));
  });
  return out;
}

std::optional<Contact> SimWorld::collision(std::size_t arm, double depth) const
{
  const int me = static_cast<int>(arm);
  auto mine = [&](const Tag& t) { return t.kind == Tag::LINK && t.arm_group == me; };
  std::optional<Contact> out;
  impl_->forEachContact(-depth, [&](const Tag& a, const Tag& b, double distance, const btVector3& point) {
    if (out || distance >= -depth || mine(a) == mine(b) || (mine(a) ? b.object : a.object))
      return;
    out = makeContact(a, b, distance, point);
  });
  return out;
}

std::vector<Contact> SimWorld::armContacts(double depth) const
{
  std::vector<Contact> out;
  impl_->forEachContact(-depth, [&](const Tag& a, const Tag& b, double distance, const btVector3& point) {
    const bool arm_a = a.kind == Tag::LINK && a.arm_group >= 0, arm_b = b.kind == Tag::LINK && b.arm_group >= 0;
    if (distance >= -depth || !(arm_a || arm_b) || a.object || b.object)
      return;
    out.push_back(makeContact(a, b, distance, point));
  });
  return out;
}

void SimWorld::moveBase(std::size_t robot, const Eigen::Isometry3d& pose)
{
  Impl& im = *impl_;
  if (robot >= im.robots.size())
    throw SimError("no robot " + std::to_string(robot));
  im.robots[robot].mb->setBaseWorldTransform(toBt(pose));
  im.updateKinematics(static_cast<int>(robot));
}

void SimWorld::driveBase(std::size_t robot, const Eigen::Isometry3d& pose)
{
  Impl& im = *impl_;
  if (robot >= im.robots.size())
    throw SimError("no robot " + std::to_string(robot));
  if (!pose.matrix().allFinite())
    throw SimError("the base pose is not finite");
  RobotSim::Drive d;
  d.from = toEigen(im.robots[robot].mb->getBaseWorldTransform());
  d.to = pose;
  const double dist = (d.to.translation() - d.from.translation()).norm();
  const double turn = Eigen::AngleAxisd(d.from.linear().transpose() * d.to.linear()).angle();
  const double duration = std::max({dist / options_.base_speed, turn / options_.base_turn_rate, options_.step});
  d.rate = 1.0 / duration;
  im.robots[robot].drive = d;
}

bool SimWorld::baseDriving(std::size_t robot) const { return impl_->robots.at(robot).drive.has_value(); }

void SimWorld::moveObject(const std::string& object, const Eigen::Isometry3d& pose)
{
  Impl& im = *impl_;
  const auto it = im.rigid.find(object);
  if (it == im.rigid.end() || !it->second.movable)
    throw SimError("no object '" + object + "'");
  for (std::size_t a = 0; a < im.grippers.size(); ++a)
    if (im.grippers[a].state.held == object)
      release(a);
  btRigidBody& rb = *it->second.body;
  rb.setWorldTransform(toBt(pose));
  rb.getMotionState()->setWorldTransform(toBt(pose));
  rb.setLinearVelocity(btVector3(0, 0, 0));
  rb.setAngularVelocity(btVector3(0, 0, 0));
  rb.clearForces();
  im.dynamics->refreshBroadphaseProxy(&rb);
}

void SimWorld::addObstacle(const ssg::BodySpec& body)
{
  Impl& im = *impl_;
  if (im.rigid.count(body.name))
    throw SimError("a body named '" + body.name + "' exists");
  im.addRigid(body, false, options_);
}

void SimWorld::removeObstacle(const std::string& name)
{
  Impl& im = *impl_;
  const auto it = im.rigid.find(name);
  if (it == im.rigid.end() || it->second.movable)
    throw SimError("no static body '" + name + "'");
  im.dynamics->removeRigidBody(it->second.body.get());
  im.rigid.erase(it);
}

void SimWorld::apply(const ssg::DisturbanceSpec& d)
{
  switch (d.action)
  {
    case ssg::DisturbanceSpec::MOVE_BASE:
    {
      const int r = robotIndex(d.target);
      if (r < 0)
        throw SimError("no robot '" + d.target + "'");
      driveBase(static_cast<std::size_t>(r), d.pose);
      break;
    }
    case ssg::DisturbanceSpec::MOVE_OBJECT:
      moveObject(d.target, d.pose);
      break;
    case ssg::DisturbanceSpec::ADD_OBSTACLE:
      if (!d.body)
        throw SimError("add_obstacle without a body");
      addObstacle(*d.body);
      break;
    case ssg::DisturbanceSpec::REMOVE_OBSTACLE:
      removeObstacle(d.target);
      break;
  }
}

int SimWorld::robotIndex(const std::string& name) const
{
  const auto& robots = world_.scene().robots;
  for (std::size_t r = 0; r < robots.size(); ++r)
    if (robots[r].name == name)
      return static_cast<int>(r);
  return -1;
}

int SimWorld::armIndex(const std::string& id) const
{
  for (std::size_t a = 0; a < world_.arms().size(); ++a)
    if (world_.arms()[a].id == id)
      return static_cast<int>(a);
  return -1;
}
}  // namespace ssg_sim

namespace ssg_sim
{
namespace
{
// A primitive of the world's collision shapes, posed in the world.
struct Prim
{
  enum Type { BOX, CYLINDER_Z, SPHERE } type = BOX;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // shape frame in the world
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();   // box: half extents; cylinder: r, r, half length; sphere: r
  double bound = 0.0;                               // bounding sphere radius
};

void collectPrims(const btCollisionShape* s, const btTransform& T, std::vector<Prim>& out)
{
  if (const auto* c = dynamic_cast<const btCompoundShape*>(s))
  {
    for (int k = 0; k < c->getNumChildShapes(); ++k)
      collectPrims(c->getChildShape(k), T * c->getChildTransform(k), out);
    return;
  }
  Prim pr;
  const Eigen::Isometry3d X = toEigen(T);
  pr.R = X.linear();
  pr.p = X.translation();
  if (const auto* b = dynamic_cast<const btBoxShape*>(s))
  {
    pr.type = Prim::BOX;
    pr.half = toEigen(b->getHalfExtentsWithMargin());
  }
  else if (const auto* c = dynamic_cast<const btCylinderShapeZ*>(s))
  {
    pr.type = Prim::CYLINDER_Z;
    pr.half = toEigen(c->getHalfExtentsWithMargin());
  }
  else if (const auto* sp = dynamic_cast<const btSphereShape*>(s))
  {
    pr.type = Prim::SPHERE;
    pr.half = Eigen::Vector3d::Constant(sp->getRadius());
  }
  else
    return;  // (the simulator makes no other shapes)
  pr.bound = pr.type == Prim::SPHERE ? pr.half.x()
             : pr.type == Prim::BOX  ? pr.half.norm()
                                     : std::hypot(pr.half.x(), pr.half.z());
  out.push_back(pr);
}

// Where a ray (in the primitive's frame, from o along unit d) enters it, or +inf (also
// when it starts inside: a camera sees out of the body it sits in).
double entry(const Prim& pr, const Eigen::Vector3d& o, const Eigen::Vector3d& d)
{
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto slab = [&](int k, double lo, double hi, double& t0, double& t1) {
    if (std::abs(d[k]) < 1e-12)
      return o[k] >= lo && o[k] <= hi;
    double a = (lo - o[k]) / d[k], b = (hi - o[k]) / d[k];
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  double t0 = -inf, t1 = inf;
  switch (pr.type)
  {
    case Prim::BOX:
      for (int k = 0; k < 3; ++k)
        if (!slab(k, -pr.half[k], pr.half[k], t0, t1))
          return inf;
      break;
    case Prim::CYLINDER_Z:
    {
      if (!slab(2, -pr.half.z(), pr.half.z(), t0, t1))
        return inf;
      const double a = d.x() * d.x() + d.y() * d.y(), b = o.x() * d.x() + o.y() * d.y(),
                   c = o.x() * o.x() + o.y() * o.y() - pr.half.x() * pr.half.x();
      if (a < 1e-12)
      {
        if (c > 0.0)
          return inf;
      }
      else
      {
        const double disc = b * b - a * c;
        if (disc < 0.0)
          return inf;
        const double sq = std::sqrt(disc);
        t0 = std::max(t0, (-b - sq) / a);
        t1 = std::min(t1, (-b + sq) / a);
        if (t0 > t1)
          return inf;
      }
      break;
    }
    case Prim::SPHERE:
    {
      const double b = o.dot(d), c = o.squaredNorm() - pr.half.x() * pr.half.x();
      const double disc = b * b - c;
      if (disc < 0.0)
        return inf;
      t0 = -b - std::sqrt(disc);
      t1 = -b + std::sqrt(disc);
      break;
    }
  }
  return t0 > 0.0 ? t0 : inf;
}
}  // namespace

void SimWorld::castRays(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3f>& dirs, double range_min,
                        double range_max, std::vector<float>& hit) const
{
  // Every ray against every primitive of the world's collision shapes (boxes, Z
  // cylinders, spheres, the compounds' children) at their poses now, each primitive
  // culled by the angle its bounding sphere spans from the origin: the rays within it
  // are found in a cone test on their directions, without a per-ray traversal of
  // Bullet's tree. Agrees with btCollisionWorld::rayTest (firstHit) within 1.5 mm (a
  // test; Bullet's GJK ray cast is itself approximate to about 1 mm; these are exact).
  const Impl& im = *impl_;
  std::vector<Prim> prims;
  const auto& objects = im.dynamics->getCollisionObjectArray();
  for (int k = 0; k < objects.size(); ++k)
    collectPrims(objects[k]->getCollisionShape(), objects[k]->getWorldTransform(), prims);
  std::vector<double> best(dirs.size(), std::numeric_limits<double>::infinity());
  for (const Prim& pr : prims)
  {
    const Eigen::Vector3d to = pr.p - origin;
    const double dist = to.norm();
    if (dist - pr.bound > range_max)
      continue;
    const Eigen::Vector3d o = pr.R.transpose() * (origin - pr.p);
    // rays whose direction is within the cone round the bounding sphere (all of them
    // when the origin is inside it)
    const bool inside = dist <= pr.bound;
    const Eigen::Vector3f axis = inside ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f((to / dist).cast<float>());
    const float cos_half = inside ? -2.0f : static_cast<float>(std::sqrt(std::max(0.0, 1.0 - (pr.bound / dist) * (pr.bound / dist))));
    const Eigen::Matrix3d Rt = pr.R.transpose();
    for (std::size_t i = 0; i < dirs.size(); ++i)
    {
      if (dirs[i].dot(axis) < cos_half - 1e-6f)
        continue;
      const double t = entry(pr, o, Rt * dirs[i].cast<double>());
      if (t < best[i])
        best[i] = t;
    }
  }
  hit.assign(dirs.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < dirs.size(); ++i)
    if (best[i] >= range_min && best[i] <= range_max)
      hit[i] = static_cast<float>(best[i]);
}

double SimWorld::firstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range) const
{
  const btVector3 from = toBt(origin), to = toBt(origin + range * dir.normalized());
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  impl_->dynamics->updateAabbs();  // (the links' move with their joints between steps)
  impl_->dynamics->rayTest(from, to, cb);
  return cb.hasHit() ? cb.m_closestHitFraction * range : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace ssg_sim
