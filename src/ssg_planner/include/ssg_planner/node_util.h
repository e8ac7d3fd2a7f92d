#pragma once
/// @file node_util.h
/// What every SSG node does the same way at start-up.

#include <ros/node_handle.h>

#include "ssg_core/world.h"

namespace ssg
{
/// Loads the World of the private parameters ~scene (required: the scene file) and
/// ~robots_dir (optional). @throws std::runtime_error naming the parameter, or the
/// scene's own error (file, key path, reason).
World loadWorld(const ros::NodeHandle& pnh);
}  // namespace ssg
