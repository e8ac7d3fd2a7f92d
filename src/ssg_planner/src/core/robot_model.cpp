#include "ssg_core/robot_model.h"

#include <Eigen/Cholesky>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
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
}

Eigen::Isometry3d ArmModel::forward(const std::vector<double>& q) const
{
  return jointFrames(q).back();
}

std::vector<Eigen::Isometry3d> ArmModel::jointFrames(const std::vector<double>& q) const
{
  if (q.size() != dof())
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(dof()) + " joint values, got " +
                     std::to_string(q.size()));
  std::vector<Eigen::Isometry3d> out;
  KDL::Frame f = KDL::Frame::Identity();
  std::size_t j = 0;
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s)
  {
    const KDL::Segment& seg = chain_.getSegment(s);
    const bool movable = seg.getJoint().getType() != KDL::Joint::None;
    if (movable)
      out.push_back(toEigen(f * seg.getJoint().pose(0.0)));
    f = f * seg.pose(movable ? q[j++] : 0.0);
  }
  out.push_back(toEigen(f));
  return out;
}

std::vector<Eigen::Vector3d> ArmModel::jointAxes(const std::vector<double>& q) const
{
  std::vector<Eigen::Vector3d> out;
  KDL::Frame f = KDL::Frame::Identity();
  std::size_t j = 0;
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s)
  {
    const KDL::Segment& seg = chain_.getSegment(s);
    const bool movable = seg.getJoint().getType() != KDL::Joint::None;
    if (movable)
    {
      const KDL::Vector a = f.M * seg.getJoint().JointAxis();
      out.emplace_back(Eigen::Vector3d(a.x(), a.y(), a.z()).normalized());
    }
    f = f * seg.pose(movable ? q[j++] : 0.0);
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
  const unsigned n = static_cast<unsigned>(dof());
  if (q.size() != n)
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(n) + " joint values");
  KDL::JntArray x(n);
  for (unsigned j = 0; j < n; ++j)
    x(j) = q[j];
  KDL::Frame f;
  KDL::ChainFkSolverPos_recursive(chain_).JntToCart(x, f);
  tip = toEigen(f);
  KDL::Jacobian jac(n);
  KDL::ChainJntToJacSolver(chain_).JntToJac(x, jac);
  J = jac.data;
}

bool ArmModel::localIk(const std::vector<double>& seed, const Eigen::Isometry3d& target, double rot_weight,
                       std::vector<double>& q, int max_iterations, int* iterations) const
{
  const unsigned n = static_cast<unsigned>(dof());
  if (seed.size() != n)
    throw ModelError("arm " + root_ + "->" + tip_ + ": expected " + std::to_string(n) + " joint values for IK");
  KDL::ChainFkSolverPos_recursive fk(chain_);
  KDL::ChainJntToJacSolver jac_solver(chain_);
  KDL::Frame goal;
  for (int r = 0; r < 3; ++r)
  {
    goal.p[r] = target.translation()[r];
    for (int c = 0; c < 3; ++c)
      goal.M(r, c) = target.linear()(r, c);
  }
  KDL::JntArray x(n), trial(n);
  for (unsigned j = 0; j < n; ++j)
    x(j) = seed[j];
  // Weighted error: position [m] and rotation vector [rad] x rot_weight, base frame.
  auto error = [&](const KDL::JntArray& at, Eigen::Matrix<double, 6, 1>& e) {
    KDL::Frame f;
    fk.JntToCart(at, f);
    const KDL::Twist d = KDL::diff(f, goal);
    for (int i = 0; i < 3; ++i)
    {
      e[i] = d.vel[i];
      e[3 + i] = rot_weight * d.rot[i];
    }
    return e.squaredNorm();
  };
  Eigen::Matrix<double, 6, 1> e, e_trial;
  double err = error(x, e), lambda = 1e-2;
  KDL::Jacobian jac(n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  bool converged = false;
  int it = 0;
  for (; it < max_iterations; ++it)
  {
    if (err < 1e-14)
    {
      converged = true;
      break;
    }
    jac_solver.JntToJac(x, jac);
    J = jac.data;
    J.bottomRows<3>() *= rot_weight;
    // Damped step dq = J^T (J J^T + lambda I)^-1 e; a step that does not lower the
    // error raises the damping and is taken again.
    bool better = false;
    while (!better && lambda < 1e8)
    {
      const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      for (unsigned j = 0; j < n; ++j)
        trial(j) = x(j) + dq[j];
      const double err_trial = error(trial, e_trial);
      if (err_trial < err)
      {
        better = true;
        x = trial;
        e = e_trial;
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
  q.resize(n);
  for (unsigned j = 0; j < n; ++j)
    q[j] = x(j);
  return converged;
}
}  // namespace ssg
