// The perception node as a nodelet (ssg_perception/PerceptionNodelet), for a manager that
// also holds the camera's driver: the clouds then come without a copy.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <exception>
#include <memory>

#include "ssg_perception/perception_node.h"

namespace ssg_perception
{
class PerceptionNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<PerceptionNode>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("perception: %s", e.what());
      throw;  // (the manager reports the load failed)
    }
  }

  std::unique_ptr<PerceptionNode> node_;
};
}  // namespace ssg_perception

PLUGINLIB_EXPORT_CLASS(ssg_perception::PerceptionNodelet, nodelet::Nodelet)
