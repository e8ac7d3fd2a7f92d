// The FCL collision world. Not thread-safe: one world per planning thread.
#include <fcl/fcl.h>
#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <unordered_set>

#include "ssg_core/collision_world.h"

namespace ssg
{
namespace
{
using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Eigen::Isometry3d toEigen(const urdf::Pose& p)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

Geometry makeGeometry(const Shape& s)
{
  const auto& d = s.dimensions;
  switch (s.type)
  {
    case Shape::BOX: return std::make_shared<fcl::Boxd>(d[0], d[1], d[2]);
    case Shape::CYLINDER: return std::make_shared<fcl::Cylinderd>(d[0], d[1]);
    case Shape::SPHERE: return std::make_shared<fcl::Sphered>(d[0]);
  }
  return nullptr;
}

struct LinkShape
{
  Geometry geom;
  Eigen::Isometry3d offset;  // shape in its link frame
};

/// A link's collision elements, with a cylinder between two spheres of its radius at
/// its ends merged into one capsule (our models' capsules).
std::vector<LinkShape> linkShapes(const urdf::Link& link, double pad = 0.0)
{
  struct Raw
  {
    const urdf::Geometry* g;
    Eigen::Isometry3d origin;
    bool used = false;
  };
  std::vector<Raw> raw;
  for (const auto& c : link.collision_array)
    if (c && c->geometry)
      raw.push_back({c->geometry.get(), toEigen(c->origin)});
  if (raw.empty() && link.collision && link.collision->geometry)
    raw.push_back({link.collision->geometry.get(), toEigen(link.collision->origin)});

  std::vector<LinkShape> out;
  for (auto& cyl : raw)
  {
    if (cyl.used || cyl.g->type != urdf::Geometry::CYLINDER)
      continue;
    const auto* c = static_cast<const urdf::Cylinder*>(cyl.g);
    const Eigen::Vector3d ends[2] = {cyl.origin * Eigen::Vector3d(0, 0, -c->length / 2),
                                     cyl.origin * Eigen::Vector3d(0, 0, c->length / 2)};
    Raw* caps[2] = {nullptr, nullptr};
    for (int e = 0; e < 2; ++e)
      for (auto& sp : raw)
        if (!sp.used && sp.g->type == urdf::Geometry::SPHERE &&
            std::abs(static_cast<const urdf::Sphere*>(sp.g)->radius - c->radius) < 1e-9 &&
            (sp.origin.translation() - ends[e]).norm() < 1e-6 && &sp != caps[0])
        {
          caps[e] = &sp;
          break;
        }
    if (caps[0] && caps[1])
    {
      cyl.used = caps[0]->used = caps[1]->used = true;
      out.push_back({std::make_shared<fcl::Capsuled>(c->radius + pad, c->length), cyl.origin});
    }
  }
  for (auto& r : raw)
  {
    if (r.used)
      continue;
    switch (r.g->type)
    {
      case urdf::Geometry::BOX:
      {
        const auto* b = static_cast<const urdf::Box*>(r.g);
        out.push_back({std::make_shared<fcl::Boxd>(b->dim.x + 2 * pad, b->dim.y + 2 * pad, b->dim.z + 2 * pad), r.origin});
        break;
      }
      case urdf::Geometry::CYLINDER:
      {
        const auto* c = static_cast<const urdf::Cylinder*>(r.g);
        out.push_back({std::make_shared<fcl::Cylinderd>(c->radius + pad, c->length + 2 * pad), r.origin});
        break;
      }
      case urdf::Geometry::SPHERE:
        out.push_back({std::make_shared<fcl::Sphered>(static_cast<const urdf::Sphere*>(r.g)->radius + pad), r.origin});
        break;
      default:
        break;  // meshes are not used by our models
    }
  }
  return out;
}
}  // namespace

struct CollisionWorld::Impl
{
  struct Element
  {
    int owner = -1;
    Geometry geom;
    double capsule_radius = -1.0;  // a capsule or a sphere (half-length 0): tested exactly here
    double half_length = 0.0;
    Eigen::Vector3d box_half = Eigen::Vector3d::Constant(-1.0);  // a box: half sizes
    std::unique_ptr<fcl::CollisionObjectd> obj;
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
    int anchor = -1;  // arm chain segment that carries it; -1: the arm root
    Eigen::Isometry3d anchor_to_link = Eigen::Isometry3d::Identity();

    void place(const Eigen::Isometry3d& link_pose)
    {
      obj->setTransform(link_pose * offset);
      obj->computeAABB();
    }
  };
  using ElementPtr = std::unique_ptr<Element>;

  struct Arm
  {
    std::string id;
    int robot = 0;
    std::shared_ptr<const ArmModel> model;
    Eigen::Isometry3d root_in_base = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // root in the world
    std::vector<double> q;
    bool posed_at_q = false;                                  // elements placed at q
    std::vector<ElementPtr> elements;
    std::vector<int> gripper_owners;
    ElementPtr held;
    fcl::AABBd aabb;  // of all its elements (and the held object) where they are placed
    std::string held_id;
    Shape held_shape;
    Eigen::Isometry3d held_in_tool = Eigen::Isometry3d::Identity();
    std::vector<std::pair<int, int>> self_pairs;              // element indices to test
    int tip_segment = -1;
  };

  struct Robot
  {
    std::string name;
    std::shared_ptr<const RobotModel> model;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::map<std::string, double> joints;
    std::vector<ElementPtr> body;
    fcl::AABBd body_aabb;
    std::vector<Eigen::Isometry3d> body_link_in_base;
    std::vector<int> arms;
  };

  Options options;
  std::vector<Robot> robots;
  std::vector<Arm> arms;
  std::map<std::string, ElementPtr> obstacles, objects;
  std::map<std::string, Shape> object_shapes;
  std::shared_ptr<const octomap::OcTree> octree_src;
  ElementPtr octree;
  std::map<std::string, int> owner_ids;
  std::vector<std::string> owner_names;
  std::unordered_set<std::uint64_t> acm;
  std::vector<std::uint8_t> acm_flat;  // acm as an owner x owner matrix, for the hot path
  std::size_t acm_n = 0;
  void allowPair(int a, int b, bool on)
  {
    if (on)
      acm.insert(key(a, b));
    else
      acm.erase(key(a, b));
    const std::size_t n = owner_names.size();
    if (n != acm_n)
    {
      acm_flat.assign(n * n, 0);
      acm_n = n;
      for (const auto k : acm)
      {
        const auto x = static_cast<std::size_t>(k >> 32), y = static_cast<std::size_t>(k & 0xffffffffu);
        acm_flat[x * n + y] = acm_flat[y * n + x] = 1;
      }
    }
    else
      acm_flat[static_cast<std::size_t>(a) * n + b] = acm_flat[static_cast<std::size_t>(b) * n + a] = on;
  }
  mutable std::size_t checks = 0;
  mutable std::vector<Eigen::Isometry3d> frames;  // scratch: segment frames

  int ownerId(const std::string& name)
  {
    auto [it, fresh] = owner_ids.emplace(name, static_cast<int>(owner_names.size()));
    if (fresh)
      owner_names.push_back(name);
    return it->second;
  }
  static std::uint64_t key(int a, int b)
  {
    if (a > b)
      std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
  bool isAllowed(int a, int b) const
  {
    if (a == b)
      return true;
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (ua < acm_n && ub < acm_n)
      return acm_flat[ua * acm_n + ub] != 0;
    return acm.count(key(a, b)) > 0;
  }

  ElementPtr makeElement(int owner, Geometry geom, const Eigen::Isometry3d& offset)
  {
    auto e = std::make_unique<Element>();
    if (const auto* c = dynamic_cast<const fcl::Capsuled*>(geom.get()))
    {
      e->capsule_radius = c->radius;
      e->half_length = 0.5 * c->lz;
    }
    else if (const auto* s = dynamic_cast<const fcl::Sphered*>(geom.get()))
      e->capsule_radius = s->radius;
    else if (const auto* b = dynamic_cast<const fcl::Boxd*>(geom.get()))
      e->box_half = 0.5 * b->side;
    e->owner = owner;
    e->geom = std::move(geom);
    e->offset = offset;
    e->obj = std::make_unique<fcl::CollisionObjectd>(e->geom);
    return e;
  }

  /// Places arm @p a's elements at @p q (and records whether that is its own q).
  void pose(Arm& a, const std::vector<double>& q) const
  {
    const KDL::Chain& chain = a.model->chain();
    frames.resize(chain.getNrOfSegments());
    KDL::Frame f = KDL::Frame::Identity();
    std::size_t j = 0;
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
    {
      const KDL::Segment& seg = chain.getSegment(s);
      f = f * seg.pose(seg.getJoint().getType() != KDL::Joint::None ? q[j++] : 0.0);
      frames[s] = a.base * toEigen(f);
    }
    for (auto& e : a.elements)
      e->place((e->anchor < 0 ? a.base : frames[e->anchor]) * e->anchor_to_link);
    if (a.held)
      a.held->place(frames[a.tip_segment] * a.held_in_tool);
    a.aabb = a.elements.empty() ? fcl::AABBd() : a.elements.front()->obj->getAABB();
    for (const auto& e : a.elements)
      a.aabb += e->obj->getAABB();
    if (a.held)
      a.aabb += a.held->obj->getAABB();
    a.posed_at_q = (&q == &a.q);
  }

  /// Every arm but @p except placed at its own configuration.
  void poseOthers(int except) const
  {
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (static_cast<int>(i) != except && !arms[i].posed_at_q)
        pose(const_cast<Arm&>(arms[i]), arms[i].q);
  }

  /// Distance between the axis segments of two capsules (or spheres).
  static double segmentDistance(const Element& x, const Element& y)
  {
    const auto& tx = x.obj->getTransform();
    const auto& ty = y.obj->getTransform();
    const Eigen::Vector3d p1 = tx.translation(), d1 = tx.linear().col(2) * x.half_length;
    const Eigen::Vector3d p2 = ty.translation(), d2 = ty.linear().col(2) * y.half_length;
    // Closest points of segments p1 + s d1 and p2 + t d2, s, t in [-1, 1].
    const Eigen::Vector3d r = p1 - p2;
    const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
    double s = 0.0, t = 0.0;
    if (a <= 1e-12 && e <= 1e-12)
      return r.norm();
    if (a <= 1e-12)
      t = std::clamp(f / e, -1.0, 1.0);
    else
    {
      const double c = d1.dot(r);
      if (e <= 1e-12)
        s = std::clamp(-c / a, -1.0, 1.0);
      else
      {
        const double b = d1.dot(d2), den = a * e - b * b;
        s = den > 1e-12 ? std::clamp((b * f - c * e) / den, -1.0, 1.0) : 0.0;
        t = (b * s + f) / e;
        if (t < -1.0)
        {
          t = -1.0;
          s = std::clamp((-b - c) / a, -1.0, 1.0);
        }
        else if (t > 1.0)
        {
          t = 1.0;
          s = std::clamp((b - c) / a, -1.0, 1.0);
        }
      }
    }
    return (r + s * d1 - t * d2).norm();
  }

  /// Distance from a capsule's (or sphere's) axis segment to a box. The distance from a
  /// point moving along a line to a convex set is convex in the line parameter, so a
  /// golden-section search finds its least value.
  static double segmentBoxDistance(const Element& cap, const Element& box)
  {
    const auto& tc = cap.obj->getTransform();
    const auto& tb = box.obj->getTransform();
    const Eigen::Matrix3d rt = tb.linear().transpose();
    const Eigen::Vector3d c = rt * (tc.translation() - tb.translation());
    const Eigen::Vector3d d = rt * (tc.linear().col(2) * cap.half_length);
    const Eigen::Vector3d& h = box.box_half;
    auto dist = [&](double s) {
      const Eigen::Vector3d p = c + s * d;
      return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
    };
    if (cap.half_length <= 0.0)
      return dist(0.0);
    double lo = -1.0, hi = 1.0;
    constexpr double G = 0.6180339887498949;
    double a = hi - G * (hi - lo), b = lo + G * (hi - lo), fa = dist(a), fb = dist(b);
    for (int k = 0; k < 40 && hi - lo > 1e-9; ++k)
    {
      if (fa < fb)
      {
        hi = b;
        b = a;
        fb = fa;
        a = hi - G * (hi - lo);
        fa = dist(a);
      }
      else
      {
        lo = a;
        a = b;
        fa = fb;
        b = lo + G * (hi - lo);
        fb = dist(b);
      }
    }
    return std::min({fa, fb, dist(-1.0), dist(1.0)});
  }

  bool collide(const Element& x, const Element& y, std::vector<std::pair<std::string, std::string>>* out) const
  {
    if (!x.obj->getAABB().overlap(y.obj->getAABB()) || isAllowed(x.owner, y.owner))
      return false;
    ++checks;
    if (x.capsule_radius >= 0.0 && y.capsule_radius >= 0.0)
    {
      if (segmentDistance(x, y) >= x.capsule_radius + y.capsule_radius)
        return false;
    }
    else if (x.capsule_radius >= 0.0 && y.box_half.x() >= 0.0)
    {
      if (segmentBoxDistance(x, y) >= x.capsule_radius)
        return false;
    }
    else if (y.capsule_radius >= 0.0 && x.box_half.x() >= 0.0)
    {
      if (segmentBoxDistance(y, x) >= y.capsule_radius)
        return false;
    }
    else
    {
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(x.obj.get(), y.obj.get(), req, res) == 0)
        return false;
    }
    if (out)
      out->emplace_back(owner_names[x.owner], owner_names[y.owner]);
    return true;
  }

  double distance(const Element& x, const Element& y, double best) const
  {
    if (isAllowed(x.owner, y.owner))
      return best;
    if (x.obj->getAABB().distance(y.obj->getAABB()) >= best)
      return best;
    ++checks;
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(x.obj.get(), y.obj.get(), req, res);
    return std::min(best, std::max(0.0, res.min_distance));
  }

  /// Calls @p visit(element) for everything but arm @p a's own elements whose group's
  /// bounding box meets @p probe (a robot's body, an arm, each obstacle and object).
  template <class F>
  bool forEachOther(int a, const fcl::AABBd& probe, F&& visit) const
  {
    for (const auto& [id, e] : obstacles)
      if (visit(*e))
        return true;
    for (const auto& [id, e] : objects)
      if (visit(*e))
        return true;
    if (octree && visit(*octree))
      return true;
    for (const auto& r : robots)
      if (probe.overlap(r.body_aabb))
        for (const auto& e : r.body)
          if (visit(*e))
            return true;
    for (std::size_t i = 0; i < arms.size(); ++i)
    {
      if (static_cast<int>(i) == a || !probe.overlap(arms[i].aabb))
        continue;
      for (const auto& e : arms[i].elements)
        if (visit(*e))
          return true;
      if (arms[i].held && visit(*arms[i].held))
        return true;
    }
    return false;
  }
  /// An unbounded box, for visiting everything.
  static fcl::AABBd everywhere()
  {
    const double big = 1e9;
    return fcl::AABBd(fcl::Vector3d(-big, -big, -big), fcl::Vector3d(big, big, big));
  }

  /// Arm @p a (already posed) against the rest and itself.
  bool check(int a, std::vector<std::pair<std::string, std::string>>* out) const
  {
    const Arm& arm = arms[a];
    bool hit = false;
    auto own = [&](const Element& x) {
      return forEachOther(a, x.obj->getAABB(), [&](const Element& y) {
        hit |= collide(x, y, out);
        return hit && !out;
      });
    };
    for (const auto& e : arm.elements)
      if (own(*e))
        return true;
    if (arm.held && own(*arm.held))
      return true;
    for (const auto& [i, j] : arm.self_pairs)
      if (collide(*arm.elements[i], *arm.elements[j], out))
      {
        hit = true;
        if (!out)
          return true;
      }
    if (arm.held)
      for (const auto& e : arm.elements)
        if (collide(*arm.held, *e, out))
        {
          hit = true;
          if (!out)
            return true;
        }
    return hit;
  }
};

CollisionWorld::CollisionWorld() : CollisionWorld(Options{}) {}

CollisionWorld::CollisionWorld(Options options) : impl_(std::make_unique<Impl>())
{
  impl_->options = options;
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::addRobot(const std::string& name, std::shared_ptr<const RobotModel> model,
                             const Eigen::Isometry3d& base_pose, const std::map<std::string, double>& joints,
                             const std::vector<std::pair<std::string, std::shared_ptr<const ArmModel>>>& arm_models)
{
  Impl& w = *impl_;
  const int r = static_cast<int>(w.robots.size());
  w.robots.emplace_back();
  Impl::Robot& robot = w.robots.back();
  robot.name = name;
  robot.model = model;
  robot.base = base_pose;
  robot.joints = joints;
  const urdf::ModelInterface& urdf = model->urdfModel();

  // Which arm (and chain segment) carries each link: walk up the tree to a chain link.
  std::vector<std::map<std::string, int>> segment_of(arm_models.size());
  for (std::size_t k = 0; k < arm_models.size(); ++k)
  {
    const KDL::Chain& c = arm_models[k].second->chain();
    for (unsigned s = 0; s < c.getNrOfSegments(); ++s)
      segment_of[k][c.getSegment(s).getName()] = static_cast<int>(s);
  }
  const int first_arm = static_cast<int>(w.arms.size());
  for (std::size_t k = 0; k < arm_models.size(); ++k)
  {
    Impl::Arm a;
    a.id = arm_models[k].first;
    a.robot = r;
    a.model = arm_models[k].second;
    a.root_in_base = model->linkPose(a.model->root(), joints);
    a.base = base_pose * a.root_in_base;
    a.q.assign(a.model->dof(), 0.0);
    a.tip_segment = static_cast<int>(a.model->chain().getNrOfSegments()) - 1;
    w.arms.push_back(std::move(a));
    robot.arms.push_back(first_arm + static_cast<int>(k));
  }

  for (const auto& [lname, link] : urdf.links_)
  {
    const auto shapes = linkShapes(*link, w.options.link_padding);
    if (shapes.empty())
      continue;
    const int owner = w.ownerId(name + "/" + lname);
    // Find the carrying arm: the first ancestor (or the link itself) on an arm chain.
    int arm_k = -1, anchor = -1;
    std::string carrier = lname;
    for (auto l = link; l && arm_k < 0; l = l->getParent())
      for (std::size_t k = 0; k < arm_models.size(); ++k)
        if (auto it = segment_of[k].find(l->name); it != segment_of[k].end())
        {
          arm_k = static_cast<int>(k);
          anchor = it->second;
          carrier = l->name;
          break;
        }
    if (arm_k < 0)
    {
      const Eigen::Isometry3d in_base = model->linkPose(lname, joints);
      for (const auto& s : shapes)
      {
        auto e = w.makeElement(owner, s.geom, s.offset);
        e->place(base_pose * in_base);
        robot.body_aabb = robot.body.empty() ? e->obj->getAABB() : robot.body_aabb + e->obj->getAABB();
        robot.body.push_back(std::move(e));
        robot.body_link_in_base.push_back(in_base);
      }
      continue;
    }
    Impl::Arm& a = w.arms[first_arm + arm_k];
    const Eigen::Isometry3d carrier_to_link =
        model->linkPose(carrier, joints).inverse() * model->linkPose(lname, joints);
    for (const auto& s : shapes)
    {
      auto e = w.makeElement(owner, s.geom, s.offset);
      e->anchor = anchor;
      e->anchor_to_link = carrier_to_link;
      a.elements.push_back(std::move(e));
    }
    // Links beyond the last joint are the gripper.
    const KDL::Chain& c = a.model->chain();
    int last_joint = -1;
    for (unsigned s = 0; s < c.getNrOfSegments(); ++s)
      if (c.getSegment(s).getJoint().getType() != KDL::Joint::None)
        last_joint = static_cast<int>(s);
    if (anchor > last_joint || (anchor == last_joint && carrier != lname))
      if (std::find(a.gripper_owners.begin(), a.gripper_owners.end(), owner) == a.gripper_owners.end())
        a.gripper_owners.push_back(owner);
  }

  // An arm without gripper links holds objects with its last link.
  for (int ai : robot.arms)
  {
    Impl::Arm& a = w.arms[ai];
    if (!a.gripper_owners.empty())
      continue;
    int last_joint = -1;
    const KDL::Chain& c = a.model->chain();
    for (unsigned s = 0; s < c.getNrOfSegments(); ++s)
      if (c.getSegment(s).getJoint().getType() != KDL::Joint::None)
        last_joint = static_cast<int>(s);
    for (const auto& e : a.elements)
      if (e->anchor == last_joint &&
          std::find(a.gripper_owners.begin(), a.gripper_owners.end(), e->owner) == a.gripper_owners.end())
        a.gripper_owners.push_back(e->owner);
  }

  // Adjacent links (through links without geometry) may touch.
  auto has_geometry = [&](const urdf::LinkConstSharedPtr& l) { return !linkShapes(*l).empty(); };
  for (const auto& [lname, link] : urdf.links_)
  {
    if (!has_geometry(link))
      continue;
    for (auto p = link->getParent(); p; p = p->getParent())
      if (has_geometry(p))
      {
        w.allowPair(w.ownerId(name + "/" + lname), w.ownerId(name + "/" + p->name), true);
        break;
      }
  }

  // Pairs of this robot's elements that collide in nearly every configuration may touch.
  std::vector<const Impl::Element*> all;
  for (const auto& e : robot.body)
    all.push_back(e.get());
  for (int ai : robot.arms)
    for (const auto& e : w.arms[ai].elements)
      all.push_back(e.get());
  std::map<std::uint64_t, int> hits;
  std::mt19937_64 rng(w.options.seed);
  for (int n = 0; n < w.options.acm_samples; ++n)
  {
    for (int ai : robot.arms)
    {
      Impl::Arm& a = w.arms[ai];
      std::vector<double> q;
      for (const auto& l : a.model->limits())
        q.push_back(std::uniform_real_distribution<double>(l.continuous ? -M_PI : l.lower,
                                                           l.continuous ? M_PI : l.upper)(rng));
      w.pose(a, q);
    }
    std::set<std::uint64_t> seen;
    for (std::size_t x = 0; x < all.size(); ++x)
      for (std::size_t y = x + 1; y < all.size(); ++y)
      {
        if (all[x]->owner == all[y]->owner || w.isAllowed(all[x]->owner, all[y]->owner))
          continue;
        const auto k = Impl::key(all[x]->owner, all[y]->owner);
        if (seen.count(k) || !all[x]->obj->getAABB().overlap(all[y]->obj->getAABB()))
          continue;
        fcl::CollisionRequestd req;
        fcl::CollisionResultd res;
        if (fcl::collide(all[x]->obj.get(), all[y]->obj.get(), req, res))
        {
          seen.insert(k);
          ++hits[k];
        }
      }
  }
  for (const auto& [k, count] : hits)
    if (count >= w.options.always_fraction * w.options.acm_samples)
      w.allowPair(static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu), true);

  // The self-collision pairs left to test, per arm; and pose every arm at q = 0.
  // Elements with no movable joint between them keep their relative pose: such a pair
  // is in contact always (allowed above) or never, so it is not tested.
  for (int ai : robot.arms)
  {
    Impl::Arm& a = w.arms[ai];
    // Rigid group of each chain segment: it changes at every movable joint.
    const KDL::Chain& c = a.model->chain();
    std::vector<int> rigid(c.getNrOfSegments());
    int group = 0;
    for (unsigned seg = 0; seg < c.getNrOfSegments(); ++seg)
    {
      group += c.getSegment(seg).getJoint().getType() != KDL::Joint::None;
      rigid[seg] = group;
    }
    auto rigidOf = [&](const Impl::Element& e) { return e.anchor < 0 ? 0 : rigid[e.anchor]; };
    for (std::size_t x = 0; x < a.elements.size(); ++x)
      for (std::size_t y = x + 1; y < a.elements.size(); ++y)
        if (rigidOf(*a.elements[x]) != rigidOf(*a.elements[y]) &&
            !w.isAllowed(a.elements[x]->owner, a.elements[y]->owner))
          a.self_pairs.emplace_back(static_cast<int>(x), static_cast<int>(y));
    w.pose(a, a.q);
  }
  return r;
}

int CollisionWorld::arm(const std::string& id) const
{
  for (std::size_t i = 0; i < impl_->arms.size(); ++i)
    if (impl_->arms[i].id == id)
      return static_cast<int>(i);
  return -1;
}

std::size_t CollisionWorld::armCount() const
{
  return impl_->arms.size();
}

const ArmModel& CollisionWorld::armModel(int a) const
{
  return *impl_->arms.at(a).model;
}

const Eigen::Isometry3d& CollisionWorld::armBase(int a) const
{
  return impl_->arms.at(a).base;
}

void CollisionWorld::setBasePose(int r, const Eigen::Isometry3d& base_pose)
{
  Impl::Robot& robot = impl_->robots.at(r);
  robot.base = base_pose;
  for (std::size_t i = 0; i < robot.body.size(); ++i)
  {
    robot.body[i]->place(base_pose * robot.body_link_in_base[i]);
    robot.body_aabb = i == 0 ? robot.body[i]->obj->getAABB() : robot.body_aabb + robot.body[i]->obj->getAABB();
  }
  for (int ai : robot.arms)
  {
    Impl::Arm& a = impl_->arms[ai];
    a.base = base_pose * a.root_in_base;
    a.posed_at_q = false;
  }
}

void CollisionWorld::setConfiguration(int a, const std::vector<double>& q)
{
  Impl::Arm& arm = impl_->arms.at(a);
  if (q.size() != arm.q.size())
    throw std::invalid_argument("CollisionWorld::setConfiguration: arm " + arm.id + " takes " +
                                std::to_string(arm.q.size()) + " values, got " + std::to_string(q.size()));
  arm.q = q;
  arm.posed_at_q = false;
}

const std::vector<double>& CollisionWorld::configuration(int a) const
{
  return impl_->arms.at(a).q;
}

Eigen::Isometry3d CollisionWorld::toolPose(int a, const std::vector<double>& q) const
{
  const Impl::Arm& arm = impl_->arms.at(a);
  return arm.base * arm.model->forward(q);
}

void CollisionWorld::addObstacle(const Obstacle& o)
{
  auto e = impl_->makeElement(impl_->ownerId("obstacle/" + o.id), makeGeometry(o.shape), Eigen::Isometry3d::Identity());
  e->place(o.pose);
  impl_->obstacles[o.id] = std::move(e);
}

bool CollisionWorld::removeObstacle(const std::string& id)
{
  return impl_->obstacles.erase(id) > 0;
}

void CollisionWorld::clearObstacles()
{
  impl_->obstacles.clear();
}

void CollisionWorld::addObject(const Obstacle& o)
{
  auto e = impl_->makeElement(impl_->ownerId("object/" + o.id), makeGeometry(o.shape), Eigen::Isometry3d::Identity());
  e->place(o.pose);
  impl_->objects[o.id] = std::move(e);
  impl_->object_shapes[o.id] = o.shape;
}

bool CollisionWorld::removeObject(const std::string& id)
{
  impl_->object_shapes.erase(id);
  return impl_->objects.erase(id) > 0;
}

void CollisionWorld::setOctree(std::shared_ptr<const octomap::OcTree> tree)
{
  impl_->octree_src = tree;
  if (!tree)
  {
    impl_->octree.reset();
    return;
  }
  auto e = impl_->makeElement(impl_->ownerId("octree"), std::make_shared<fcl::OcTreed>(tree),
                              Eigen::Isometry3d::Identity());
  e->place(Eigen::Isometry3d::Identity());
  impl_->octree = std::move(e);
}

void CollisionWorld::attach(int a, const std::string& id, const Shape& shape, const Eigen::Isometry3d& object_in_tool)
{
  Impl& w = *impl_;
  Impl::Arm& arm = w.arms.at(a);
  removeObject(id);
  const int owner = w.ownerId("object/" + id);
  arm.held = w.makeElement(owner, makeGeometry(shape), Eigen::Isometry3d::Identity());
  arm.held_id = id;
  arm.held_shape = shape;
  arm.held_in_tool = object_in_tool;
  for (int g : arm.gripper_owners)
    w.allowPair(owner, g, true);
  arm.posed_at_q = false;
}

Eigen::Isometry3d CollisionWorld::detach(int a, bool keep_as_object)
{
  Impl& w = *impl_;
  Impl::Arm& arm = w.arms.at(a);
  if (!arm.held)
    throw std::logic_error("CollisionWorld::detach: arm " + arm.id + " holds nothing");
  const Eigen::Isometry3d pose = toolPose(a, arm.q) * arm.held_in_tool;
  const int owner = arm.held->owner;
  for (int g : arm.gripper_owners)
    w.allowPair(owner, g, false);
  arm.held.reset();
  if (keep_as_object)
    addObject(Obstacle{arm.held_id, arm.held_shape, pose});
  arm.held_id.clear();
  return pose;
}

bool CollisionWorld::holding(int a) const
{
  return static_cast<bool>(impl_->arms.at(a).held);
}

void CollisionWorld::allow(const std::string& a, const std::string& b, bool allowed)
{
  const int x = impl_->ownerId(a), y = impl_->ownerId(b);
  impl_->allowPair(x, y, allowed);
}

bool CollisionWorld::allowed(const std::string& a, const std::string& b) const
{
  auto x = impl_->owner_ids.find(a), y = impl_->owner_ids.find(b);
  return x != impl_->owner_ids.end() && y != impl_->owner_ids.end() && impl_->isAllowed(x->second, y->second);
}

CollisionWorld::AllowedSnapshot CollisionWorld::allowedSnapshot() const
{
  return AllowedSnapshot{std::vector<std::uint64_t>(impl_->acm.begin(), impl_->acm.end())};
}

void CollisionWorld::restoreAllowed(const AllowedSnapshot& snapshot)
{
  Impl& w = *impl_;
  w.acm = std::unordered_set<std::uint64_t>(snapshot.pairs.begin(), snapshot.pairs.end());
  w.acm_n = 0;  // rebuilt by the next allowPair; until then lookups use the set
  w.acm_flat.clear();
  if (!snapshot.pairs.empty())
  {
    const auto k = snapshot.pairs.front();
    w.allowPair(static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu), true);
  }
}

std::vector<std::pair<std::string, std::string>> CollisionWorld::allowGrippers(int a, int b)
{
  std::vector<std::pair<std::string, std::string>> granted;
  for (const auto& ga : gripperOwners(a))
    for (const auto& gb : gripperOwners(b))
      if (!allowed(ga, gb))
      {
        allow(ga, gb);
        granted.emplace_back(ga, gb);
      }
  return granted;
}

void CollisionWorld::revokeAllowed(const std::vector<std::pair<std::string, std::string>>& pairs)
{
  for (const auto& [x, y] : pairs)
    allow(x, y, false);
}

std::vector<std::string> CollisionWorld::gripperOwners(int a) const
{
  std::vector<std::string> out;
  for (int g : impl_->arms.at(a).gripper_owners)
    out.push_back(impl_->owner_names[g]);
  return out;
}

bool CollisionWorld::inCollision(int a, const std::vector<double>& q) const
{
  Impl& w = *impl_;
  w.poseOthers(a);
  w.pose(w.arms.at(a), q);
  return w.check(a, nullptr);
}

bool CollisionWorld::inCollision() const
{
  for (std::size_t a = 0; a < impl_->arms.size(); ++a)
    if (inCollision(static_cast<int>(a), impl_->arms[a].q))
      return true;
  return false;
}

std::vector<std::pair<std::string, std::string>> CollisionWorld::contacts(int a, const std::vector<double>& q) const
{
  Impl& w = *impl_;
  w.poseOthers(a);
  w.pose(w.arms.at(a), q);
  std::vector<std::pair<std::string, std::string>> out;
  w.check(a, &out);
  return out;
}

double CollisionWorld::clearance(int a, const std::vector<double>& q) const
{
  Impl& w = *impl_;
  w.poseOthers(a);
  Impl::Arm& arm = w.arms.at(a);
  w.pose(arm, q);
  double best = std::numeric_limits<double>::infinity();
  auto own = [&](const Impl::Element& x) {
    w.forEachOther(a, Impl::everywhere(), [&](const Impl::Element& y) {
      best = w.distance(x, y, best);
      return best <= 0.0;
    });
  };
  for (const auto& e : arm.elements)
    own(*e);
  if (arm.held)
    own(*arm.held);
  for (const auto& [i, j] : arm.self_pairs)
    best = w.distance(*arm.elements[i], *arm.elements[j], best);
  return best;
}

std::vector<std::string> CollisionWorld::shapeContacts(const Shape& shape, const Eigen::Isometry3d& pose,
                                                       bool arms) const
{
  Impl& w = *impl_;
  w.poseOthers(-1);
  auto probe = w.makeElement(w.ownerId("probe"), makeGeometry(shape), Eigen::Isometry3d::Identity());
  probe->place(pose);
  std::vector<int> arm_owners;
  if (!arms)
    for (const auto& a : w.arms)
    {
      for (const auto& e : a.elements)
        arm_owners.push_back(e->owner);
      if (a.held)
        arm_owners.push_back(a.held->owner);
    }
  std::vector<std::pair<std::string, std::string>> hits;
  w.forEachOther(-1, probe->obj->getAABB(), [&](const Impl::Element& y) {
    if (std::find(arm_owners.begin(), arm_owners.end(), y.owner) == arm_owners.end())
      w.collide(*probe, y, &hits);
    return false;
  });
  std::vector<std::string> out;
  for (const auto& [x, y] : hits)
    out.push_back(y);
  return out;
}

double CollisionWorld::pointClearance(const Eigen::Vector3d& p) const
{
  Impl& w = *impl_;
  w.poseOthers(-1);
  auto probe = w.makeElement(w.ownerId("probe"), std::make_shared<fcl::Sphered>(1e-4), Eigen::Isometry3d::Identity());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  probe->place(t);
  double best = std::numeric_limits<double>::infinity();
  w.forEachOther(-1, Impl::everywhere(), [&](const Impl::Element& y) {
    best = w.distance(*probe, y, best);
    return best <= 0.0;
  });
  return best;
}

std::size_t CollisionWorld::checks() const
{
  return impl_->checks;
}
}  // namespace ssg
