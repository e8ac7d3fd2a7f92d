#include "ssg_core/robot_model.h"

#include <Eigen/Cholesky>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

namespace ssg
{
Eigen::Isometry3d toEigen(const KDL::Frame& f)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
  {
    t.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c)
      t.linear()(r, c) = f.M(r, c);
  }
  return t;
}

Eigen::Isometry3d toEigen(const urdf::Pose& p)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

std::vector<std::pair<Shape, Eigen::Isometry3d>> collisionShapes(const urdf::Link& link)
{
  std::vector<const urdf::Collision*> elements;
  for (const auto& c : link.collision_array)
    if (c && c->geometry)
      elements.push_back(c.get());
  if (elements.empty() && link.collision && link.collision->geometry)
    elements.push_back(link.collision.get());
  std::vector<std::pair<Shape, Eigen::Isometry3d>> out;
  for (const urdf::Collision* c : elements)
  {
    Shape s;
    switch (c->geometry->type)
    {
      case urdf::Geometry::BOX:
      {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.type = Shape::BOX;
        s.dimensions = {b.dim.x, b.dim.y, b.dim.z};
        break;
      }
      case urdf::Geometry::CYLINDER:
      {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.type = Shape::CYLINDER;
        s.dimensions = {cyl.radius, cyl.length};
        break;
      }
      case urdf::Geometry::SPHERE:
        s.type = Shape::SPHERE;
        s.dimensions = {static_cast<const urdf::Sphere&>(*c->geometry).radius};
        break;
      default:
        continue;  // meshes are not used by our models
    }
    out.emplace_back(std::move(s), toEigen(c->origin));
  }
  return out;
}

namespace
{
std::string shellQuote(const std::string& s)
{
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string expandXacro(const std::string& file, const std::map<std::string, std::string>& args)
{
  const char* env = std::getenv("SSG_XACRO");
  std::string cmd = shellQuote(env && *env ? env : "xacro") + " " + shellQuote(file);
  for (const auto& [k, v] : args)
    cmd += " " + shellQuote(k + ":=" + v);
  cmd += " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe)
    throw ModelError("cannot run xacro for " + file);
  std::string out;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
    out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (status != 0)
    throw ModelError("xacro failed on " + file + " (exit " + std::to_string(WEXITSTATUS(status)) + "): " + out +
                     (WEXITSTATUS(status) == 127 ? " (is the venv's bin on PATH, or SSG_XACRO set?)" : ""));
  return out;
}

ArmModel::ArmModel(KDL::Chain chain, std::vector<std::string> joint_names, std::vector<JointLimits> limits,
                   std::string root, std::string tip)
  : chain_(std::move(chain))
  , joint_names_(std::move(joint_names))
  , limits_(std::move(limits))
  , root_(std::move(root))
  , tip_(std::move(tip))
{
  // KDL's segment pose at q is its joint's pose at q, then its tip frame; a joint turns
  // (or slides) the tip about (along) its axis through its origin.
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s)
  {
    const KDL::Segment& ks = chain_.getSegment(s);
    const KDL::Joint& kj = ks.getJoint();
    Segment seg;
    seg.tip = toEigen(ks.getFrameToTip());
    seg.axis = Eigen::Vector3d(kj.JointAxis().x(), kj.JointAxis().y(), kj.JointAxis().z());
    seg.origin = Eigen::Vector3d(kj.JointOrigin().x(), kj.JointOrigin().y(), kj.JointOrigin().z());
    seg.tip_from_origin = seg.tip.translation() - seg.origin;
    switch (kj.getType())
    {
      case KDL::Joint::None: seg.type = Segment::FIXED; break;
      case KDL::Joint::RotAxis:
      case KDL::Joint::RotX:
      case KDL::Joint::RotY:
      case KDL::Joint::RotZ: seg.type = Segment::REVOLUTE; break;
      default: seg.type = Segment::PRISMATIC; break;
    }
    if (seg.type != Segment::FIXED && std::abs(seg.axis.norm() - 1.0) > 1e-9)
      seg.axis.normalize();
    segments_.push_back(seg);
  }
  if (segments_.size() != chain_.getNrOfSegments() || chain_.getNrOfJoints() != joint_names_.size())
    throw ModelError("arm " + root_ + "->" + tip_ + ": " + std::to_string(joint_names_.size()) + " joint names for " +
                     std::to_string(chain_.getNrOfJoints()) + " joints");
  // A joint with a scale or an offset (not made from a URDF) would move otherwise than
  // the walk assumes: compare with KDL's solver at a few configurations.
  KDL::ChainFkSolverPos_recursive fk(chain_);
  for (const double v : {0.0, 0.7, -1.3})
  {
    std::vector<double> q(dof());
    KDL::JntArray x(static_cast<unsigned>(dof()));
    for (std::size_t j = 0; j < q.size(); ++j)
      x(static_cast<unsigned>(j)) = q[j] = v * (0.5 + 0.1 * static_cast<double>(j));
    KDL::Frame f;
    fk.JntToCart(x, f);
    if (!toEigen(f).isApprox(forward(q), 1e-9))
      throw ModelError("arm " + root_ + "->" + tip_ + ": a joint has a scale or an offset, which is not supported");
  }
}

namespace
{
/// Frame @p f (a segment's parent frame) moved on through segment @p seg at joint value
/// @p q; @p z and @p point, when given, receive the joint's axis and (revolute) a point
/// on it, in f's frame of reference.
inline void advance(const ArmModel::Segment& seg, double q, Eigen::Isometry3d& f, Eigen::Vector3d* z = nullptr,
                    Eigen::Vector3d* point = nullptr)
{
  switch (seg.type)
  {
    case ArmModel::Segment::REVOLUTE:
    {
      if (z)
      {
        *z = f.linear() * seg.axis;
        *point = f * seg.origin;
      }
      // Rodrigues: the rotation by q about the unit axis k.
      double sn, cs;
      sincos(q, &sn, &cs);
      const Eigen::Vector3d& k = seg.axis;
      const double v = 1.0 - cs;
      Eigen::Matrix3d r;
      r << cs + k.x() * k.x() * v, k.x() * k.y() * v - k.z() * sn, k.x() * k.z() * v + k.y() * sn,
          k.y() * k.x() * v + k.z() * sn, cs + k.y() * k.y() * v, k.y() * k.z() * v - k.x() * sn,
          k.z() * k.x() * v - k.y() * sn, k.z() * k.y() * v + k.x() * sn, cs + k.z() * k.z() * v;
      f.translation() += f.linear() * (seg.origin + r * seg.tip_from_origin);
      f.linear() = f.linear() * (r * seg.tip.linear());
      break;
    }
    case ArmModel::Segment::PRISMATIC:
      if (z)
        *z = f.linear() * seg.axis;
      f.translation() += f.linear() * (seg.axis * q + seg.tip.translation());
      f.linear() = f.linear() * seg.tip.linear();
      break;
    case ArmModel::Segment::FIXED: f = f * seg.tip; break;
  }
}
}  // namespace

void ArmModel::segmentFrames(const double* q, const Eigen::Isometry3d& root,
                             std::vector<Eigen::Isometry3d>& frames) const
{
  frames.resize(segments_.size());
  Eigen::Isometry3d f = root;
  std::size_t j = 0;
  for (std::size_t s = 0; s < segments_.size(); ++s)
  {
    const Segment& seg = segments_[s];
    advance(seg, seg.type == Segment::FIXED ? 0.0 : q[j++], f);
    frames[s] = f;
  }
}

void ArmModel::kinematics(const double* q, Eigen::Isometry3d& tip, Eigen::Matrix<double, 6, Eigen::Dynamic>* J) const
{
  // With a Jacobian: each joint's column holds its axis point and axis on the way out,
  // its [linear; angular] velocity once the tip is known.
  if (J)
    J->resize(6, static_cast<Eigen::Index>(dof()));
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  Eigen::Index c = 0;
  for (const Segment& seg : segments_)
  {
    if (seg.type == Segment::FIXED || !J)
    {
      advance(seg, seg.type == Segment::FIXED ? 0.0 : q[c++], f);
      continue;
    }
    Eigen::Vector3d z, point;
    advance(seg, q[c], f, &z, &point);
    if (seg.type == Segment::REVOLUTE)
      J->col(c) << point, z;
    else
      J->col(c) << z, Eigen::Vector3d::Zero();
    ++c;
  }
  tip = f;
  if (!J)
    return;
  c = 0;
  for (const Segment& seg : segments_)
  {
    if (seg.type == Segment::FIXED)
      continue;
    if (seg.type == Segment::REVOLUTE)
      J->col(c).head<3>() = J->col(c).tail<3>().cross(f.translation() - J->col(c).head<3>());
    ++c;
  }
}

Eigen::Isometry3d ArmModel::forward(const std::vector<double>& q) const
{
  if (q.size() != dof())
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(dof()) + " joint values, got " +
                     std::to_string(q.size()));
  Eigen::Isometry3d tip;
  kinematics(q.data(), tip, nullptr);
  return tip;
}

std::vector<Eigen::Isometry3d> ArmModel::jointFrames(const std::vector<double>& q) const
{
  if (q.size() != dof())
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(dof()) + " joint values, got " +
                     std::to_string(q.size()));
  std::vector<Eigen::Isometry3d> out;
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  std::size_t j = 0;
  for (const Segment& seg : segments_)
  {
    if (seg.type != Segment::FIXED)
      out.push_back(f * Eigen::Translation3d(seg.origin));  // the joint's frame, before it moves
    advance(seg, seg.type == Segment::FIXED ? 0.0 : q[j++], f);
  }
  out.push_back(f);
  return out;
}

std::vector<Eigen::Vector3d> ArmModel::jointAxes(const std::vector<double>& q) const
{
  std::vector<Eigen::Vector3d> out;
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  std::size_t j = 0;
  for (const Segment& seg : segments_)
  {
    if (seg.type != Segment::FIXED)
      out.push_back(f.linear() * seg.axis);  // unit: the constructor normalised it
    advance(seg, seg.type == Segment::FIXED ? 0.0 : q[j++], f);
  }
  return out;
}

bool ArmModel::withinLimits(const std::vector<double>& q, double tol) const
{
  if (q.size() != dof())
    return false;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!limits_[i].continuous && (q[i] < limits_[i].lower - tol || q[i] > limits_[i].upper + tol))
      return false;
  return true;
}

std::vector<double> ArmModel::randomConfiguration(std::mt19937_64& rng) const
{
  std::vector<double> q;
  q.reserve(limits_.size());
  for (const auto& l : limits_)
    q.push_back(std::uniform_real_distribution<double>(l.continuous ? -M_PI : l.lower,
                                                       l.continuous ? M_PI : l.upper)(rng));
  return q;
}

RobotModel::RobotModel(const std::string& urdf_xml) : urdf_(urdf_xml)
{
  model_ = urdf::parseURDF(urdf_xml);
  const urdf::ModelInterfaceSharedPtr& model = model_;
  if (!model)
    throw ModelError("the URDF does not parse");
  if (!kdl_parser::treeFromUrdfModel(*model, tree_))
    throw ModelError("cannot build a KDL tree from the URDF of " + model->getName());
  name_ = model->getName();
  root_link_ = model->getRoot()->name;
  for (const auto& [jname, joint] : model->joints_)
  {
    JointLimits l;
    l.continuous = joint->type == urdf::Joint::CONTINUOUS;
    if (joint->limits)
    {
      l.lower = joint->limits->lower;
      l.upper = joint->limits->upper;
      l.velocity = joint->limits->velocity;
    }
    limits_[jname] = l;
  }
}

bool RobotModel::hasLink(const std::string& link) const
{
  return tree_.getSegments().count(link) > 0;
}

bool RobotModel::hasJoint(const std::string& joint) const
{
  return limits_.count(joint) > 0;
}

ArmModel RobotModel::arm(const std::string& root, const std::string& tip) const
{
  if (!hasLink(root))
    throw ModelError("robot " + name_ + " has no link '" + root + "'");
  if (!hasLink(tip))
    throw ModelError("robot " + name_ + " has no link '" + tip + "'");
  KDL::Chain chain;
  if (!tree_.getChain(root, tip, chain) || chain.getNrOfJoints() == 0)
    throw ModelError("robot " + name_ + " has no chain of movable joints from '" + root + "' to '" + tip + "'");
  std::vector<std::string> names;
  std::vector<JointLimits> limits;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
  {
    const KDL::Joint& j = chain.getSegment(s).getJoint();
    if (j.getType() == KDL::Joint::None)
      continue;
    names.push_back(j.getName());
    limits.push_back(limits_.at(j.getName()));
  }
  return ArmModel(chain, names, limits, root, tip);
}

Eigen::Isometry3d RobotModel::linkPose(const std::string& link, const std::map<std::string, double>& joints) const
{
  if (link == root_link_)
    return Eigen::Isometry3d::Identity();
  if (!hasLink(link))
    throw ModelError("robot " + name_ + " has no link '" + link + "'");
  KDL::Chain chain;
  tree_.getChain(root_link_, link, chain);
  KDL::Frame f = KDL::Frame::Identity();
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
  {
    const KDL::Segment& seg = chain.getSegment(s);
    double q = 0.0;
    if (seg.getJoint().getType() != KDL::Joint::None)
    {
      auto it = joints.find(seg.getJoint().getName());
      if (it != joints.end())
        q = it->second;
    }
    f = f * seg.pose(q);
  }
  return toEigen(f);
}
void ArmModel::jacobian(const std::vector<double>& q, Eigen::Isometry3d& tip,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>& J) const
{
  if (q.size() != dof())
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(dof()) + " joint values");
  kinematics(q.data(), tip, &J);
}

bool ArmModel::localIk(const std::vector<double>& seed, const Eigen::Isometry3d& target, double rot_weight,
                       std::vector<double>& q, int max_iterations, int* iterations) const
{
  const std::size_t n = dof();
  if (seed.size() != n)
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(n) + " joint values for IK");
  using Jac = Eigen::Matrix<double, 6, Eigen::Dynamic>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  const Eigen::Matrix3d& t = target.linear();
  const KDL::Rotation to(t(0, 0), t(0, 1), t(0, 2), t(1, 0), t(1, 1), t(1, 2), t(2, 0), t(2, 1), t(2, 2));
  // Weighted error: position [m] and rotation vector [rad] x rot_weight, root frame;
  // and the Jacobian, rows weighted alike (both from one walk of the chain).
  const auto error = [&](const std::vector<double>& at, Vec6& e, Jac& J) {
    Eigen::Isometry3d f;
    kinematics(at.data(), f, &J);
    e.head<3>() = target.translation() - f.translation();
    // The turn from f to the target as KDL::diff gives it (its axis, when the turn is a
    // half turn, is KDL's pick of the two).
    const KDL::Rotation from(f.linear()(0, 0), f.linear()(0, 1), f.linear()(0, 2), f.linear()(1, 0), f.linear()(1, 1),
                             f.linear()(1, 2), f.linear()(2, 0), f.linear()(2, 1), f.linear()(2, 2));
    const KDL::Vector turn = KDL::diff(from, to);
    e.tail<3>() = rot_weight * Eigen::Vector3d(turn.x(), turn.y(), turn.z());
    J.bottomRows<3>() *= rot_weight;
    return e.squaredNorm();
  };
  std::vector<double> x(seed), trial(n);
  Vec6 e, e_trial;
  Jac J(6, static_cast<Eigen::Index>(n)), J_trial(6, static_cast<Eigen::Index>(n));
  double err = error(x, e, J), lambda = 1e-2;
  bool converged = false;
  int it = 0;
  std::array<double, 3> last{};  // the error at the last three iterations
  for (; it < max_iterations; ++it)
  {
    if (err < 1e-14)
    {
      converged = true;
      break;
    }
    // Near a solution the error falls by orders of magnitude every few steps; one that
    // has fallen by less than a tenth in three is crawling along a local minimum.
    if (it >= 6 && err > 0.9 * last[it % 3])
      break;
    last[it % 3] = err;
    // Damped step dq = J^T (J J^T + lambda I)^-1 e; a step that does not lower the
    // error raises the damping and is taken again.
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
    bool better = false;
    while (!better && lambda < 1e8)
    {
      const Eigen::Matrix<double, 6, 6> A = JJt + lambda * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      for (std::size_t j = 0; j < n; ++j)
        trial[j] = x[j] + dq[static_cast<Eigen::Index>(j)];
      const double err_trial = error(trial, e_trial, J_trial);
      if (err_trial < err)
      {
        better = true;
        x.swap(trial);
        e = e_trial;
        J.swap(J_trial);
        err = err_trial;
        lambda = std::max(1e-9, 0.3 * lambda);
      }
      else
        lambda *= 10.0;
    }
    if (!better)
      break;  // a local minimum
  }
  if (iterations)
    *iterations = it;
  q = std::move(x);
  return converged;
}
}  // namespace ssg
