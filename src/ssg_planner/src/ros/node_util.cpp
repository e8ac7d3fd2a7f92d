#include "ssg_planner/node_util.h"

#include <stdexcept>

namespace ssg
{
World loadWorld(const ros::NodeHandle& pnh)
{
  std::string scene;
  if (!pnh.getParam("scene", scene) || scene.empty())
    throw std::runtime_error("required parameter ~scene (path of the scene file) is not set");
  WorldOptions opts;
  pnh.param<std::string>("robots_dir", opts.robots_dir, "");
  try
  {
    return World::load(scene, opts);
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error(std::string("cannot load the scene: ") + e.what());
  }
}
}  // namespace ssg
