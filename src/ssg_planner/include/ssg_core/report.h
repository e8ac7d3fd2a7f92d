#pragma once
/// @file report.h
/// Plain-text reports of a graph and its sequences, for the command-line tools.

#include <ostream>

#include "ssg_core/sequence.h"
#include "ssg_core/world.h"

namespace ssg
{
/// Writes the nodes and edges of @p graph.
void printGraph(std::ostream& out, const SharedSpaceGraph& graph);
/// Writes what an update changed: edges added, removed and reweighted, arms moved.
void printChanges(std::ostream& out, const SharedSpaceGraph& graph, const GraphChanges& changes);
/// Writes a sequence and its meet points for carrying an object from @p o_init to @p o_goal.
void printSequence(std::ostream& out, const SharedSpaceGraph& graph, const Eigen::Vector3d& o_init,
                   const Eigen::Vector3d& o_goal, const ArmSequence& seq, const std::vector<MeetPoint>& mps);
}  // namespace ssg
