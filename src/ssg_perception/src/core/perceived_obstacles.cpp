#include "ssg_perception/perceived_obstacles.h"

#include <cmath>
#include <set>
#include <stdexcept>

namespace ssg_perception
{
namespace
{
bool nearAny(const Eigen::Vector3d& p, const std::vector<ssg::Obstacle>& shapes, double margin)
{
  for (const auto& s : shapes)
    if (withinOf(s, p, margin))
      return true;
  return false;
}
}  // namespace

bool partOfKnownObject(const ssg::Obstacle& detection, const std::vector<ssg::Obstacle>& known, double margin)
{
  for (const auto& k : known)
    if ((detection.center() - k.center()).norm() <= k.shape.boundingRadius() + margin)
      return true;
  return false;
}

bool touches(const std::vector<Eigen::Vector3f>& cloud, const std::vector<ssg::Obstacle>& shapes, double margin)
{
  for (const auto& p : cloud)
    if (nearAny(p.cast<double>(), shapes, margin))
      return true;
  return false;
}

SortedFrame sortFrame(const Segmentation& seg, const std::vector<std::string>& ids,
                      const std::vector<ssg::BodySpec>& scene_objects,
                      std::map<std::string, ssg::Obstacle>& last_found, const std::vector<ssg::Obstacle>& self,
                      const std::vector<ssg::Obstacle>& tips)
{
  if (ids.size() != seg.objects.size() + seg.loose.size())
    throw std::invalid_argument("sortFrame: " + std::to_string(ids.size()) + " ids for " +
                                std::to_string(seg.objects.size() + seg.loose.size()) + " detections");
  std::vector<ssg::Shape> models;
  for (const auto& o : scene_objects)
    models.push_back(o.shape);
  SortedFrame out;
  for (std::size_t k = 0; k < seg.objects.size(); ++k)
  {
    const DetectedObject& d = seg.objects[k];
    const int m = matchingModel(d.shape, models);
    ssg::Obstacle o{ids[k], d.shape, d.pose};
    if (m >= 0)
    {
      o = ssg::Obstacle{ids[k], scene_objects[m].shape, poseForModel(d.pose, scene_objects[m].shape)};
      last_found[scene_objects[m].name] = o;
    }
    out.objects.push_back(o);
    out.models.push_back(m >= 0 ? scene_objects[m].name : "");
  }
  for (const auto& [name, o] : last_found)
    out.held_out.push_back(o);
  out.held_out.insert(out.held_out.end(), tips.begin(), tips.end());
  const auto handled = [&](const DetectedObject& d) { return touches(d.cloud, self, 0.05) || touches(d.cloud, tips, 0.0); };
  for (std::size_t k = 0; k < seg.objects.size(); ++k)
  {
    if (!out.models[k].empty())
      continue;
    const ssg::Obstacle o{ids[k], seg.objects[k].shape, seg.objects[k].pose};
    if (partOfKnownObject(o, out.held_out, 0.03))
      out.held_out.push_back(o);
    else if (!handled(seg.objects[k]))
      out.obstacles.push_back(o);
  }
  for (std::size_t k = 0; k < seg.loose.size(); ++k)
  {
    const ssg::Obstacle o{ids[seg.objects.size() + k], seg.loose[k].shape, seg.loose[k].pose};
    if (!partOfKnownObject(o, out.held_out, 0.03) && !handled(seg.loose[k]))
      out.obstacles.push_back(o);
  }
  return out;
}

namespace
{
/// The axis-aligned box round @p o (a box's corners, a cylinder's end discs, a sphere).
Eigen::AlignedBox3d aabb(const ssg::Obstacle& o)
{
  Eigen::AlignedBox3d b;
  const auto& d = o.shape.dimensions;
  if (o.shape.type == ssg::Shape::BOX && d.size() == 3)
  {
    for (int i = 0; i < 8; ++i)
      b.extend(o.pose * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * d[0], (i & 2 ? 0.5 : -0.5) * d[1],
                                        (i & 4 ? 0.5 : -0.5) * d[2]));
  }
  else if (o.shape.type == ssg::Shape::CYLINDER && d.size() == 2)
  {
    const Eigen::Vector3d axis = o.pose.linear().col(2);
    const Eigen::Vector3d r = d[0] * (Eigen::Vector3d::Ones() - axis.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
    for (double e : {-0.5 * d[1], 0.5 * d[1]})
    {
      b.extend(o.center() + e * axis - r);
      b.extend(o.center() + e * axis + r);
    }
  }
  else
  {
    const double r = o.shape.boundingRadius();
    b.extend(o.center() - Eigen::Vector3d::Constant(r));
    b.extend(o.center() + Eigen::Vector3d::Constant(r));
  }
  return b;
}

/// @p box as a BOX obstacle named @p id.
ssg::Obstacle boxOf(const std::string& id, const Eigen::AlignedBox3d& box)
{
  const Eigen::Vector3d s = box.sizes();
  return ssg::Obstacle{id, ssg::Shape{ssg::Shape::BOX, {s.x(), s.y(), s.z()}},
                       Eigen::Isometry3d(Eigen::Translation3d(box.center()))};
}
}  // namespace

bool PerceivedObstacles::update(const std::vector<ssg::Obstacle>& detections,
                                const std::vector<ssg::Obstacle>& map_bodies,
                                const std::vector<ssg::Obstacle>& robot_links,
                                const std::function<bool(const ssg::Obstacle&)>& still_there)
{
  bool changed = false;
  std::set<int> matched;
  for (const auto& d : detections)
  {
    if (nearAny(d.center(), map_bodies, options_.body_margin) || nearAny(d.center(), robot_links, options_.robot_margin))
      continue;
    // the obstacle it is: the nearest whose shape its centre is near, not yet matched
    int id = -1;
    double best = options_.match_margin;
    for (const auto& [k, t] : tracks_)
    {
      const double gap = t.shown.distance(d.center());
      if (!matched.count(k) && gap <= best)
        best = gap, id = k;
    }
    if (id < 0)
      id = next_++;
    matched.insert(id);
    Track& t = tracks_[id];
    t.missed = 0;
    ++t.seen;
    if (!t.counts)
    {
      t.shown = d;
      t.shown.id = "obstacle_" + std::to_string(id);
      if (t.seen >= options_.frames_to_appear)
        t.counts = changed = true;
    }
    else
    {
      // Seen whole or in part (an arm in front of it): what it is, is all that was seen of
      // it. It grows when a frame shows more of it, for frames running (not a glimpse),
      // and never shrinks: a part hidden has not gone.
      const Eigen::AlignedBox3d was = aabb(t.shown), now = aabb(d);
      const Eigen::Vector3d margin = Eigen::Vector3d::Constant(options_.size_tolerance);
      const bool more = !Eigen::AlignedBox3d(was.min() - margin, was.max() + margin).contains(now);
      if (!more)
        t.changed = 0;
      else if (++t.changed >= options_.frames_to_appear)
      {
        t.shown = boxOf(t.shown.id, was.merged(now));
        t.changed = 0;
        changed = true;
      }
    }
  }
  for (auto it = tracks_.begin(); it != tracks_.end();)
  {
    Track& t = it->second;
    if (!matched.count(it->first))
    {
      // (one the octree still holds is hidden, not gone: an arm passing in front of a box
      // just put down hides it before it has been seen often enough to count)
      if (!(still_there && still_there(t.shown)) && ++t.missed >= options_.frames_to_vanish)
      {
        changed = changed || t.counts;
        it = tracks_.erase(it);
        continue;
      }
    }
    ++it;
  }
  return changed;
}

std::vector<ssg::Obstacle> PerceivedObstacles::obstacles() const
{
  std::vector<ssg::Obstacle> out;
  for (const auto& [id, t] : tracks_)
    if (t.counts)
      out.push_back(t.shown);
  return out;
}
}  // namespace ssg_perception
