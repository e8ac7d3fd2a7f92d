#pragma once
/// @file manipulation.h
/// The integration layer (thesis Algorithms 1 and 2): object init and goal -> arm sets
/// -> arm sequence -> meet points -> primitive tasks, each leg planned for one arm with
/// priority while the others are obstacles where they stand. Positions in the world
/// frame [m], angles in rad, times in s.

#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ssg_core/arm_planner.h"
#include "ssg_core/collision_world.h"
#include "ssg_core/meet_point_solver.h"
#include "ssg_core/sequence.h"
#include "ssg_core/world.h"

namespace ssg
{
/// Result codes of a manipulation plan (the names match ssg_msgs/ResultCode).
enum class TaskCode
{
  SUCCESS,
  INVALID_INPUT,
  NO_INIT_ARM,
  NO_GOAL_ARM,
  DISCONNECTED,
  UNKNOWN_OBJECT,
  START_IN_COLLISION,
  GOAL_IN_COLLISION,
  NO_IK_SOLUTION,
  TIMED_OUT,
  NO_MEET_POINT,
  CANCELED        ///< ManipulationOptions::motion.canceled said so
};
const char* taskCodeName(TaskCode c);
/// The task code of a motion planning code (they share their names).
TaskCode taskCode(PlanCode c);

/// One arm's motion of a plan.
struct Leg
{
  enum Kind
  {
    TRANSIT,   ///< the gripper is empty
    TRANSFER   ///< the gripper holds the object
  };
  int arm = -1;          ///< index into World::arms()
  Kind kind = TRANSIT;
  /// "pick", "approach", "lift", "to meet point", "receive", "back off", "retreat",
  /// "to goal", "place"; the centralised baseline's "make way" (an arm without a goal
  /// moved by a composite motion, at the same time as the leg it shares it with)
  std::string purpose;
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();  ///< object in the tool frame (TRANSFER)
  double start_time = 0.0;   ///< from the start of the plan [s]
  Trajectory trajectory;     ///< times from the start of the leg
  double planning_ms = 0.0;  ///< time its motion took to plan [ms]
  double end() const { return start_time + trajectory.duration(); }  ///< [s], on the plan's clock
};

struct GraspEvent
{
  enum Kind { GRASP, RELEASE };
  Kind kind = GRASP;
  int arm = -1;
  double time = 0.0;  ///< from the start of the plan [s]
};

struct TaskPlan
{
  std::string task, object;
  TaskCode code = TaskCode::INVALID_INPUT;
  std::string message;
  std::vector<int> sequence;                   ///< arm indices, from the init arm to the goal arm
  std::vector<Eigen::Vector3d> meet_points;    ///< held object's centre at each handoff [m]
  std::vector<Leg> legs;
  std::vector<GraspEvent> events;
  /// Where the plan finds its object, and where it leaves it (put down; where it found
  /// it when the plan failed) [world frame].
  Eigen::Isometry3d object_start = Eigen::Isometry3d::Identity(), object_end = Eigen::Isometry3d::Identity();
  /// [ms]; t_motion includes t_ik (the grasp, lift and place configurations)
  double t_graph = 0, t_sequence = 0, t_meet_points = 0, t_motion = 0, t_ik = 0, t_total = 0;
  bool ok() const { return code == TaskCode::SUCCESS; }
  /// When the last leg to end ends (legs may overlap) [s]; 0 without legs.
  double end() const
  {
    double e = 0.0;
    for (const auto& leg : legs)
      e = std::max(e, leg.end());
    return e;
  }
};

struct ManipulationOptions
{
  PlanOptions motion;
  HandoffOptions handoff;  ///< candidates, clearance, tolerances (the geometry comes from the grasps)
  /// The centralised baseline: every motion planned in the composite joint space of all
  /// the arms of the sequence, the arms without a goal ending where they started; at
  /// each handoff the giver and the receiver move to it together, in one query. The
  /// grasp, lift, meet-point and place configurations are the same as SSG's. Each leg
  /// records its own arm's part of the composite trajectory.
  bool centralized = false;
  /// With centralized and a value above 0: the baseline finds each handoff as a
  /// planner without the shared space graph would, by drawing it (sampleHandoff: this
  /// many solutions, the least joint travel first, from up to 10 000 draws), in place
  /// of the graph's meet-point candidates and the joint solve. For the benchmark.
  int sampled_handoffs = 0;
  /// SSG: legs run at the same time where that is safe. A leg that only moves an arm
  /// starts as soon as its arm is free (an arm home after it backed off) or just in time
  /// (the receiver to where it approaches from, to end as the legs it waits for end);
  /// any other leg when its arm is free and every leg before it that is not such a leg
  /// has ended (the handoffs and the object's moves keep their order). A leg
  /// that would start before the legs planned before it have ended does so only when a
  /// certified space-time check shows that it touches no arm that moves meanwhile, nor
  /// the object where it is then; else it waits for them. Off by default (one arm moves
  /// at a time): the MOVO handoff then runs 21.9 s instead of 32.3, but plans in about
  /// 5.5 ms instead of 2.3 (see the README).
  bool overlap = false;
  /// Where the plan starts, when not from every arm at home with the object where the
  /// World has it: what the execution monitor replans from after a run stopped.
  struct Start
  {
    /// By World arm, its joint positions [rad or m]; the arms not named start at home.
    std::map<std::size_t, std::vector<double>> joints;
    /// The World arm that holds the object, or -1 (the object where the World has it).
    /// The plan then goes on from there: no pick, the sequence from the holder, the
    /// object first lifted straight off what it rests on (when it rests on something).
    int holder = -1;
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();  ///< the object in the holder's tool frame
  };
  Start start;
  /// When set, called as the plan enters each stage, with its name: "arm sequence",
  /// "pick by <arm>" (or "carry by <arm>" from a Start with a holder), "handoff <giver> ->
  /// <receiver>", "place by <arm>" (and planTasks
  /// "task <name>" before each task's).
  std::function<void(const std::string& stage)> progress;
};

/// Plans the tasks of a World's scene: builds the collision world from the scene (arms
/// at home, bodies, objects) and plans one task at a time from there.
class ManipulationPlanner
{
public:
  /// @p link_padding grows the robot links for planning [m], so that motions checked
  /// at a coarser PlanOptions::resolution stay clear of the true shapes in between
  /// (measured: 1 cm with 0.015 rad plans the MOVO handoff 1.6 times faster, but grasps
  /// near tables fail; 0 by default).
  explicit ManipulationPlanner(const World& world, double link_padding = 0.0);
  ~ManipulationPlanner();

  /// Brings the collision world up to the World as it is now: each robot's base where
  /// the graph has it, the graph's obstacles in place of those it had, the objects where
  /// the World has them. What a node does when the graph or the obstacles change: the
  /// same plans as a planner built anew, for a small part of the time (see the README).
  void update();

  /// Plans carrying @p object to @p goal (world frame). The collision world is put back
  /// as it was after each plan. Along the graph's arm sequence; when one of its arms
  /// cannot pick the object, place it or carry it to the goal, or two cannot hand it
  /// over, along the shortest sequence without that (up to 3 more; the message then
  /// says what failed).
  TaskPlan plan(const std::string& object, const Eigen::Isometry3d& goal, const ManipulationOptions& options);

  /// Plans one arm's motion of a leg: World arm @p arm from @p start to @p goal, in the
  /// state collisionWorld() is in then (the other arms, the held object, the allowed
  /// contacts). A node sets one to have the legs planned elsewhere (by the arms'
  /// planner nodes); by default they are planned here, by ArmPlanner.
  using MotionPlanner = std::function<PlanResult(std::size_t arm, const std::vector<double>& start,
                                                 const std::vector<double>& goal, const PlanOptions& options)>;
  void setMotionPlanner(MotionPlanner planner) { motion_ = std::move(planner); }

  CollisionWorld& collisionWorld() { return *collision_; }
  const CollisionWorld& collisionWorld() const { return *collision_; }
  /// The allowed contacts as built (CollisionWorld::allowedBeyond tells what a plan added).
  const CollisionWorld::AllowedSnapshot& builtAllowed() const { return allowed_; }
  /// Puts the collision world back as built (after using it directly).
  void restore() { reset(); }
  /// The collision-world index of World arm @p i.
  int collisionArm(std::size_t i) const { return collision_arm_.at(i); }
  /// Approach axis of World arm @p i in its tool frame.
  const Eigen::Vector3d& approachAxis(std::size_t i) const { return approach_.at(i); }
  const std::vector<double>& home(std::size_t i) const { return home_.at(i); }
  /// How far behind World arm @p i's tool point, along its approach axis, its gripper's
  /// palm begins [m]: an object deeper than that from its axis is held off the axis.
  double palmGap(std::size_t i) const { return palm_gap_.at(i); }
  /// How far ahead of World arm @p a's tool point, along its approach axis, an object of
  /// @p shape held as @p tool_in_object (the tool in the object frame, the object on
  /// its axis) must be so that it touches none of the gripper's links as they stand (the
  /// open fingers, the palm), from @p at_least on, in 2 mm steps to 10 cm more [m]; at
  /// least when nothing clears it. Cached per arm, shape and grasp.
  double clearOfGripper(std::size_t a, const Shape& shape, const Eigen::Isometry3d& tool_in_object,
                        double at_least) const;
  const World& world() const { return world_; }

private:
  class Task;  // one plan along one sequence (manipulation_task.cpp)
  /// plan() along the shortest sequence @p without, naming in @p blocked what failed
  /// that another sequence may avoid (the arm that could not pick or place, the handoff).
  TaskPlan planAlong(const std::string& object, const Eigen::Isometry3d& goal, const ManipulationOptions& options,
                     const SequenceExclusions& without, SequenceExclusions& blocked);
  /// ManipulationOptions::overlap on a plan planned one arm at a time: moves its legs'
  /// start times and its events earlier (see there).
  void overlapLegs(TaskPlan& tp);
  void build();
  /// Where scene robot @p r's base is, by the graph (a mobile base may have moved).
  Eigen::Isometry3d basePose(std::size_t r) const;
  /// The graph's obstacles in the collision world, in place of those it had.
  void placeObstacles();
  /// Puts the collision world back as built: arms home, objects where the World has
  /// them, the allowed pairs as they were.
  void reset();

  const World& world_;
  double padding_;
  std::unique_ptr<CollisionWorld> collision_;
  std::vector<int> collision_arm_;
  std::vector<int> collision_robot_;  // per scene robot, -1 for one without arms
  std::vector<std::vector<double>> home_;
  std::vector<Eigen::Vector3d> approach_;
  std::vector<double> palm_gap_;
  mutable std::map<std::vector<double>, double> clear_of_gripper_;  // clearOfGripper's, by arm, shape, grasp
  CollisionWorld::AllowedSnapshot allowed_;
  MotionPlanner motion_;
};

/// Plans @p tasks in order, each in the world the plans before it leave: the objects that
/// they moved where they put them down (as World::apply of MOVE_OBJECT would), the arms
/// home. The World's objects are put back where they were afterwards (also when planning
/// throws). @p planner must plan @p world (else std::invalid_argument). Each plan's task
/// is the task's name.
std::vector<TaskPlan> planTasks(World& world, ManipulationPlanner& planner, const std::vector<TaskSpec>& tasks,
                                const ManipulationOptions& options);

/// When several tasks run: the start of each task's plan [s] on one clock.
struct Schedule
{
  std::vector<double> offsets;   ///< per plan, from the start of the first [s]
  std::vector<bool> concurrent;  ///< per plan: runs at the same time as an earlier one
};

/// Schedules task plans (thesis Fig. 3.5, Scheme 2), as planTasks plans them: a plan
/// whose robots and object share none with the plans already placed runs from time 0
/// when a certified space-time check shows that its arms (and held object) never touch
/// theirs, nor their objects where they are then (where they were found, until taken;
/// where they were put down, after), nor theirs its object; else it starts when they
/// have all ended. The check (the one
/// ManipulationOptions::overlap uses; see schedule.cpp) takes spans of at most @p dt
/// [s], halved where the parts' distance and how far they may move need it. Failed
/// plans are skipped (offset 0, not concurrent).
Schedule scheduleTasks(ManipulationPlanner& planner, const std::vector<TaskPlan>& plans, double dt = 0.1);

/// The plan as the JSON of `ssg_plan --json` (schema in the README).
std::string planJson(const World& world, const ManipulationPlanner& planner, const std::vector<TaskPlan>& plans,
                     const std::vector<Eigen::Isometry3d>& goals, const Schedule& schedule);
}  // namespace ssg
