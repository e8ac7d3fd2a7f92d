#include "ssg_perception/perceived_obstacles.h"

#include <cmath>
#include <set>

namespace ssg_perception
{
namespace
{
bool near(const Eigen::Vector3d& p, const std::vector<ssg::Obstacle>& shapes, double margin)
{
  for (const auto& s : shapes)
    if (s.distance(p) <= margin)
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

bool PerceivedObstacles::differs(const ssg::Obstacle& a, const ssg::Obstacle& b) const
{
  if (a.shape.type != b.shape.type || a.shape.dimensions.size() != b.shape.dimensions.size())
    return true;
  for (std::size_t k = 0; k < a.shape.dimensions.size(); ++k)
    if (std::abs(a.shape.dimensions[k] - b.shape.dimensions[k]) > options_.size_tolerance)
      return true;
  return (a.center() - b.center()).norm() > options_.move_tolerance;
}

bool PerceivedObstacles::update(const std::vector<ssg::Obstacle>& detections,
                                const std::vector<ssg::Obstacle>& map_bodies,
                                const std::vector<ssg::Obstacle>& robot_links)
{
  bool changed = false;
  std::set<std::string> present;
  for (const auto& d : detections)
  {
    if (near(d.center(), map_bodies, options_.body_margin) || near(d.center(), robot_links, options_.robot_margin))
      continue;
    present.insert(d.id);
    Track& t = tracks_[d.id];
    t.missed = 0;
    ++t.seen;
    if (!t.counts)
    {
      t.shown = d;
      if (t.seen >= options_.frames_to_appear)
        t.counts = changed = true;
    }
    else if (differs(t.shown, d))
    {
      t.shown = d;
      changed = true;
    }
  }
  for (auto it = tracks_.begin(); it != tracks_.end();)
  {
    Track& t = it->second;
    if (present.count(it->first) == 0)
    {
      t.seen = 0;
      // (one not yet counted goes at once: it has to be seen frames running)
      if (!t.counts || ++t.missed >= options_.frames_to_vanish)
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
