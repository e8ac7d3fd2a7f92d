// The FCL collision world. Not thread-safe: one world per planning thread.
#include <fcl/fcl.h>
#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <unordered_set>

#include "ssg_core/collision_world.h"
#include "ssg_core/robot_model.h"
#include "ssg_core/voxel_field.h"

namespace ssg
{
namespace
{
using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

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
/// its ends merged into one capsule (our models' capsules); every shape grown by @p pad.
std::vector<LinkShape> linkShapes(const urdf::Link& link, double pad = 0.0)
{
  struct Raw
  {
    Shape shape;
    Eigen::Isometry3d origin;
    bool used = false;
  };
  std::vector<Raw> raw;
  for (auto& [shape, origin] : collisionShapes(link))
    raw.push_back({std::move(shape), origin});

  std::vector<LinkShape> out;
  for (auto& cyl : raw)
  {
    if (cyl.used || cyl.shape.type != Shape::CYLINDER)
      continue;
    const double radius = cyl.shape.dimensions[0], length = cyl.shape.dimensions[1];
    const Eigen::Vector3d ends[2] = {cyl.origin * Eigen::Vector3d(0, 0, -length / 2),
                                     cyl.origin * Eigen::Vector3d(0, 0, length / 2)};
    Raw* caps[2] = {nullptr, nullptr};
    for (int e = 0; e < 2; ++e)
      for (auto& sp : raw)
        if (!sp.used && sp.shape.type == Shape::SPHERE && std::abs(sp.shape.dimensions[0] - radius) < 1e-9 &&
            (sp.origin.translation() - ends[e]).norm() < 1e-6 && &sp != caps[0])
        {
          caps[e] = &sp;
          break;
        }
    if (caps[0] && caps[1])
    {
      cyl.used = caps[0]->used = caps[1]->used = true;
      out.push_back({std::make_shared<fcl::Capsuled>(radius + pad, length), cyl.origin});
    }
  }
  for (auto& r : raw)
  {
    if (r.used)
      continue;
    const auto& d = r.shape.dimensions;
    switch (r.shape.type)
    {
      case Shape::BOX:
        out.push_back({std::make_shared<fcl::Boxd>(d[0] + 2 * pad, d[1] + 2 * pad, d[2] + 2 * pad), r.origin});
        break;
      case Shape::CYLINDER:
        out.push_back({std::make_shared<fcl::Cylinderd>(d[0] + pad, d[1] + 2 * pad), r.origin});
        break;
      case Shape::SPHERE:
        out.push_back({std::make_shared<fcl::Sphered>(d[0] + pad), r.origin});
        break;
    }
  }
  return out;
}

/// Distance between segments c1 + s u1 and c2 + t u2, s, t in [-1, 1].
double segmentDistance(const Eigen::Vector3d& c1, const Eigen::Vector3d& u1, const Eigen::Vector3d& c2,
                       const Eigen::Vector3d& u2)
{
  const Eigen::Vector3d r = c1 - c2;
  const double a = u1.dot(u1), e = u2.dot(u2), f = u2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-12 && e <= 1e-12)
    return r.norm();
  if (a <= 1e-12)
    t = std::clamp(f / e, -1.0, 1.0);
  else
  {
    const double c = u1.dot(r);
    if (e <= 1e-12)
      s = std::clamp(-c / a, -1.0, 1.0);
    else
    {
      const double b = u1.dot(u2), den = a * e - b * b;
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
  return (r + s * u1 - t * u2).norm();
}

/// Exact distance from the segment c + s u (s in [-1, 1], world frame) to the solid box
/// of half sizes @p h at @p box. The squared distance is a convex, piecewise quadratic
/// function of s whose pieces change where a coordinate crosses a face plane: each
/// piece's least value is found in closed form.
double segmentBoxDistance(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Isometry3d& box,
                          const Eigen::Vector3d& h)
{
  const Eigen::Matrix3d rt = box.linear().transpose();
  const Eigen::Vector3d p = rt * (c - box.translation()), d = rt * u;
  double cuts[8];
  int n = 0;
  cuts[n++] = -1.0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(d[i]) > 1e-15)
      for (double side : {-1.0, 1.0})
      {
        const double s = (side * h[i] - p[i]) / d[i];
        if (s > -1.0 && s < 1.0)
          cuts[n++] = s;
      }
  cuts[n++] = 1.0;
  for (int k = 1; k < n; ++k)  // insertion sort of at most 8 values
    for (int m = k; m > 0 && cuts[m - 1] > cuts[m]; --m)
      std::swap(cuts[m - 1], cuts[m]);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k + 1 < n; ++k)
  {
    const double a = cuts[k], b = cuts[k + 1];
    if (b - a < 1e-12 && n > 2)
      continue;
    const double m = 0.5 * (a + b);
    double qa = 0.0, qb = 0.0, qc = 0.0;  // qa s^2 + qb s + qc on this piece
    for (int i = 0; i < 3; ++i)
    {
      const double x = p[i] + m * d[i];
      double off;
      if (x > h[i])
        off = p[i] - h[i];
      else if (x < -h[i])
        off = p[i] + h[i];
      else
        continue;
      qa += d[i] * d[i];
      qb += 2.0 * off * d[i];
      qc += off * off;
    }
    const double s = qa > 1e-18 ? std::clamp(-qb / (2.0 * qa), a, b) : a;
    best = std::min(best, (qa * s + qb) * s + qc);
  }
  return std::sqrt(std::max(0.0, best));
}

/// Calls @p f with each of an arm's parts: its links' elements, then its held object.
template <class Arm, class F>
void forEachPart(const Arm& arm, F&& f)
{
  for (const auto& e : arm.elements)
    f(*e);
  if (arm.held)
    f(*arm.held);
}
}  // namespace

struct CollisionWorld::Impl
{
  /// One collision shape. Spheres and capsules ("round": a segment and a radius) and
  /// boxes are tested here exactly; cylinders and box pairs go to FCL, after a test of
  /// their bounding capsules (a cylinder's own; a box's about its longest axis). Against
  /// the octree (OTHER), the bounding capsule on its voxel field, then its own traversal.
  struct Element
  {
    enum Kind
    {
      ROUND,
      BOX,
      CYLINDER,
      OTHER
    };
    int owner = -1;
    Kind kind = OTHER;
    Geometry geom;
    std::unique_ptr<fcl::CollisionObjectd> obj;
    double radius = 0.0;       // round, cylinder: its radius; box: its bounding capsule's
    double half_length = 0.0;  // round, cylinder: half length along z; box: along `axis`
    int axis = 2;              // the bounding capsule's axis in the shape frame
    Eigen::Vector3d box_half = Eigen::Vector3d::Zero();
    std::shared_ptr<const octomap::OcTree> tree;  // the octree's own (OTHER)
    std::shared_ptr<const VoxelField> field;      // its distances, for bounds
    double extent = 0.0;       // radius of a ball about the shape's origin that holds it
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  // shape in its link frame
    int anchor = -1;  // arm chain segment that carries it; -1: the arm root
    int channel = 0;  // an arm's element: its clearance channel against the rest
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();   // shape in the anchor frame
    // Where it is: pose, bounding box, bounding capsule's centre and half axis (world).
    Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero();
    mutable bool fcl_stale = true;

    void place(const Eigen::Isometry3d& pose)
    {
      tf = pose;
      c = tf.translation();
      const Eigen::Matrix3d& r = tf.linear();
      Eigen::Vector3d ext;
      switch (kind)
      {
        case ROUND:
          u = r.col(2) * half_length;
          ext = u.cwiseAbs() + Eigen::Vector3d::Constant(radius);
          break;
        case CYLINDER:
          u = r.col(2) * half_length;
          for (int i = 0; i < 3; ++i)
            ext[i] = std::abs(u[i]) + radius * std::sqrt(std::max(0.0, 1.0 - r(i, 2) * r(i, 2)));
          break;
        case BOX:
          u = r.col(axis) * half_length;
          ext = r.cwiseAbs() * box_half;
          break;
        case OTHER:
        default:
          obj->setTransform(tf);
          obj->computeAABB();
          fcl_stale = false;
          lo = obj->getAABB().min_;
          hi = obj->getAABB().max_;
          return;
      }
      lo = c - ext;
      hi = c + ext;
      fcl_stale = true;
    }
    const fcl::CollisionObjectd* fclObject() const
    {
      if (fcl_stale)
      {
        obj->setTransform(tf);
        obj->computeAABB();
        fcl_stale = false;
      }
      return obj.get();
    }
  };
  using ElementPtr = std::unique_ptr<Element>;

  struct Arm
  {
    std::string id;
    int robot = 0;
    std::shared_ptr<const ArmModel> model;
    /// Per segment of the chain: the largest distance of its frame's origin from the
    /// previous frame's [m].
    std::vector<double> spans;
    Eigen::Isometry3d root_in_base = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // root in the world
    std::vector<double> q;
    bool posed_at_q = false;                                  // elements placed at q
    std::vector<ElementPtr> elements;
    std::vector<int> gripper_owners;
    ElementPtr held;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // all its elements
    std::string held_id;
    Shape held_shape;
    Eigen::Isometry3d held_in_tool = Eigen::Isometry3d::Identity();
    struct SelfPair
    {
      int x, y, channel;  // element indices, clearance channel
    };
    std::vector<SelfPair> self_pairs;                         // to test
    int tip_segment = -1;
    /// Clearance channels (CollisionWorld::sweepChannels): the two parts of each, as
    /// pieces: kWorld, -1 (the arm root), a chain segment, or the held object
    /// (spans.size()); channel_of[piece index pair] the channel.
    std::vector<std::pair<int, int>> channel_parts;
    std::vector<int> channel_of;
    /// Where the pair of pieces (lo, hi) sits in channel_of.
    std::size_t pairIndex(int lo, int hi) const
    {
      return static_cast<std::size_t>(lo + 2) * (spans.size() + 3) + static_cast<std::size_t>(hi + 2);
    }
    int channel(int lo, int hi) const { return channel_of[pairIndex(lo, hi)]; }
    int addChannel(int lo, int hi)
    {
      const std::size_t n = spans.size() + 3;
      channel_of.resize(n * n, -1);
      int& c = channel_of[pairIndex(lo, hi)];
      if (c < 0)
      {
        c = static_cast<int>(channel_parts.size());
        channel_parts.emplace_back(lo, hi);
      }
      return c;
    }
    int heldPiece() const { return static_cast<int>(spans.size()); }
    /// Runs of elements carried by one segment, with their bounding box.
    struct Group
    {
      std::size_t begin = 0, end = 0;
      Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    };
    std::vector<Group> groups;
  };

  struct Robot
  {
    std::string name;
    std::shared_ptr<const RobotModel> model;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::map<std::string, double> joints;
    std::vector<ElementPtr> body;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    std::vector<Eigen::Isometry3d> body_link_in_base;
    std::vector<int> arms;
  };

  Options options;
  std::vector<Robot> robots;
  std::vector<Arm> arms;
  std::map<std::string, ElementPtr> obstacles, objects;
  std::map<std::string, Shape> object_shapes;
  ElementPtr octree;
  std::vector<const Element*> statics;  // obstacles, objects, octree: rebuilt when they change
  std::map<std::string, int> owner_ids;
  std::vector<std::string> owner_names;
  std::unordered_set<std::uint64_t> acm;
  std::vector<std::uint8_t> acm_flat;  // acm as an owner x owner matrix, for the hot path
  std::size_t acm_n = 0;
  mutable std::size_t checks = 0;
  mutable std::vector<Eigen::Isometry3d> frames;  // scratch: segment frames
  /// What lies within reach of one arm's box: the obstacles, objects and octree, the
  /// robots with a body, the other arms (indices).
  struct Near
  {
    std::vector<const Element*> statics;
    std::vector<std::size_t> robots, arms;
  };
  mutable Near near_scratch;  // nearArm's
  static constexpr int kWorld = -2;                // a channel piece: everything but the arm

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
  void rebuildStatics()
  {
    statics.clear();
    for (const auto& [id, e] : obstacles)
      statics.push_back(e.get());
    for (const auto& [id, e] : objects)
      statics.push_back(e.get());
    if (octree)
      statics.push_back(octree.get());
  }

  ElementPtr makeElement(int owner, Geometry geom, const Eigen::Isometry3d& offset)
  {
    auto e = std::make_unique<Element>();
    if (const auto* c = dynamic_cast<const fcl::Capsuled*>(geom.get()))
    {
      e->kind = Element::ROUND;
      e->radius = c->radius;
      e->half_length = 0.5 * c->lz;
      e->extent = e->half_length + e->radius;
    }
    else if (const auto* s = dynamic_cast<const fcl::Sphered*>(geom.get()))
    {
      e->kind = Element::ROUND;
      e->radius = e->extent = s->radius;
    }
    else if (const auto* b = dynamic_cast<const fcl::Boxd*>(geom.get()))
    {
      e->kind = Element::BOX;
      e->box_half = 0.5 * b->side;
      e->box_half.maxCoeff(&e->axis);
      e->half_length = e->box_half[e->axis];
      double r2 = 0.0;
      for (int i = 0; i < 3; ++i)
        if (i != e->axis)
          r2 += e->box_half[i] * e->box_half[i];
      e->radius = std::sqrt(r2);
      e->extent = e->box_half.norm();
    }
    else if (const auto* y = dynamic_cast<const fcl::Cylinderd*>(geom.get()))
    {
      e->kind = Element::CYLINDER;
      e->radius = y->radius;
      e->half_length = 0.5 * y->lz;
      e->extent = std::hypot(e->radius, e->half_length);
    }
    e->owner = owner;
    e->geom = std::move(geom);
    e->offset = offset;
    e->obj = std::make_unique<fcl::CollisionObjectd>(e->geom);
    return e;
  }

  /// Places arm @p a's elements at @p q (and records whether that is its own q).
  void pose(Arm& a, const std::vector<double>& q) const
  {
    a.model->segmentFrames(q.data(), a.base, frames);
    bool first = true;
    for (auto& g : a.groups)
    {
      for (std::size_t k = g.begin; k < g.end; ++k)
      {
        Element& e = *a.elements[k];
        e.place((e.anchor < 0 ? a.base : frames[e.anchor]) * e.local);
        g.lo = k == g.begin ? e.lo : g.lo.cwiseMin(e.lo);
        g.hi = k == g.begin ? e.hi : g.hi.cwiseMax(e.hi);
      }
      a.lo = first ? g.lo : a.lo.cwiseMin(g.lo);
      a.hi = first ? g.hi : a.hi.cwiseMax(g.hi);
      first = false;
    }
    if (a.held)
    {
      a.held->place(frames[a.tip_segment] * a.held_in_tool);
      a.lo = first ? a.held->lo : a.lo.cwiseMin(a.held->lo);
      a.hi = first ? a.held->hi : a.hi.cwiseMax(a.held->hi);
    }
    a.posed_at_q = (&q == &a.q);
  }

  /// Every arm but @p except placed at its own configuration.
  void poseOthers(int except) const
  {
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (static_cast<int>(i) != except && !arms[i].posed_at_q)
        pose(const_cast<Arm&>(arms[i]), arms[i].q);
  }

  /// Half extents of the box that holds a box or a cylinder, in its frame (tf).
  static Eigen::Vector3d boxOf(const Element& e)
  {
    return e.kind == Element::BOX ? e.box_half : Eigen::Vector3d(e.radius, e.radius, e.half_length);
  }

  /// The largest gap between the boxes of half sizes ha at (ra, ca) and hb at (rb, cb)
  /// along the six face normals, and with @p edges the nine edge cross products too
  /// (separating axes): a lower bound on their distance; < 0 when those axes do not
  /// separate them (with @p edges: when they overlap).
  static double boxSeparation(const Eigen::Matrix3d& ra, const Eigen::Vector3d& ha, const Eigen::Vector3d& ca,
                              const Eigen::Matrix3d& rb, const Eigen::Vector3d& hb, const Eigen::Vector3d& cb,
                              bool edges)
  {
    const Eigen::Vector3d d = cb - ca, dx = ra.transpose() * d;  // dx: in a's frame
    const Eigen::Matrix3d ab = ra.transpose() * rb;               // b's axes in a's frame
    double gap = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
    {
      // a's axis i, then b's axis i.
      gap = std::max(gap, std::abs(dx[i]) - ha[i] - ab.row(i).cwiseAbs().dot(hb));
      gap = std::max(gap, std::abs(rb.col(i).dot(d)) - hb[i] - ab.col(i).cwiseAbs().dot(ha));
    }
    for (int i = 0; i < 3 && edges; ++i)
      for (int j = 0; j < 3; ++j)
      {
        const Eigen::Vector3d l = Eigen::Vector3d::Unit(i).cross(ab.col(j));  // in a's frame
        const double n = l.norm();
        if (n < 1e-6)
          continue;  // parallel edges: a face normal separates as well
        const double ra_l = l.cwiseAbs().dot(ha), rb_l = (ab.transpose() * l).cwiseAbs().dot(hb);
        gap = std::max(gap, (std::abs(l.dot(dx)) - ra_l - rb_l) / n);
      }
    return gap;
  }
  /// The same for the boxes that hold two boxes or cylinders, face normals only.
  static double boxGap(const Element& x, const Element& y)
  {
    return boxSeparation(x.tf.linear(), boxOf(x), x.c, y.tf.linear(), boxOf(y), y.c, false);
  }

  /// A lower bound on the distance between two elements (negative: they overlap), and
  /// whether it is exact. Round-round, round-box and sphere-cylinder are exact; the
  /// rest use bounding capsules and the boxes that hold them; against the octree, the
  /// bounding capsule on its voxel field (0 when nothing is known), as far as needed to
  /// reach @p enough.
  static double bound(const Element& x, const Element& y, bool& exact,
                      double enough = std::numeric_limits<double>::infinity())
  {
    using K = Element::Kind;
    exact = false;
    if (x.kind == K::OTHER || y.kind == K::OTHER)
    {
      const Element& tree = x.kind == K::OTHER ? x : y;
      const Element& other = x.kind == K::OTHER ? y : x;
      return tree.field && other.kind != K::OTHER
                 ? tree.field->segmentBound(other.c, other.u, enough + other.radius) - other.radius
                 : 0.0;
    }
    if (x.kind == K::BOX && y.kind != K::BOX)
      return bound(y, x, exact);
    if (y.kind == K::BOX)
    {
      // x's segment (exact when x is round) against the box.
      exact = x.kind == K::ROUND;
      const double v = segmentBoxDistance(x.c, x.u, y.tf, y.box_half) - x.radius;
      return exact ? v : std::max(v, boxGap(x, y));
    }
    if (x.kind == K::CYLINDER && y.kind == K::ROUND)
      return bound(y, x, exact);
    if (x.kind == K::ROUND && y.kind == K::CYLINDER && x.half_length <= 0.0)
    {
      // A sphere and a cylinder: the centre's distance to the solid cylinder.
      exact = true;
      const Eigen::Vector3d p = y.tf.linear().transpose() * (x.c - y.c);
      const double radial = std::hypot(p.x(), p.y()) - y.radius, axial = std::abs(p.z()) - y.half_length;
      const double out = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
      return (out > 0.0 ? out : std::max(radial, axial)) - x.radius;
    }
    exact = x.kind == K::ROUND && y.kind == K::ROUND;
    const double v = segmentDistance(x.c, x.u, y.c, y.u) - x.radius - y.radius;
    if (exact)
      return v;
    // A cylinder: also the box that holds it (its capsule overshoots its flat ends).
    if (x.kind == K::ROUND)
      return std::max(v, segmentBoxDistance(x.c, x.u, y.tf, boxOf(y)) - x.radius);
    return std::max(v, boxGap(x, y));
  }

  static bool fclCollide(const Element& x, const Element& y)
  {
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    return fcl::collide(x.fclObject(), y.fclObject(), req, res) > 0;
  }

  /// Element e against the octree's occupied leaves, nearest first: `best` is lowered to
  /// the least distance below it (negative: they overlap); with `any`, the search stops
  /// at the first overlap.
  struct TreeDistance
  {
    const octomap::OcTree& t;
    const Element& e;
    double best;
    bool any = false;

    /// A lower bound on e's distance to the cube at `centre` of half size `half`
    /// (negative when they may overlap), good enough where it reaches `enough`. First
    /// the gap between the cube and e's bounding box: it settles the cubes away from e,
    /// and those much larger than e (on the way down from the root); else fine().
    double lower(const Eigen::Vector3d& centre, double half, double enough) const
    {
      const Eigen::Vector3d h = Eigen::Vector3d::Constant(half);
      const double gap = std::sqrt(boxDistance2(e.lo, e.hi, centre - h, centre + h));
      const bool large = half > 4.0 * e.extent;
      if (gap > 0.0 && (gap >= enough || large))
        return gap;
      if (large)
        return -std::numeric_limits<double>::infinity();  // it holds part of e's box: go down
      return std::max(gap > 0.0 ? gap : -std::numeric_limits<double>::infinity(), fine(centre, half, enough));
    }
    /// Its capsule's distance to the cube (exact for a round element), and for a box or
    /// a cylinder, unless that reaches `enough`, the face normals' gap between its box
    /// and the cube.
    double fine(const Eigen::Vector3d& centre, double half, double enough) const
    {
      Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
      box.translation() = centre;
      const Eigen::Vector3d h = Eigen::Vector3d::Constant(half);
      const double capsule = segmentBoxDistance(e.c, e.u, box, h) - e.radius;
      if (e.kind == Element::ROUND || capsule >= enough)
        return capsule;
      return std::max(capsule,
                      boxSeparation(e.tf.linear(), boxOf(e), e.c, Eigen::Matrix3d::Identity(), h, centre, false));
    }
    /// The distance to an occupied leaf whose lower() is lb < best (negative: they
    /// overlap): exact for a round element; a box overlaps it when no separating axis
    /// parts them; FCL measures a cylinder, or a box clear of the leaf.
    double leaf(const Eigen::Vector3d& centre, double half, double lb) const
    {
      if (e.kind == Element::ROUND)
        return fine(centre, half, best);
      lb = std::max(lb, fine(centre, half, best));
      if (lb >= best)
        return lb;
      if (e.kind == Element::BOX)
      {
        lb = std::max(lb, boxSeparation(e.tf.linear(), boxOf(e), e.c, Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d::Constant(half), centre, true));
        if (lb < 0.0 || lb >= best)
          return lb;
      }
      const fcl::Boxd cube(2.0 * half, 2.0 * half, 2.0 * half);
      fcl::Transform3d at = fcl::Transform3d::Identity();
      at.translation() = centre;
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(e.geom.get(), e.tf, &cube, at, req, res);
      return res.min_distance > 0.0 ? res.min_distance : -1e-12;
    }
    void visit(const octomap::OcTreeNode* n, const Eigen::Vector3d& centre, double half, double d)
    {
      if (!t.nodeHasChildren(n))
      {
        best = std::min(best, leaf(centre, half, d));
        return;
      }
      std::pair<double, unsigned> kids[8];
      Eigen::Vector3d at[8];
      int k = 0;
      const double q = 0.5 * half;
      for (unsigned i = 0; i < 8; ++i)
      {
        // An inner node's occupancy is its children's greatest (as FCL assumes too):
        // an unoccupied one has no occupied leaf below it.
        if (!t.nodeChildExists(n, i) || !t.isNodeOccupied(t.getNodeChild(n, i)))
          continue;
        at[i] = centre + Eigen::Vector3d(i & 1 ? q : -q, i & 2 ? q : -q, i & 4 ? q : -q);
        const double dc = lower(at[i], q, best);
        if (dc < best)
        {
          // (insertion sort, nearest first)
          int m = k++;
          for (; m > 0 && kids[m - 1].first > dc; --m)
            kids[m] = kids[m - 1];
          kids[m] = {dc, i};
        }
      }
      for (int j = 0; j < k && kids[j].first < best && !(any && best < 0.0); ++j)
        visit(t.getNodeChild(n, kids[j].second), at[kids[j].second], q, kids[j].first);
    }
  };
  /// Exact distance from element @p e to the octree's occupied voxels when it is below
  /// @p best (negative: they touch), else @p best; with @p any, some negative value
  /// once they touch. FCL's own octree queries are far slower: they bound every node by
  /// the element's bounding box.
  static double treeDistance(const Element& tree, const Element& e, double best, bool any = false)
  {
    const octomap::OcTree& t = *tree.tree;
    const octomap::OcTreeNode* root = t.getRoot();
    if (!root || !t.isNodeOccupied(root))
      return best;
    TreeDistance td{t, e, best, any};
    const Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the root is centred on the origin
    const double half = 0.5 * t.getNodeSize(0);
    const double d = td.lower(centre, half, best);
    if (d < best)
      td.visit(root, centre, half, d);
    return td.best;
  }
  /// The octree and the other element of a pair, in either order (false: no octree).
  static bool treePair(const Element& x, const Element& y, const Element*& tree, const Element*& other)
  {
    tree = x.tree ? &x : &y;
    other = x.tree ? &y : &x;
    return tree->tree && !other->tree;
  }

  /// Whether two elements whose bound() is @p v (@p exact or not) touch: FCL decides
  /// when the bound is not exact and does not separate them (against the octree, its
  /// own traversal).
  static bool touching(const Element& x, const Element& y, double v, bool exact)
  {
    if (exact || v > 0.0)
      return v < 0.0;
    const Element *tree, *other;
    if (treePair(x, y, tree, other))
      return treeDistance(*tree, *other, 0.0, true) < 0.0;
    return fclCollide(x, y);
  }

  /// True when two elements (bounding boxes already known to meet) touch.
  bool collide(const Element& x, const Element& y) const
  {
    ++checks;
    bool exact;
    const double v = bound(x, y, exact, 0.0);
    return touching(x, y, v, exact);
  }

  /// Exact distance between two elements, when it is below @p best; else @p best.
  double distance(const Element& x, const Element& y, double best) const
  {
    if (isAllowed(x.owner, y.owner) || boxDistance2(x.lo, x.hi, y.lo, y.hi) >= best * best)
      return best;
    ++checks;
    bool exact;
    const double v = bound(x, y, exact, best);
    if (exact)
      return std::min(best, std::max(0.0, v));
    if (v >= best)
      return best;
    const Element *tree, *other;
    if (treePair(x, y, tree, other))
      return std::max(0.0, treeDistance(*tree, *other, best));
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(x.fclObject(), y.fclObject(), req, res);
    return std::min(best, std::max(0.0, res.min_distance));
  }

  /// Calls @p visit(element) for everything but arm @p a's own elements whose group's
  /// bounding box lies within @p reach of [lo, hi] (a robot's body, an arm; the
  /// obstacles, objects and octree are visited each); with @p near, only among what it
  /// holds. Stops when visit returns true.
  template <class F>
  bool forEachOther(int a, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const double& reach, F&& visit,
                    const Near* near = nullptr) const
  {
    for (const Element* e : near ? near->statics : statics)
      if (visit(*e))
        return true;
    const auto robot = [&](const Robot& r) {
      if (boxDistance2(lo, hi, r.lo, r.hi) <= reach * reach)
        for (const auto& e : r.body)
          if (visit(*e))
            return true;
      return false;
    };
    const auto arm = [&](const Arm& other) {
      if (boxDistance2(lo, hi, other.lo, other.hi) > reach * reach)
        return false;
      for (const auto& g : other.groups)
        if (boxDistance2(lo, hi, g.lo, g.hi) <= reach * reach)
          for (std::size_t k = g.begin; k < g.end; ++k)
            if (visit(*other.elements[k]))
              return true;
      return other.held && visit(*other.held);
    };
    if (near)
    {
      for (const std::size_t r : near->robots)
        if (robot(robots[r]))
          return true;
      for (const std::size_t i : near->arms)
        if (arm(arms[i]))
          return true;
      return false;
    }
    for (const auto& r : robots)
      if (!r.body.empty() && robot(r))
        return true;
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (static_cast<int>(i) != a && arm(arms[i]))
        return true;
    return false;
  }

  /// What lies within @p reach of arm @p a's box (its held object included), in a
  /// scratch set valid until the next call: the arm's parts need look through these
  /// only (on the fenced rows, most fences and arms are out of reach of any one arm).
  const Near* nearArm(int a, double reach) const
  {
    const Arm& arm = arms[static_cast<std::size_t>(a)];
    const auto within = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
      return boxDistance2(arm.lo, arm.hi, lo, hi) <= reach * reach;
    };
    near_scratch.statics.clear();
    near_scratch.robots.clear();
    near_scratch.arms.clear();
    for (const Element* e : statics)
      if (within(e->lo, e->hi))
        near_scratch.statics.push_back(e);
    for (std::size_t r = 0; r < robots.size(); ++r)
      if (!robots[r].body.empty() && within(robots[r].lo, robots[r].hi))
        near_scratch.robots.push_back(r);
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (static_cast<int>(i) != a && within(arms[i].lo, arms[i].hi))
        near_scratch.arms.push_back(i);
    return &near_scratch;
  }

  /// Arm @p a (already posed) against the rest and itself: false when something it may
  /// not touch overlaps it (with @p out, every contact is listed). Else lowers best[k] to
  /// a lower bound on the clearance of the pairs of slot k (0 when free but too close to
  /// bound), where slot k is the pair's clearance channel with @p channels, else 0; the
  /// caller sets each best[k] to its cap (0: a plain yes/no test).
  bool sweep(int a, double* best, bool channels, std::vector<std::pair<std::string, std::string>>* out) const
  {
    const Arm& arm = arms[a];
    bool hit = false;
    // true: stop (a contact found and not listing them all).
    auto pair = [&](const Element& x, const Element& y, double& b) {
      const double box2 = boxDistance2(x.lo, x.hi, y.lo, y.hi);
      if (box2 > b * b || isAllowed(x.owner, y.owner))
        return false;
      ++checks;
      bool exact;
      double v = bound(x, y, exact, b);
      if (!exact)
        v = std::max(v, std::sqrt(box2));  // the bounding boxes' gap bounds it too
      if (touching(x, y, v, exact))
      {
        hit = true;
        if (!out)
          return true;
        out->emplace_back(owner_names[x.owner], owner_names[y.owner]);
      }
      b = std::clamp(v, 0.0, b);
      return false;
    };
    auto slot = [&](int channel) -> double& { return best[channels ? channel : 0]; };
    double reach = channels ? 0.0 : best[0];  // the farthest any slot looks
    for (std::size_t k = 0; channels && k < arm.channel_parts.size(); ++k)
      reach = std::max(reach, best[k]);
    const Near* around = nearArm(a, reach);
    auto own = [&](const Element& x, double& b) {
      return forEachOther(a, x.lo, x.hi, b, [&](const Element& y) { return pair(x, y, b); }, around);
    };
    // A segment's elements share a channel: their group's box is tested first.
    for (const auto& g : arm.groups)
    {
      double& b = slot(arm.elements[g.begin]->channel);
      if (g.end - g.begin == 1)  // one element: its own box is the group's (measured ~1 % faster)
      {
        if (own(*arm.elements[g.begin], b))
          return false;
        continue;
      }
      if (forEachOther(a, g.lo, g.hi, b, [&](const Element& y) {
            if (boxDistance2(g.lo, g.hi, y.lo, y.hi) > b * b)
              return false;
            for (std::size_t k = g.begin; k < g.end; ++k)
              if (pair(*arm.elements[k], y, b))
                return true;
            return false;
          }, around))
        return false;
    }
    const int held_piece = arm.heldPiece();
    if (arm.held && own(*arm.held, slot(arm.channel(kWorld, held_piece))))
      return false;
    for (const auto& p : arm.self_pairs)
      if (pair(*arm.elements[p.x], *arm.elements[p.y], slot(p.channel)))
        return false;
    if (arm.held)
      for (const auto& e : arm.elements)
        if (pair(*arm.held, *e, slot(arm.channel(e->anchor, held_piece))))
          return false;
    return !hit;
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
    std::size_t j = 0;
    for (const ArmModel::Segment& seg : a.model->segments())
    {
      // How far this segment's frame origin can be from the previous one's.
      double span = seg.tip.translation().norm();
      if (seg.type == ArmModel::Segment::REVOLUTE)
        span = seg.origin.norm() + seg.tip_from_origin.norm();
      else if (seg.type == ArmModel::Segment::PRISMATIC)
      {
        const auto& l = a.model->limits()[j];
        span = seg.origin.norm() + seg.tip.translation().norm() + std::max(std::abs(l.lower), std::abs(l.upper));
      }
      j += seg.type != ArmModel::Segment::FIXED;
      a.spans.push_back(span);
    }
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
        e->place(base_pose * in_base * s.offset);
        robot.lo = robot.body.empty() ? e->lo : robot.lo.cwiseMin(e->lo);
        robot.hi = robot.body.empty() ? e->hi : robot.hi.cwiseMax(e->hi);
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
      e->local = carrier_to_link * s.offset;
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

  for (int ai : robot.arms)
  {
    Impl::Arm& a = w.arms[ai];
    // Elements in chain order, grouped by the segment that carries them.
    std::stable_sort(a.elements.begin(), a.elements.end(),
                     [](const Impl::ElementPtr& x, const Impl::ElementPtr& y) { return x->anchor < y->anchor; });
    a.groups.clear();
    for (std::size_t e = 0; e < a.elements.size(); ++e)
      if (a.groups.empty() || a.elements[a.groups.back().begin]->anchor != a.elements[e]->anchor)
        a.groups.push_back({e, e + 1});
      else
        a.groups.back().end = e + 1;
    // An arm without gripper links holds objects with its last link.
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
      w.pose(a, a.model->randomConfiguration(rng));
    }
    std::set<std::uint64_t> seen;
    for (std::size_t x = 0; x < all.size(); ++x)
      for (std::size_t y = x + 1; y < all.size(); ++y)
      {
        if (all[x]->owner == all[y]->owner || w.isAllowed(all[x]->owner, all[y]->owner))
          continue;
        const auto k = Impl::key(all[x]->owner, all[y]->owner);
        if (seen.count(k) || boxDistance2(all[x]->lo, all[x]->hi, all[y]->lo, all[y]->hi) > 0.0)
          continue;
        if (w.collide(*all[x], *all[y]))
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
          a.self_pairs.push_back({static_cast<int>(x), static_cast<int>(y),
                                  a.addChannel(a.elements[x]->anchor, a.elements[y]->anchor)});
    // The other channels: each segment's elements and the held object against the rest,
    // and the held object against each segment's elements.
    for (auto& e : a.elements)
    {
      e->channel = a.addChannel(Impl::kWorld, e->anchor);
      a.addChannel(e->anchor, a.heldPiece());
    }
    a.addChannel(Impl::kWorld, a.heldPiece());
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
    Impl::Element& e = *robot.body[i];
    e.place(base_pose * robot.body_link_in_base[i] * e.offset);
    robot.lo = i == 0 ? e.lo : robot.lo.cwiseMin(e.lo);
    robot.hi = i == 0 ? e.hi : robot.hi.cwiseMax(e.hi);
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
  impl_->rebuildStatics();
}

bool CollisionWorld::removeObstacle(const std::string& id)
{
  const bool removed = impl_->obstacles.erase(id) > 0;
  impl_->rebuildStatics();
  return removed;
}

void CollisionWorld::clearObstacles()
{
  impl_->obstacles.clear();
  impl_->rebuildStatics();
}

void CollisionWorld::addObject(const Obstacle& o)
{
  auto e = impl_->makeElement(impl_->ownerId("object/" + o.id), makeGeometry(o.shape), Eigen::Isometry3d::Identity());
  e->place(o.pose);
  impl_->objects[o.id] = std::move(e);
  impl_->object_shapes[o.id] = o.shape;
  impl_->rebuildStatics();
}

bool CollisionWorld::removeObject(const std::string& id)
{
  impl_->object_shapes.erase(id);
  const bool removed = impl_->objects.erase(id) > 0;
  impl_->rebuildStatics();
  return removed;
}

void CollisionWorld::setOctree(std::shared_ptr<const octomap::OcTree> tree)
{
  if (!tree)
  {
    impl_->octree.reset();
    impl_->rebuildStatics();
    return;
  }
  auto e = impl_->makeElement(impl_->ownerId("octree"), std::make_shared<fcl::OcTreed>(tree),
                              Eigen::Isometry3d::Identity());
  e->place(Eigen::Isometry3d::Identity());
  e->tree = tree;
  // Distances known as far as the widest capsule that bounds an arm's element, and the
  // most clearance asked for beyond it: the motion checks' (PlanOptions::clearance_cap,
  // 0.1 m) and the meet point candidates' (0.15 m).
  double widest = 0.0;
  for (const auto& a : impl_->arms)
    for (const auto& x : a.elements)
      widest = std::max(widest, x->radius);
  e->field = std::make_shared<VoxelField>(*tree, widest + 0.15);
  impl_->octree = std::move(e);
  impl_->rebuildStatics();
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

bool CollisionWorld::heldObject(int a, Obstacle& out) const
{
  const Impl::Arm& arm = impl_->arms.at(a);
  if (!arm.held)
    return false;
  out = Obstacle{arm.held_id, arm.held_shape, arm.held_in_tool};
  return true;
}

std::vector<Obstacle> CollisionWorld::objects() const
{
  std::vector<Obstacle> out;
  for (const auto& [id, e] : impl_->objects)
    out.push_back(Obstacle{id, impl_->object_shapes.at(id), e->tf});
  return out;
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

std::vector<std::pair<std::string, std::string>> CollisionWorld::allowedBeyond(const AllowedSnapshot& snapshot) const
{
  const std::unordered_set<std::uint64_t> base(snapshot.pairs.begin(), snapshot.pairs.end());
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto k : impl_->acm)
    if (!base.count(k))
      out.emplace_back(impl_->owner_names[k >> 32], impl_->owner_names[k & 0xffffffffu]);
  std::sort(out.begin(), out.end());
  return out;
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
  return clearanceBound(a, q, 0.0) < 0.0;
}

double CollisionWorld::clearanceBound(int a, const std::vector<double>& q, double cap) const
{
  Impl& w = *impl_;
  w.poseOthers(a);
  w.pose(w.arms.at(a), q);
  double best = std::max(0.0, cap);
  return w.sweep(a, &best, false, nullptr) ? best : -1.0;
}

double CollisionWorld::channelClearances(int a, const std::vector<double>& q, std::vector<double>& bounds) const
{
  Impl& w = *impl_;
  Impl::Arm& arm = w.arms.at(a);
  if (bounds.size() != arm.channel_parts.size())
    throw std::invalid_argument("channelClearances: " + std::to_string(bounds.size()) + " bounds for " +
                                std::to_string(arm.channel_parts.size()) + " channels");
  w.poseOthers(a);
  w.pose(arm, q);
  for (double& b : bounds)
    b = std::max(0.0, b);
  if (!w.sweep(a, bounds.data(), true, nullptr))
    return -1.0;
  return bounds.empty() ? 0.0 : *std::min_element(bounds.begin(), bounds.end());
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
  double best = 0.0;
  w.sweep(a, &best, false, &out);
  return out;
}

std::string CollisionWorld::contactNote(int a, const std::vector<double>& q) const
{
  const auto c = contacts(a, q);
  return c.empty() ? std::string() : ": " + c[0].first + " with " + c[0].second;
}

double CollisionWorld::clearance(int a, const std::vector<double>& q, double cap) const
{
  Impl& w = *impl_;
  w.poseOthers(a);
  Impl::Arm& arm = w.arms.at(a);
  w.pose(arm, q);
  double best = cap;
  const auto* around = w.nearArm(a, cap);
  auto own = [&](const Impl::Element& x) {
    w.forEachOther(
        a, x.lo, x.hi, best,
        [&](const Impl::Element& y) {
          best = w.distance(x, y, best);
          return best <= 0.0;
        },
        around);
  };
  forEachPart(arm, own);
  if (arm.held)
    for (const auto& e : arm.elements)
      best = w.distance(*arm.held, *e, best);
  for (const auto& p : arm.self_pairs)
    best = w.distance(*arm.elements[p.x], *arm.elements[p.y], best);
  return best;
}

double CollisionWorld::armsDistance(int a, int b, double cap) const
{
  const Impl& w = *impl_;
  w.poseOthers(-1);
  const Impl::Arm &x = w.arms.at(a), &y = w.arms.at(b);
  if (boxDistance2(x.lo, x.hi, y.lo, y.hi) >= cap * cap)
    return cap;
  double best = cap;
  forEachPart(x, [&](const Impl::Element& e) {
    if (best > 0.0 && boxDistance2(e.lo, e.hi, y.lo, y.hi) < best * best)
      forEachPart(y, [&](const Impl::Element& f) { best = best > 0.0 ? w.distance(e, f, best) : 0.0; });
  });
  return best;
}

double CollisionWorld::objectDistance(int a, const std::string& id, double cap) const
{
  const Impl& w = *impl_;
  const auto it = w.objects.find(id);
  if (it == w.objects.end())
    return cap;
  w.poseOthers(-1);
  double best = cap;
  forEachPart(w.arms.at(a),
              [&](const Impl::Element& e) { best = best > 0.0 ? w.distance(e, *it->second, best) : 0.0; });
  return best;
}

namespace
{
/// Arm @p arm's part @p k (its elements in order, then its held object), or null.
template <class Arm>
auto partOf(const Arm& arm, int k) -> decltype(arm.elements[0].get())
{
  if (k >= 0 && static_cast<std::size_t>(k) < arm.elements.size())
    return arm.elements[static_cast<std::size_t>(k)].get();
  return static_cast<std::size_t>(k) == arm.elements.size() ? arm.held.get() : nullptr;
}

/// Calls @p f(part, index, world channel) for each part of @p arm.
template <class Arm, class F>
void forEachIndexedPart(const Arm& arm, int world_piece, F&& f)
{
  for (std::size_t k = 0; k < arm.elements.size(); ++k)
    f(*arm.elements[k], static_cast<int>(k), arm.elements[k]->channel);
  if (arm.held)
    f(*arm.held, static_cast<int>(arm.elements.size()), arm.channel(world_piece, arm.heldPiece()));
}
}  // namespace

std::vector<CollisionWorld::PartGap> CollisionWorld::nearParts(int a, int b, const std::vector<double>& reach_a,
                                                               const std::vector<double>& reach_b) const
{
  const Impl& w = *impl_;
  w.poseOthers(-1);
  const Impl::Arm &x = w.arms.at(a), &y = w.arms.at(b);
  const double most_b = reach_b.empty() ? 0.0 : *std::max_element(reach_b.begin(), reach_b.end());
  std::vector<PartGap> out;
  forEachIndexedPart(x, Impl::kWorld, [&](const Impl::Element& e, int pe, int ce) {
    const double re = reach_a.at(static_cast<std::size_t>(ce));
    if (boxDistance2(e.lo, e.hi, y.lo, y.hi) >= (re + most_b) * (re + most_b))
      return;
    forEachIndexedPart(y, Impl::kWorld, [&](const Impl::Element& f, int pf, int cf) {
      const double cap = re + reach_b.at(static_cast<std::size_t>(cf));
      const double d = w.distance(e, f, cap);
      if (d < cap)
        out.push_back({pe, pf, ce, cf, d});
    });
  });
  return out;
}

std::vector<CollisionWorld::PartGap> CollisionWorld::nearObject(int a, const std::string& id,
                                                                const std::vector<double>& reach_a) const
{
  const Impl& w = *impl_;
  std::vector<PartGap> out;
  const auto it = w.objects.find(id);
  if (it == w.objects.end())
    return out;
  w.poseOthers(-1);
  forEachIndexedPart(w.arms.at(a), Impl::kWorld, [&](const Impl::Element& e, int pe, int ce) {
    const double cap = reach_a.at(static_cast<std::size_t>(ce));
    const double d = w.distance(e, *it->second, cap);
    if (d < cap)
      out.push_back({pe, -1, ce, -1, d});
  });
  return out;
}

double CollisionWorld::partDistance(int a, int part_a, int b, int part_b, const std::string& id, double cap) const
{
  const Impl& w = *impl_;
  w.poseOthers(-1);
  const Impl::Element* e = partOf(w.arms.at(a), part_a);
  const Impl::Element* f = nullptr;
  if (b >= 0)
    f = partOf(w.arms.at(b), part_b);
  else if (const auto it = w.objects.find(id); it != w.objects.end())
    f = it->second.get();
  if (!e || !f)
    throw std::invalid_argument("partDistance: no part " + std::to_string(!e ? part_a : part_b));
  return w.distance(*e, *f, cap);
}

std::vector<SweepChannel> CollisionWorld::sweepChannels(int a) const
{
  const Impl::Arm& arm = impl_->arms.at(a);
  const int n_seg = static_cast<int>(arm.spans.size());
  // carried[p]: from the origin of the frame of piece p (a segment; the held object: the
  // tip's) to the farthest point of the shapes it carries.
  std::vector<double> carried(static_cast<std::size_t>(n_seg) + 1, 0.0);
  for (const auto& e : arm.elements)
    if (e->anchor >= 0)
      carried[e->anchor] = std::max(carried[e->anchor], e->local.translation().norm() + e->extent);
  if (arm.held)
    carried[n_seg] = arm.held_in_tool.translation().norm() + arm.held->extent;
  std::vector<SweepChannel> out;
  for (const auto& [lo, hi] : arm.channel_parts)
  {
    SweepChannel c;
    c.world = lo == Impl::kWorld;
    const int last = hi == arm.heldPiece() ? arm.tip_segment : hi;  // the segment that carries piece hi
    // Joint s moves piece hi against piece lo when lo < s <= last. Along the chain, the
    // distances between a joint's axis point and the next frames' origins are fixed,
    // whatever q is: a lever about the axis, then the spans, then what hi carries.
    double reach = carried[static_cast<std::size_t>(hi < 0 ? 0 : hi)] * (hi >= 0);
    for (int s = last; s >= 0; --s)
    {
      const ArmModel::Segment& seg = arm.model->segments()[static_cast<std::size_t>(s)];
      double r = 0.0;
      if (s > lo && seg.type == ArmModel::Segment::REVOLUTE)
        r = seg.tip_from_origin.norm() + reach;
      else if (s > lo && seg.type == ArmModel::Segment::PRISMATIC)
        r = 1.0;  // a prismatic joint moves everything beyond it by as much
      if (seg.type != ArmModel::Segment::FIXED)
        c.radii.push_back(r);
      reach += arm.spans[static_cast<std::size_t>(s)];
    }
    std::reverse(c.radii.begin(), c.radii.end());
    c.radii.resize(arm.model->dof(), 0.0);  // joints beyond piece hi do not move it
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<double> CollisionWorld::sweepRadii(int a) const
{
  std::vector<double> radii(impl_->arms.at(a).model->dof(), 0.0);
  for (const auto& c : sweepChannels(a))
    for (std::size_t j = 0; j < radii.size(); ++j)
      radii[j] = std::max(radii[j], c.radii[j]);
  return radii;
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
      forEachPart(a, [&](const Impl::Element& e) { arm_owners.push_back(e.owner); });
  std::vector<std::string> out;
  const double touch = 0.0;
  w.forEachOther(-1, probe->lo, probe->hi, touch, [&](const Impl::Element& y) {
    if (std::find(arm_owners.begin(), arm_owners.end(), y.owner) == arm_owners.end() &&
        boxDistance2(probe->lo, probe->hi, y.lo, y.hi) <= 0.0 && !w.isAllowed(probe->owner, y.owner) &&
        w.collide(*probe, y))
      out.push_back(w.owner_names[y.owner]);
    return false;
  });
  return out;
}

double CollisionWorld::pointClearance(const Eigen::Vector3d& p, double cap) const
{
  Impl& w = *impl_;
  w.poseOthers(-1);
  auto probe = w.makeElement(w.ownerId("probe"), std::make_shared<fcl::Sphered>(0.0), Eigen::Isometry3d::Identity());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p;
  probe->place(t);
  double best = cap;
  w.forEachOther(-1, probe->lo, probe->hi, best, [&](const Impl::Element& y) {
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
