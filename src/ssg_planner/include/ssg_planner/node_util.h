#pragma once
/// @file node_util.h
/// What every SSG node does the same way at start-up.

#include <ros/node_handle.h>

#include <cstdint>

#include "ssg_core/world.h"

namespace ssg
{
/// Loads the World of the private parameters ~scene (required: the scene file) and
/// ~robots_dir (optional). @throws std::runtime_error naming the parameter, or the
/// scene's own error (file, key path, reason).
World loadWorld(const ros::NodeHandle& pnh);

/// Subscriber queue of the messages that change the world (graph, obstacles). Deeper
/// than 1: while a node's callback threads wait for the CPU (a plan running), a later
/// message would push one not yet read out of the queue; a malformed one, refused in
/// turn, would then lose both.
constexpr std::uint32_t WORLD_QUEUE = 10;
}  // namespace ssg
