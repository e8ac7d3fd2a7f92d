#include "ssg_core/world.h"

#include <algorithm>
#include <map>

#include "stopwatch.h"

namespace ssg
{
GraphOptions graphOptions(const GraphSpec& spec)
{
  GraphOptions o;
  o.reach_model = spec.reach_model == GraphSpec::VOLUME ? ReachModel::VOLUME : ReachModel::SPHERE;
  o.weight = spec.weight == GraphSpec::HOPS             ? WeightMode::HOPS
             : spec.weight == GraphSpec::OBSTACLE_COUNT ? WeightMode::OBSTACLE_COUNT
                                                        : WeightMode::OBSTACLE_VOLUME;
  o.volume_gain = spec.volume_gain;
  return o;
}

SearchMethod World::searchMethod() const
{
  return scene_.graph.weight == GraphSpec::HOPS ? SearchMethod::BFS : SearchMethod::DIJKSTRA;
}

Eigen::Isometry3d World::armPose(std::size_t i, const Eigen::Isometry3d& base_pose) const
{
  return base_pose * arms_.at(i).root_in_base;
}

std::vector<std::size_t> World::armsOf(std::size_t robot) const
{
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < arms_.size(); ++i)
    if (arms_[i].robot == robot)
      out.push_back(i);
  return out;
}

GraphChanges World::moveBase(std::size_t robot, const Eigen::Isometry3d& base_pose)
{
  std::vector<std::pair<int, Eigen::Isometry3d>> moves;
  for (std::size_t a : armsOf(robot))
    moves.emplace_back(graph_.find(arms_[a].id), armPose(a, base_pose));
  return graph_.setBasePoses(moves);
}

GraphChanges World::apply(const DisturbanceSpec& d)
{
  switch (d.action)
  {
    case DisturbanceSpec::MOVE_BASE:
      for (std::size_t r = 0; r < scene_.robots.size(); ++r)
        if (scene_.robots[r].name == d.target)
          return moveBase(r, d.pose);
      throw SceneError("no robot '" + d.target + "'");
    case DisturbanceSpec::MOVE_OBJECT:
      object_poses_.at(d.target) = d.pose;
      return {};
    case DisturbanceSpec::ADD_OBSTACLE:
      obstacles_.push_back(Obstacle{d.body->name, d.body->shape, d.body->pose});
      return graph_.setObstacles(obstacles_);
    case DisturbanceSpec::REMOVE_OBSTACLE:
      obstacles_.erase(std::remove_if(obstacles_.begin(), obstacles_.end(),
                                      [&](const Obstacle& o) { return o.id == d.target; }),
                       obstacles_.end());
      return graph_.setObstacles(obstacles_);
  }
  return {};
}

const Eigen::Isometry3d& World::objectPose(const std::string& object) const
{
  auto it = object_poses_.find(object);
  if (it == object_poses_.end())
    throw SceneError("no object '" + object + "'");
  return it->second;
}

void World::setObjectPose(const std::string& object, const Eigen::Isometry3d& pose)
{
  auto it = object_poses_.find(object);
  if (it == object_poses_.end())
    throw SceneError("no object '" + object + "'");
  it->second = pose;
}

World World::load(const std::string& scene_file, const WorldOptions& options)
{
  World w;
  w.scene_ = loadScene(scene_file, options.robots_dir);
  const Scene& s = w.scene_;
  const std::string robots_dir = robotsDirFor(scene_file, options.robots_dir);
  w.graph_ = SharedSpaceGraph(graphOptions(s.graph));
  auto fail = [&](const std::string& path, const std::string& why) {
    throw SceneError(s.file + ": " + path + ": " + why);
  };

  std::map<std::string, std::shared_ptr<const RobotModel>> models;  // by model + args
  for (std::size_t r = 0; r < s.robots.size(); ++r)
  {
    const RobotSpec& rs = s.robots[r];
    const std::string rp = "robots[" + std::to_string(r) + "]";
    std::string key = rs.model;
    for (const auto& [k, v] : rs.args)
      key += "|" + k + "=" + v;
    auto& model = models[key];
    if (!model)
    {
      try
      {
        model = std::make_shared<RobotModel>(expandXacro(robots_dir + "/" + rs.model + ".urdf.xacro", rs.args));
      }
      catch (const ModelError& e)
      {
        fail(rp + ".model", std::string("cannot load model '") + rs.model + "': " + e.what());
      }
    }
    for (const auto& [joint, value] : rs.joints)
      if (!model->hasJoint(joint))
        fail(rp + ".joints." + joint, "model '" + rs.model + "' has no joint '" + joint + "'");
    for (std::size_t a = 0; a < rs.arms.size(); ++a)
    {
      const ArmSpec& as = rs.arms[a];
      const std::string ap = rp + ".arms[" + std::to_string(a) + "]";
      if (!model->hasLink(as.root))
        fail(ap + ".root", "model '" + rs.model + "' has no link '" + as.root + "'");
      if (!model->hasLink(as.tip))
        fail(ap + ".tip", "model '" + rs.model + "' has no link '" + as.tip + "'");
      WorldArm wa;
      wa.id = rs.name + "/" + as.name;
      wa.robot = r;
      wa.arm = a;
      wa.model = model;
      try
      {
        wa.chain = std::make_shared<ArmModel>(model->arm(as.root, as.tip));
      }
      catch (const ModelError& e)
      {
        fail(ap + ".tip", e.what());
      }
      if (!as.home.empty())
      {
        if (as.home.size() != wa.chain->dof())
          fail(ap + ".home", "expected " + std::to_string(wa.chain->dof()) + " values (one per joint from " +
                                 as.root + " to " + as.tip + "), got " + std::to_string(as.home.size()));
        for (std::size_t j = 0; j < as.home.size(); ++j)
        {
          const auto& l = wa.chain->limits()[j];
          if (!l.continuous && (as.home[j] < l.lower || as.home[j] > l.upper))
            fail(ap + ".home[" + std::to_string(j) + "]", "value " + std::to_string(as.home[j]) +
                                                             " is outside the limits of " + wa.chain->jointNames()[j] +
                                                             " [" + std::to_string(l.lower) + ", " +
                                                             std::to_string(l.upper) + "]");
        }
      }
      wa.root_in_base = model->linkPose(as.root, rs.joints);
      wa.sphere = reachSphere(*wa.chain);
      if (s.graph.reach_model == GraphSpec::VOLUME)
      {
        ReachVolumeOptions vo;
        vo.voxel_size = s.graph.voxel_size;
        vo.samples = s.graph.samples;
        vo.cache_dir = options.cache_dir;
        wa.volume = reachVolume(*wa.chain, model->urdf(), vo);
      }
      ArmDescription d;
      d.id = wa.id;
      d.robot = rs.name;
      d.arm = as.name;
      d.mobile = rs.mobile;
      d.base_pose = rs.base_pose * wa.root_in_base;
      d.sphere = wa.sphere;
      d.volume = wa.volume;
      w.graph_.addArm(d);
      w.arms_.push_back(std::move(wa));
    }
  }
  w.obstacles_ = s.obstacles();
  for (const auto& o : s.objects)
    w.object_poses_[o.name] = o.pose;
  const auto t0 = Clock::now();
  w.graph_.setObstacles(w.obstacles_);
  w.graph_.build();
  w.graph_build_ms_ = ms(t0, Clock::now());
  return w;
}
}  // namespace ssg
