#pragma once
/// @file plan_check.h
/// An independent re-check of a manipulation plan, as a test or a user makes it: the
/// plan is replayed in a freshly built collision world of the scene (the true shapes,
/// no padding), by none of the planner's own motion checks. Every arm follows its legs
/// in time (legs of different arms may overlap, as the centralised baseline's do), each
/// configuration within the limits, each step within the velocity limits, each arm
/// starting each leg where it is, and the configurations in between checked for contact
/// every `resolution` rad; the held object moves with the gripper that holds it, is at
/// each meet point when it changes hands and at the goal when it is put down, and the
/// gripper that takes it is at it. A gripper touches the object only from the start of
/// its arm's last leg before the grasp to the end of its first leg after the release, and
/// another arm's gripper only while both may touch the object (at a handoff).

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "ssg_core/manipulation.h"

namespace ssg
{
struct PlanCheckOptions
{
  double resolution = 0.005;         ///< largest joint step between configurations checked [rad]
  double limit_tolerance = 1e-9;     ///< joint limits, and where a leg starts [rad]
  double velocity_tolerance = 1e-6;  ///< above the velocity limits, relative
  double object_tolerance = 0.01;    ///< the object to each meet point and to the goal [m]
  double grasp_reach = 0.05;         ///< the tool point to the object it takes, at most [m]
  /// Called with the replay's collision world before the replay (the obstacles as
  /// voxels, say), or empty.
  std::function<void(CollisionWorld&)> prepare;
};

/// What is wrong with @p plan (a successful plan of @p world's scene carrying its object
/// to @p goal), one readable line each, naming the leg and the time; empty when sound.
/// A plan whose object is "" has only arm motions (transit legs) to check.
std::vector<std::string> checkPlan(const World& world, const TaskPlan& plan, const Eigen::Isometry3d& goal,
                                   const PlanCheckOptions& options = PlanCheckOptions());

/// Several plans replayed together on one clock, plan i from @p starts [i] [s] on (as
/// scheduleTasks or a plan file's "start_time" has them), each carrying its object to
/// @p goals [i]: every arm of every plan where its plan has it, each object where the
/// scene has it until it is taken, then in its gripper, then where it was put down (a
/// later plan's arms must keep clear of it there). What is wrong with each plan, as
/// checkPlan says it (checkPlan is this with one plan from 0). An arm in two legs at
/// once, or taking an object while it holds another, is named and ends the replay there
/// (where the arm is, or what it holds, is then not one thing).
std::vector<std::vector<std::string>> checkPlans(const World& world, const std::vector<TaskPlan>& plans,
                                                 const std::vector<Eigen::Isometry3d>& goals,
                                                 const std::vector<double>& starts,
                                                 const PlanCheckOptions& options = PlanCheckOptions());

/// The grasp and release events of a plan that does not carry them (read from a plan
/// file or a message): an arm takes the object when its leg before its first transfer
/// leg ends (its approach; else when that transfer leg starts), and the arm that held it
/// lets go then; the last holder lets go when its last transfer leg ends. These are the
/// times ManipulationPlanner records.
std::vector<GraspEvent> eventsFromLegs(const TaskPlan& plan);

/// A task of a plan file, with the goal it was planned for.
struct PlanFileTask
{
  TaskPlan plan;
  Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
  double start_time = 0.0;  ///< when the task starts, on the plan's clock [s] ("start_time"; 0 when absent)
};

/// The tasks of a plan file in the JSON of `ssg_plan --json` (the README gives its
/// fields; a leg may name its "joint_names", in any order, as the URDF's or as
/// "<robot>/<joint>"), as plans of @p world's arms
/// with the events of eventsFromLegs(). Only the fields a check needs are read; a task
/// whose "object" is "" (arm motions only) needs no "goal".
/// @throws std::runtime_error naming the file and the key that is missing or wrong.
std::vector<PlanFileTask> readPlanFile(const World& world, const std::string& file);
}  // namespace ssg
