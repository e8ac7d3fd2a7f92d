#pragma once
// What the simulator's gtests share: the scenes of config/scenes, loaded once each.
#include <map>
#include <string>

#include "ssg_core/world.h"

namespace ssg_sim_test
{
inline std::string scene(const std::string& name)
{
  return std::string(SSG_TOP) + "/config/scenes/" + name + ".yaml";
}

/// The world of config/scenes/<name>.yaml, loaded at the first call.
inline const ssg::World& world(const std::string& name)
{
  static std::map<std::string, ssg::World> worlds;
  auto it = worlds.find(name);
  if (it == worlds.end())
  {
    ssg::WorldOptions o;
    o.robots_dir = std::string(SSG_TOP) + "/config/robots";
    it = worlds.emplace(name, ssg::World::load(scene(name), o)).first;
  }
  return it->second;
}
}  // namespace ssg_sim_test
