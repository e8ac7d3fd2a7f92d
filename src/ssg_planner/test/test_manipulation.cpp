// The integration layer end to end on the thesis scenes, with every plan re-checked
// here: each leg continuous and within the limits, collision-free at fine steps with the
// other arms where the plan has them, legs joined, the object handed over where the plan
// says and put within 1 cm of its goal.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "../bench/row_scenes.h"
#include "../bench/voxelize.h"
#include "ssg_core/manipulation.h"
#include "ssg_core/plan_check.h"
#include "test_helpers.h"

namespace
{
ssg::World load(const std::string& name)
{
  ssg::WorldOptions o;
  o.cache_dir = ssg_test::tempDir() + "/reach";
  return ssg::World::load(ssg_test::scenesDir() + "/" + name + ".yaml", o);
}

/// The text of the file at @p path.
std::string readText(const std::string& path)
{
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A scene given as @p text, written to the test's folder as @p name, its robot models
/// from @p robots_dir.
ssg::World loadText(const std::string& name, const std::string& text,
                    const std::string& robots_dir = ssg_test::robotsDir())
{
  ssg::WorldOptions o;
  o.robots_dir = robots_dir;
  o.cache_dir = ssg_test::tempDir() + "/reach";
  return ssg::World::load(ssg_test::writeFile(name, text), o);
}

/// Scene @p scene of config/scenes with each text of @p swaps put in place of another
/// (each must be there), written as @p name.
ssg::World loadVariant(const std::string& scene, const std::string& name,
                       const std::vector<std::pair<std::string, std::string>>& swaps)
{
  std::string text = readText(ssg_test::scenesDir() + "/" + scene + ".yaml");
  for (const auto& [from, to] : swaps)
  {
    const auto at = text.find(from);
    if (at == std::string::npos)
      ADD_FAILURE() << "not in " << scene << ": " << from;
    else
      text.replace(at, from.size(), to);
  }
  return loadText(name, text);
}

/// Replays @p tp in a fresh collision world of the scene (with @p voxels, those in place
/// of its obstacles) and checks it (ssg::checkPlan); SSG's legs follow each other (with
/// @p overlapped, each arm's).
void expectSoundPlan(const ssg::World& world, const ssg::TaskPlan& tp, const Eigen::Isometry3d& goal,
                     std::shared_ptr<const octomap::OcTree> voxels = nullptr, bool overlapped = false)
{
  ssg::PlanCheckOptions o;
  if (voxels)
    o.prepare = [&](ssg::CollisionWorld& cw) { ssg_bench::useVoxels(cw, world.graph().obstacles(), voxels); };
  for (const auto& problem : ssg::checkPlan(world, tp, goal, o))
    ADD_FAILURE() << problem;
  std::map<int, double> last_end;  // per arm, or all in -1
  for (const auto& leg : tp.legs)
  {
    double& end = last_end[overlapped ? leg.arm : -1];
    EXPECT_GE(leg.start_time, end - 1e-9) << "legs overlap in time: " << leg.purpose;
    end = leg.end();
  }
}

/// Plans task @p task of @p world with every motion by RRT* (@p time_limit s each), seeds
/// 1 and 2, and checks each plan.
void expectRrtStarPlans(const ssg::World& world, std::size_t task, double time_limit)
{
  ssg::ManipulationPlanner planner(world);
  const auto& t = world.scene().tasks.at(task);
  for (std::uint64_t seed = 1; seed <= 2; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.planner = ssg::PlanOptions::RRT_STAR;
    o.motion.time_limit = time_limit;
    const ssg::TaskPlan tp = planner.plan(t.object, t.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    expectSoundPlan(world, tp, t.goal);
  }
}

std::vector<std::string> ids(const ssg::World& w, const std::vector<int>& v)
{
  std::vector<std::string> out;
  for (int i : v)
    out.push_back(w.arms()[i].id);
  return out;
}

/// Every transfer leg's hand holds the box (full sizes d) across two of its side faces,
/// its near side no further back than the palm.
void expectBoxHeldInFrontOfThePalm(const ssg::ManipulationPlanner& planner, const ssg::TaskPlan& tp,
                                   const std::vector<double>& d)
{
  for (const auto& leg : tp.legs)
  {
    if (leg.kind != ssg::Leg::TRANSFER)
      continue;
    const auto arm = static_cast<std::size_t>(leg.arm);
    const Eigen::Vector3d approach = planner.approachAxis(arm);
    const Eigen::Vector3d dir = leg.grasp.linear().transpose() * approach;  // in the box's frame
    EXPECT_GT(std::max(std::abs(dir.x()), std::abs(dir.y())), 1.0 - 1e-6) << leg.purpose;
    const double half_depth = 0.5 * (std::abs(dir.x()) * d[0] + std::abs(dir.y()) * d[1]);
    const double ahead = leg.grasp.translation().dot(approach);  // the box's centre, ahead of the tool point
    EXPECT_GE(ahead - half_depth, -planner.palmGap(arm) - 1e-3) << leg.purpose;
  }
}
/// @p task of @p world, where the graph's sequence is @p first (whose plan fails),
/// planned along @p then instead, the message saying @p why; the plan replayed.
void expectPlannedAlongTheNext(const ssg::World& world, const ssg::TaskSpec& task, const ssg::ManipulationOptions& o,
                               const std::vector<std::string>& first, const std::vector<std::string>& then,
                               const std::string& why)
{
  const auto graphs = ssg::shortestSequence(world.graph(), world.objectPose(task.object).translation(),
                                            task.goal.translation(), world.searchMethod());
  ASSERT_EQ(ids(world, graphs.arms), first);
  ssg::ManipulationPlanner planner(world);
  const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
  ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
  EXPECT_EQ(ids(world, tp.sequence), then);
  EXPECT_NE(tp.message.find(why), std::string::npos) << tp.message;
  expectSoundPlan(world, tp, task.goal);
}

/// A centralised plan's one handoff: the giver and the receiver move to it in one
/// composite motion (one start, one clock), replayed together point by point and
/// halfway between, touching nothing they may not; at the end the object is at the
/// meet point.
void expectCompositeHandoff(const ssg::World& world, const ssg::TaskPlan& tp)
{
  const ssg::Leg *give = nullptr, *take = nullptr;
  for (const auto& leg : tp.legs)
  {
    if (leg.purpose == "to meet point")
      give = &leg;
    if (leg.purpose == "receive")
      take = &leg;
  }
  ASSERT_TRUE(give && take);
  // One composite motion: one start, one clock.
  EXPECT_EQ(give->start_time, take->start_time);
  ASSERT_EQ(give->trajectory.t, take->trajectory.t);
  // Replayed together, point by point and halfway between, the two arms (the giver
  // holding the object) touch nothing they may not; at the end the object is at the
  // meet point.
  ssg::ManipulationPlanner replay(world);
  ssg::CollisionWorld& cw = replay.collisionWorld();
  const int ga = replay.collisionArm(give->arm), ta = replay.collisionArm(take->arm);
  cw.removeObject(tp.object);
  cw.attach(ga, tp.object, world.scene().object(tp.object)->shape, give->grasp);
  for (const auto& g : cw.gripperOwners(ga))
    cw.allow(g, "object/" + tp.object);
  cw.allowGrippers(ga, ta);
  for (const auto& g : cw.gripperOwners(ta))
    cw.allow(g, "object/" + tp.object);  // the receiver closes on it at the end
  const auto& qa = give->trajectory.q;
  const auto& qb = take->trajectory.q;
  for (std::size_t k = 0; k < qa.size(); ++k)
    for (const double f : {0.0, 0.5})
    {
      if (k + 1 == qa.size() && f > 0.0)
        continue;
      auto mix = [&](const std::vector<std::vector<double>>& q) {
        auto x = q[k];
        if (f > 0.0)
          for (std::size_t j = 0; j < x.size(); ++j)
            x[j] += f * (q[k + 1][j] - q[k][j]);
        return x;
      };
      cw.setConfiguration(ga, mix(qa));
      cw.setConfiguration(ta, mix(qb));
      ASSERT_FALSE(cw.inCollision(ga, cw.configuration(ga))) << "point " << k << " + " << f;
      ASSERT_FALSE(cw.inCollision(ta, cw.configuration(ta))) << "point " << k << " + " << f;
    }
  ASSERT_EQ(tp.meet_points.size(), 1u);
  const Eigen::Isometry3d object = cw.toolPose(ga, qa.back()) * give->grasp;
  EXPECT_LT((object.translation() - tp.meet_points[0]).norm(), 0.01);
}

}  // namespace

TEST(MeetPoints, EquallyClearCandidatesNearTheReceiverComeFirst)
{
  // An empty world: every candidate is as clear as the others (the cap).
  const ssg::CollisionWorld world;
  const Eigen::Vector3d a(0, 0, 1), b(1, 0, 1), centre(0.5, 0, 1);
  const auto plain = ssg::meetPointCandidates(world, a, 0.8, b, 0.8, 200);
  ASSERT_GT(plain.size(), 100u);
  EXPECT_LT((plain[0] - centre).norm(), 1e-9);  // the graph's candidate first
  const Eigen::Vector3d receiver(0.8, 0.3, 0.6);  // off the disc, beside and below its centre
  const auto toward = ssg::meetPointCandidates(world, a, 0.8, b, 0.8, 200, false, &receiver);
  ASSERT_EQ(toward.size(), plain.size());
  EXPECT_LT((toward[0] - centre).norm(), 1e-9);
  // In order of the way from the centre to the point and on to the receiver's gripper.
  const auto way = [&](const Eigen::Vector3d& p) { return (p - centre).norm() + (p - receiver).norm(); };
  for (std::size_t i = 1; i < toward.size(); ++i)
    EXPECT_LE(way(toward[i - 1]), way(toward[i]) + 1e-9) << "candidate " << i;
  EXPECT_GT(toward[1].y(), 0.0);  // the next one leans towards the receiver
  EXPECT_LT(toward[1].z(), 1.0);
  // The centre weighed 0 (planar arms): nearest the receiver's gripper first.
  const auto nearest = ssg::meetPointCandidates(world, a, 0.8, b, 0.8, 200, false, &receiver, 0.0);
  ASSERT_EQ(nearest.size(), plain.size());
  EXPECT_GT((nearest[0] - centre).norm(), 0.1);
  for (std::size_t i = 1; i < nearest.size(); ++i)
    EXPECT_LE((nearest[i - 1] - receiver).norm(), (nearest[i] - receiver).norm() + 1e-9) << "candidate " << i;
}

TEST(Manipulation, MovoHandoffOverOneHundredSeeds)
{
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  int ok = 0, approaches = 0, back_offs = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed)
  {
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.time_limit = 5.0;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    if (!tp.ok())
    {
      ADD_FAILURE() << "seed " << seed << ": " << ssg::taskCodeName(tp.code) << ": " << tp.message;
      continue;
    }
    ++ok;
    for (std::size_t k = 0; k + 1 < tp.legs.size(); ++k)
    {
      approaches += tp.legs[k + 1].purpose == "approach";
      back_offs += tp.legs[k].purpose == "back off";
    }
    EXPECT_EQ(ids(world, tp.sequence), (std::vector<std::string>{"movo/left", "movo/right"}));
    ASSERT_EQ(tp.meet_points.size(), 1u);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expectSoundPlan(world, tp, task.goal);
  }
  EXPECT_GE(ok, 98);
  // Grippers come onto the object and leave it in straight moves (the pick and the
  // handoff; the two ways home): measured 200 approaches and 197 back offs of 200.
  EXPECT_GE(approaches, 190);
  EXPECT_GE(back_offs, 140);
}

TEST(Manipulation, MovoHandoffAmongVoxels)
{
  // The tables as a depth map would give them: 2 cm voxels of an octree.
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  const auto voxels = ssg_bench::voxelize(world.graph().obstacles(), 0.02);
  ssg_bench::useVoxels(planner.collisionWorld(), world.graph().obstacles(), voxels);
  const auto& task = world.scene().tasks.at(0);
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.time_limit = 5.0;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << "seed " << seed << ": " << ssg::taskCodeName(tp.code) << ": " << tp.message;
    SCOPED_TRACE("seed " + std::to_string(seed));
    expectSoundPlan(world, tp, task.goal, voxels);
  }
  // The object stands on the voxels: grown by 5 mm, it touches them (the lift and the
  // place are allowed to).
  ssg::Shape grown = world.scene().object(task.object)->shape;
  for (double& d : grown.dimensions)
    d += 0.005;
  const auto touches = planner.collisionWorld().shapeContacts(grown, world.objectPose(task.object), false);
  EXPECT_NE(std::find(touches.begin(), touches.end(), "octree"), touches.end());
}

TEST(Manipulation, CentralizedBaselineMovesGiverAndReceiverTogether)
{
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.time_limit = 5.0;
    o.centralized = true;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    expectCompositeHandoff(world, tp);
    for (const auto& problem : ssg::checkPlan(world, tp, task.goal))
      ADD_FAILURE() << problem;
  }
}

TEST(Manipulation, CentralizedPlansRunAsPlanned)
{
  // A composite motion may move an arm without a goal out of the way and back: that arm
  // has a "make way" leg at the same time (before, its motion was left out, and the
  // plan run as written had the cereal's picking arm hit the other forearm, and fanuc_a
  // retreat through the soup can that fanuc_b holds).
  struct Case
  {
    std::string scene;
    std::size_t task;
    std::uint64_t seed;
  };
  for (const Case& c : {Case{"movo_three_tables", 1, 2}, Case{"grocery_four_arms", 0, 7}})
  {
    SCOPED_TRACE(c.scene);
    const ssg::World world = load(c.scene);
    ssg::ManipulationPlanner planner(world);
    const auto& task = world.scene().tasks.at(c.task);
    ssg::ManipulationOptions o;
    o.motion.seed = c.seed;
    o.centralized = true;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    EXPECT_TRUE(std::any_of(tp.legs.begin(), tp.legs.end(), [](const ssg::Leg& l) { return l.purpose == "make way"; }));
    for (const auto& problem : ssg::checkPlan(world, tp, task.goal))
      ADD_FAILURE() << problem;
  }
}

TEST(Manipulation, SampledBaselineFindsItsOwnHandoff)
{
  // The baseline without the graph's meet points draws its handoffs: sound composite
  // motions to them, each handoff elsewhere than SSG's (drawn, not the graph's
  // candidate), found in the meet-point stage.
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  int elsewhere = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.time_limit = 5.0;
    const ssg::TaskPlan ssg_plan = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(ssg_plan.ok()) << ssg_plan.message;
    o.centralized = true;
    o.sampled_handoffs = 1;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    expectCompositeHandoff(world, tp);
    for (const auto& problem : ssg::checkPlan(world, tp, task.goal))
      ADD_FAILURE() << problem;
    ASSERT_EQ(tp.meet_points.size(), 1u);
    elsewhere += (tp.meet_points[0] - ssg_plan.meet_points.at(0)).norm() > 0.05;
    EXPECT_GT(tp.t_meet_points, 0.0);
  }
  EXPECT_GE(elsewhere, 4);
}

TEST(MeetPoints, DrawnHandoffsHoldTheRelativeTransform)
{
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  ssg::CollisionWorld& cw = planner.collisionWorld();
  const int giver = planner.collisionArm(0), receiver = planner.collisionArm(1);
  ssg::HandoffOptions o;
  o.receiver_in_giver = Eigen::Translation3d(0, 0, 0.12) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
  const std::vector<double> qa0 = cw.configuration(giver), qb0 = cw.configuration(receiver);
  const ssg::Handoff h = ssg::sampleHandoff(cw, giver, receiver, o, 3, 5000);
  ASSERT_TRUE(h.ok) << h.why();
  ASSERT_EQ(h.solutions.size(), 3u);
  EXPECT_EQ(cw.configuration(giver), qa0);  // the arms put back
  EXPECT_EQ(cw.configuration(receiver), qb0);
  for (std::size_t i = 0; i < h.solutions.size(); ++i)
  {
    const auto& sol = h.solutions[i];
    if (i > 0)
    {
      EXPECT_LE(h.solutions[i - 1].travel, sol.travel);  // least travel first
    }
    const Eigen::Isometry3d want = cw.toolPose(giver, sol.giver_q) * o.receiver_in_giver;
    const Eigen::Isometry3d got = cw.toolPose(receiver, sol.receiver_q);
    EXPECT_LT((want.translation() - got.translation()).norm(), o.position_tolerance + 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle(), o.angle_tolerance + 1e-9);
    EXPECT_GE(sol.clearance, o.min_clearance);
    const auto hands = cw.allowGrippers(giver, receiver);
    cw.setConfiguration(receiver, sol.receiver_q);
    EXPECT_FALSE(cw.inCollision(giver, sol.giver_q));
    cw.setConfiguration(giver, sol.giver_q);
    EXPECT_FALSE(cw.inCollision(receiver, sol.receiver_q));
    cw.setConfiguration(giver, qa0);
    cw.setConfiguration(receiver, qb0);
    cw.revokeAllowed(hands);
  }
  // Out of draws: no handoff, and the draws counted.
  const ssg::Handoff none = ssg::sampleHandoff(cw, giver, receiver, o, 1, 0);
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.tried, 0);
}

TEST(Manipulation, SixArmRingFollowsTheGraph)
{
  const ssg::World world = load("planar_6arm");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  const auto predicted = ssg::shortestSequence(world.graph(), world.objectPose(task.object).translation(),
                                               task.goal.translation(), world.searchMethod());
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    EXPECT_EQ(tp.sequence, predicted.arms);
    EXPECT_EQ(ids(world, tp.sequence), (std::vector<std::string>{"r1/arm", "r6/arm", "r5/arm"}));
    expectSoundPlan(world, tp, task.goal);
  }
}

TEST(Manipulation, GroceryThroughThreeArms)
{
  const ssg::World world = load("grocery_four_arms");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  ssg::ManipulationOptions o;
  const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
  ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
  EXPECT_EQ(ids(world, tp.sequence), (std::vector<std::string>{"fanuc_a/arm", "fanuc_b/arm", "movo/right"}));
  EXPECT_EQ(tp.meet_points.size(), 2u);
  expectSoundPlan(world, tp, task.goal);
}

TEST(Manipulation, AGraspSearchThatFindsNothingIsNotRepeated)
{
  // On these seeds fanuc_a's first grasp search (with a straight approach) found no IK
  // solution at all, and the second (any grasp it can lift) went through the same
  // random seeds again: NO_IK_SOLUTION on 13 of 5000 seeds of pack_tea, 1 of pack_soup.
  const ssg::World world = load("grocery_four_arms");
  ssg::ManipulationPlanner planner(world);
  for (const auto& [task_name, seed] : std::vector<std::pair<std::string, std::uint64_t>>{{"pack_tea", 272},
                                                                                          {"pack_soup", 4697}})
  {
    SCOPED_TRACE(task_name + " seed " + std::to_string(seed));
    const auto& tasks = world.scene().tasks;
    const auto task = std::find_if(tasks.begin(), tasks.end(), [&](const auto& t) { return t.name == task_name; });
    ASSERT_NE(task, tasks.end());
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.motion.time_limit = 5.0;
    const ssg::TaskPlan tp = planner.plan(task->object, task->goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    expectSoundPlan(world, tp, task->goal);
  }
}

// The benchmark's fenced row of three FANUC arms: the can goes f1 -> f2 -> f3 through
// the two windows in the fences, SSG's plans and the centralised baseline's; SSG's are
// replayed (the baseline's simultaneous motions are replayed in the test above).
TEST(Manipulation, MovoHandsOverATallBoxAndPlacesItBesideAnother)
{
  // The three-table scene's cereal box (6 x 14 x 20 cm) goes from the left hand to the
  // right and down onto table 1, 10 cm from a box standing there. Taken across its wide
  // side with the tool point on its axis, it sat 3 cm into the palm and no receiver's
  // wrist had room (seeds 5 and 20); seeds 7 to 18 found places that they could not
  // lower it onto.
  const ssg::World world = load("movo_three_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(1);
  ASSERT_EQ(task.object, "cereal");
  // The KG-3's hand body ends 3.9 cm behind the tool point (robot_facts 1c: mounted
  // 0.16 m back, 0.121 m long).
  for (std::size_t a = 0; a < world.arms().size(); ++a)
    EXPECT_NEAR(planner.palmGap(a), 0.039, 0.002) << world.arms()[a].id;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    EXPECT_EQ(ids(world, tp.sequence), (std::vector<std::string>{"movo/left", "movo/right"}));
    expectSoundPlan(world, tp, task.goal);
    expectBoxHeldInFrontOfThePalm(planner, tp, {0.06, 0.14, 0.20});
  }
}

TEST(Manipulation, RrtStarReachesTheCerealInItsClutter)
{
  // The cereal's pick ends 2.6 cm clear of the clutter, from home 7.2 cm clear. RRT*
  // grown from home found it within 5 s on 2 of 10 seeds (not 1 or 2); grown from the
  // pick end, on 10 of 10 within 0.5 s.
  const ssg::World world = load("movo_three_tables");
  ASSERT_EQ(world.scene().tasks.at(1).object, "cereal");
  expectRrtStarPlans(world, 1, 1.0);
}

TEST(Manipulation, ACanceledPlanStopsInItsSearchWithItsOwnCode)
{
  // The cereal with every motion by RRT* at 60 s each: RRT* would search its pick for all
  // of the 60 s. Canceled once polled 100 times, the plan stops in that search.
  const ssg::World world = load("movo_three_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& t = world.scene().tasks.at(1);
  ssg::ManipulationOptions o;
  o.motion.planner = ssg::PlanOptions::RRT_STAR;
  o.motion.time_limit = 60.0;
  int polls = 0;
  o.motion.canceled = [&polls] { return ++polls > 100; };
  const ssg::TaskPlan tp = planner.plan(t.object, t.goal, o);
  EXPECT_EQ(tp.code, ssg::TaskCode::CANCELED) << ssg::taskCodeName(tp.code) << ": " << tp.message;
  EXPECT_NE(tp.message.find("canceled"), std::string::npos) << tp.message;
  EXPECT_LT(tp.t_total, 30e3);
  // The planner is as it was: the next plan, not canceled, succeeds.
  o.motion.canceled = {};
  o.motion.time_limit = 0.5;
  const ssg::TaskPlan next = planner.plan(t.object, t.goal, o);
  ASSERT_TRUE(next.ok()) << ssg::taskCodeName(next.code) << ": " << next.message;
  expectSoundPlan(world, next, t.goal);
}

TEST(Manipulation, AnUpdatedPlannerPlansAsOneBuiltAnew)
{
  // The grocery scene's disturbances (the MOVO drives towards fanuc_a; a box falls in)
  // applied to the World: the planner built before them, updated, plans what a planner
  // built after them plans, seed for seed.
  ssg::World world = load("grocery_four_arms");
  ssg::ManipulationPlanner updated(world);
  ASSERT_FALSE(world.scene().disturbances.empty());
  for (const auto& d : world.scene().disturbances)
    world.apply(d);
  updated.update();
  ssg::ManipulationPlanner fresh(world);
  for (const auto& task : world.scene().tasks)
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
    {
      SCOPED_TRACE(task.name + ", seed " + std::to_string(seed));
      ssg::ManipulationOptions o;
      o.motion.seed = seed;
      const ssg::TaskPlan a = updated.plan(task.object, task.goal, o), b = fresh.plan(task.object, task.goal, o);
      ASSERT_EQ(a.code, b.code) << a.message << " / " << b.message;
      EXPECT_EQ(a.message, b.message);
      EXPECT_EQ(a.sequence, b.sequence);
      ASSERT_EQ(a.legs.size(), b.legs.size());
      for (std::size_t k = 0; k < a.legs.size(); ++k)
      {
        EXPECT_EQ(a.legs[k].purpose, b.legs[k].purpose);
        EXPECT_EQ(a.legs[k].trajectory.q, b.legs[k].trajectory.q) << a.legs[k].purpose;
      }
      if (a.ok())
        expectSoundPlan(world, a, task.goal);
    }
}

TEST(Manipulation, AnArmThatCannotPlaceHandsTheObjectToOneThatCan)
{
  // The two-table scene with the can 5 cm and the goal 10 cm nearer the MOVO's left
  // side, and a thin post standing beside the goal on the way the left arm would come:
  // by the graph's reach spheres the left arm reaches both, but it finds no place at the
  // goal; the sequence without it as the goal arm hands the can to the right arm.
  // (Without the post, the left arm places it since its grasps keep the can clear of
  // the open fingers, 3 cm further out.)
  const ssg::World world = loadVariant(
      "movo_two_tables", "movo_near_goal.yaml",
      {{"pose: {xyz: [0.9, 0.5, 0.80]}", "pose: {xyz: [0.848, 0.420, 0.80]}"},
       {"goal: {xyz: [0.4, -0.5, 0.90]}", "goal: {xyz: [0.300, -0.470, 0.90]}"},
       {"objects:", "  - {name: post, shape: box, dimensions: [0.03, 0.03, 0.5], pose: {xyz: [0.36, -0.43, 1.09]}}\nobjects:"}});
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    expectPlannedAlongTheNext(world, world.scene().tasks.at(0), o, {"movo/left"}, {"movo/left", "movo/right"},
                              "failed first along movo/left: arm movo/left cannot place");
  }
}

TEST(Manipulation, AnArmThatCannotCarryTheObjectAloneHasItHandedOver)
{
  // The three-table scene with the cereal and its goal moved by 4 to 9 cm: by the graph
  // the right arm reaches both and carries the box alone, but no path takes it there
  // holding the box (none in 30 s either); with the left arm picking and handing over,
  // it plans.
  const ssg::World world =
      loadVariant("movo_three_tables", "movo_cereal_far.yaml",
                  {{"pose: {xyz: [0.3, 1.0, 0.84]}", "pose: {xyz: [0.229, 0.913, 0.84]}"},
                   {"goal: {xyz: [0.32, -0.6, 0.94]}", "goal: {xyz: [0.280, -0.584, 0.94]}"}});
  ASSERT_EQ(world.scene().tasks.at(1).object, "cereal");
  ssg::ManipulationOptions o;
  o.motion.time_limit = 0.5;
  expectPlannedAlongTheNext(world, world.scene().tasks.at(1), o, {"movo/right"}, {"movo/left", "movo/right"},
                            "failed first along movo/right: movo/right to the goal");
}

TEST(Manipulation, GraspsAndPlacesThatOnlyLateSeedsFindAreFound)
{
  // Objects and goals moved a few centimetres: on these seeds the pick's last grasp
  // search or the place found its configuration only after the 120th random seed (the
  // plan failed NO_IK_SOLUTION with 120).
  struct Case
  {
    std::string scene, object_from, object_to, goal_from, goal_to;
    std::size_t task;
    std::vector<std::uint64_t> seeds;
  };
  const std::vector<Case> cases{
      {"movo_two_tables", "pose: {xyz: [0.9, 0.5, 0.80]}", "pose: {xyz: [0.936, 0.486, 0.80]}",
       "goal: {xyz: [0.4, -0.5, 0.90]}", "goal: {xyz: [0.363, -0.483, 0.90]}", 0, {2, 12, 18}},  // the grasp
      {"movo_three_tables", "pose: {xyz: [0.3, 1.0, 0.84]}", "pose: {xyz: [0.364, 1.073, 0.84]}",
       "goal: {xyz: [0.32, -0.6, 0.94]}", "goal: {xyz: [0.276, -0.617, 0.94]}", 1, {1, 13, 20}},  // the place
  };
  for (const auto& c : cases)
  {
    SCOPED_TRACE(c.scene);
    const ssg::World world = loadVariant(c.scene, c.scene + "_late.yaml",
                                         {{c.object_from, c.object_to}, {c.goal_from, c.goal_to}});
    const auto& task = world.scene().tasks.at(c.task);
    ssg::ManipulationPlanner planner(world);
    for (const std::uint64_t seed : c.seeds)
    {
      SCOPED_TRACE("seed " + std::to_string(seed));
      ssg::ManipulationOptions o;
      o.motion.seed = seed;
      const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
      EXPECT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
      if (tp.ok())
        expectSoundPlan(world, tp, task.goal);
    }
  }
}

TEST(Manipulation, AGraspOrPlaceOutOfReachSaysSo)
{
  // Inside the graph's reach spheres (an outer bound) but with no room for a side grasp:
  // four thin walls 2 cm from the can on the MOVO scene, from the soup can's goal on the
  // grocery scene. (The spheres' edge no longer does: the grasps hold an object clear of
  // the open fingers, some centimetres ahead of the tool point.)
  const auto cage = [](double x, double y, double z_base) {
    std::string walls;
    const double a = 0.055, h = 0.25;
    const double c[4][4] = {{x + a, y, 0.01, 0.12}, {x - a, y, 0.01, 0.12}, {x, y + a, 0.12, 0.01}, {x, y - a, 0.12, 0.01}};
    for (int k = 0; k < 4; ++k)
      walls += "  - {name: cage" + std::to_string(k) + ", shape: box, dimensions: [" + std::to_string(c[k][2]) + ", " +
               std::to_string(c[k][3]) + ", " + std::to_string(h) + "], pose: {xyz: [" + std::to_string(c[k][0]) +
               ", " + std::to_string(c[k][1]) + ", " + std::to_string(z_base + 0.5 * h) + "]}}\n";
    return walls + "objects:";
  };
  const ssg::World movo = loadVariant("movo_two_tables", "movo_caged_can.yaml", {{"objects:", cage(0.9, 0.5, 0.74)}});
  const ssg::World grocery =
      loadVariant("grocery_four_arms", "grocery_caged_goal.yaml", {{"objects:", cage(-0.05, 0.9, 0.70)}});
  const std::vector<std::pair<const ssg::World*, std::string>> cases{
      {&movo, "arm movo/left cannot grasp pringles and lift it: no collision-free configuration within its limits "
              "grasps it"},
      {&grocery, "arm movo/right cannot place soup_can at the goal: no collision-free configuration within its "
                 "limits holds it there with its grasp"}};
  for (const auto& [world, why] : cases)
  {
    SCOPED_TRACE(world->scene().name);
    const auto& task = world->scene().tasks.at(0);
    ssg::ManipulationPlanner planner(*world);
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, ssg::ManipulationOptions());
    EXPECT_EQ(tp.code, ssg::TaskCode::NO_IK_SOLUTION) << tp.message;
    EXPECT_NE(tp.message.find(why), std::string::npos) << tp.message;
  }
}

/// Whether one of @p problems says @p what.
bool says(const std::vector<std::string>& problems, const std::string& what)
{
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(what) != std::string::npos; });
}

TEST(PlanCheck, FindsWhatIsWrongWithAPlan)
{
  // A sound MOVO plan, then the same plan broken in one way at a time: each is named.
  const ssg::World world = load("movo_two_tables");
  const auto& task = world.scene().tasks.at(0);
  ssg::ManipulationPlanner planner(world);
  const ssg::TaskPlan sound = planner.plan(task.object, task.goal, ssg::ManipulationOptions());
  ASSERT_TRUE(sound.ok()) << sound.message;
  const auto none = ssg::checkPlan(world, sound, task.goal);
  EXPECT_TRUE(none.empty()) << none.front();
  const auto leg = [&](ssg::TaskPlan& tp, const std::string& purpose) -> ssg::Leg& {
    for (auto& l : tp.legs)
      if (l.purpose == purpose)
        return l;
    ADD_FAILURE() << "no leg " << purpose;
    return tp.legs.front();
  };
  const auto check = [&](const ssg::TaskPlan& tp, const std::string& what,
                         const Eigen::Isometry3d& goal, const ssg::PlanCheckOptions& o = {}) {
    const auto problems = ssg::checkPlan(world, tp, goal, o);
    EXPECT_TRUE(says(problems, what)) << "expected '" << what << "', got " << problems.size() << " problems"
                                      << (problems.empty() ? std::string() : ": " + problems.front());
  };
  {
    ssg::TaskPlan tp = sound;  // a point past a joint limit
    auto& l = leg(tp, "retreat");
    const std::size_t mid = l.trajectory.q.size() / 2;
    l.trajectory.q[mid][1] = planner.collisionWorld().armModel(planner.collisionArm(l.arm)).limits()[1].upper + 0.1;
    check(tp, "(movo/left retreat): point " + std::to_string(mid) + " (t ", task.goal);
  }
  {
    ssg::TaskPlan tp = sound;  // twice as fast
    for (double& t : leg(tp, "pick").trajectory.t)
      t *= 0.5;
    check(tp, "(movo/left pick): a joint is faster than its velocity limit", task.goal);
  }
  {
    ssg::TaskPlan tp = sound;  // a jump between legs
    for (auto& q : leg(tp, "lift").trajectory.q)
      q[0] += 0.05;
    check(tp, "(movo/left lift): starts 0.050000 rad from where its arm is", task.goal);
  }
  {
    ssg::TaskPlan tp = sound;  // the meet point 5 cm off
    tp.meet_points[0].z() += 0.05;
    check(tp, "the object is 0.050 m from meet point 0", task.goal);
  }
  // The goal 3 cm off; the object never put down.
  check(sound, "the object is put down 0.030 m from its goal",
        Eigen::Translation3d(0.0, 0.03, 0.0) * task.goal);
  {
    ssg::TaskPlan tp = sound;
    tp.events.pop_back();
    check(tp, "the object is never put down", task.goal);
  }
  {
    ssg::TaskPlan tp = sound;  // the grasp at the start, the gripper still at home
    tp.events.front().time = 0.0;
    check(tp, "movo/left takes the object at t 0.000 s with its tool point ", task.goal);
  }
  {
    // A box where the giver hands over: its way there and the receiver's touch it.
    ssg::PlanCheckOptions o;
    o.prepare = [&](ssg::CollisionWorld& cw) {
      cw.addObstacle({"in_the_way", {ssg::Shape::BOX, {0.3, 0.3, 0.3}}, Eigen::Isometry3d(
                                                                         Eigen::Translation3d(sound.meet_points[0]))});
    };
    check(sound, "(movo/left to meet point): contact ", task.goal, o);
  }
  {
    // The giver's back off cut after its first point, the rest a leg of its own: the
    // grippers that touched at the handoff still touch where the giver has left the
    // object and goes on, as a back off too short would leave them.
    ssg::TaskPlan tp = sound;
    auto it = std::find_if(tp.legs.begin(), tp.legs.end(), [](const ssg::Leg& l) { return l.purpose == "back off"; });
    ASSERT_NE(it, tp.legs.end());
    ASSERT_GT(it->trajectory.t.size(), 3u);
    ssg::Leg rest = *it;
    rest.purpose = "on";
    rest.start_time = it->start_time + it->trajectory.t[1];
    rest.trajectory.t.erase(rest.trajectory.t.begin());
    rest.trajectory.q.erase(rest.trajectory.q.begin());
    for (double& t : rest.trajectory.t)
      t -= it->trajectory.t[1] - it->trajectory.t[0];
    it->trajectory.t.resize(2);
    it->trajectory.q.resize(2);
    tp.legs.insert(it + 1, rest);
    check(tp, "(movo/left on): contact movo/left_gripper_finger3_finger_tip_link - movo/right_gripper_", task.goal);
  }
}

TEST(PlanCheck, EventsFromLegsAreThePlannersAndAPlanFileReadsBackAsPlanned)
{
  // A plan file holds no events: they follow from the legs, as the planner records them.
  for (const std::string scene : {"movo_two_tables", "grocery_four_arms", "planar_6arm"})
  {
    SCOPED_TRACE(scene);
    const ssg::World world = load(scene);
    ssg::ManipulationPlanner planner(world);
    std::vector<ssg::TaskPlan> plans;
    std::vector<Eigen::Isometry3d> goals;
    for (const auto& t : world.scene().tasks)
    {
      plans.push_back(planner.plan(t.object, t.goal, ssg::ManipulationOptions()));
      goals.push_back(t.goal);
      ASSERT_TRUE(plans.back().ok()) << plans.back().message;
      const auto events = ssg::eventsFromLegs(plans.back());
      ASSERT_EQ(events.size(), plans.back().events.size());
      for (std::size_t k = 0; k < events.size(); ++k)
      {
        EXPECT_EQ(events[k].kind, plans.back().events[k].kind) << k;
        EXPECT_EQ(events[k].arm, plans.back().events[k].arm) << k;
        EXPECT_NEAR(events[k].time, plans.back().events[k].time, 1e-9) << k;
      }
    }
    ssg::Schedule schedule;
    schedule.offsets.assign(plans.size(), 0.0);
    schedule.concurrent.assign(plans.size(), false);
    const std::string file =
        ssg_test::writeFile(scene + "_plan.json", ssg::planJson(world, planner, plans, goals, schedule));
    const auto read = ssg::readPlanFile(world, file);
    ASSERT_EQ(read.size(), plans.size());
    ssg::PlanCheckOptions o;  // (9 significant digits)
    o.limit_tolerance = 1e-7;
    o.velocity_tolerance = 1e-3;
    for (std::size_t i = 0; i < plans.size(); ++i)
    {
      const ssg::TaskPlan& tp = read[i].plan;
      EXPECT_TRUE(tp.ok());
      EXPECT_EQ(tp.sequence, plans[i].sequence);
      ASSERT_EQ(tp.legs.size(), plans[i].legs.size());
      for (std::size_t k = 0; k < tp.legs.size(); ++k)
      {
        EXPECT_EQ(tp.legs[k].arm, plans[i].legs[k].arm);
        EXPECT_EQ(tp.legs[k].purpose, plans[i].legs[k].purpose);
        EXPECT_NEAR(tp.legs[k].start_time, plans[i].legs[k].start_time, 1e-6);
        ASSERT_EQ(tp.legs[k].trajectory.q.size(), plans[i].legs[k].trajectory.q.size());
        EXPECT_TRUE(tp.legs[k].grasp.isApprox(plans[i].legs[k].grasp, 1e-6));
      }
      EXPECT_EQ(tp.events.size(), plans[i].events.size());
      for (const auto& problem : ssg::checkPlan(world, tp, read[i].goal, o))
        ADD_FAILURE() << problem;
    }
  }
}

TEST(PlanCheck, ABadPlanFileNamesTheKey)
{
  const ssg::World world = load("planar_3arm");
  const std::string plan = R"({"tasks": [{"name": "t", "object": "puck", "goal": {"xyz": [0, 0, 0], "rpy": [0, 0, 0]},
    "result": "SUCCESS", "legs": [{"arm": "r1/arm", "kind": "transit", "points": [{"t": 0, "q": [0.1]}]}]}]})";
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string text = plan;
    text.replace(text.find(from), from.size(), to);
    try
    {
      ssg::readPlanFile(world, ssg_test::writeFile("bad_plan.json", text));
    }
    catch (const std::exception& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("r1/arm", "r9/arm").find("bad_plan.json: tasks[0].legs[0].arm: no arm 'r9/arm' in the scene"),
            std::string::npos);
  EXPECT_EQ(error("r1/arm", "r1/arm"), "no error");
  EXPECT_NE(error("[0.1]", "[0.1, 0.2]").find("tasks[0].legs[0].points[0].q: expected a list of 1 numbers, got 2"),
            std::string::npos)
      << error("[0.1]", "[0.1, 0.2]");
  EXPECT_NE(error("\"transit\"", "\"fly\"").find("tasks[0].legs[0].kind: expected transit or transfer"),
            std::string::npos);
  EXPECT_NE(error("\"SUCCESS\"", "\"WIN\"").find("tasks[0].result: not a result code: 'WIN'"), std::string::npos);
  EXPECT_NE(error("\"object\": \"puck\", ", "").find("tasks[0].object: missing"), std::string::npos);
  EXPECT_NE(error("\"name\": \"t\", ", "\"name\": \"t\", \"start_time\": -1, ").find("tasks[0].start_time: expected a time >= 0"),
            std::string::npos);
  // Replayed together, a start time and a goal for each plan.
  EXPECT_THROW(ssg::checkPlans(world, {ssg::TaskPlan()}, {}, {0.0}), std::invalid_argument);
}

TEST(Manipulation, MovoHoldsADeepBoxInFrontOfItsPalms)
{
  // The two-table handoff with a box (9 x 10 x 16 cm) for the can: deeper than the
  // palm from its axis, whichever face is taken, so every grasp holds it off the tool's
  // axis, its near side at the palm.
  const ssg::World world =
      loadVariant("movo_two_tables", "movo_deep_box.yaml",
                  {{"shape: cylinder, dimensions: [0.035, 0.12], pose: {xyz: [0.9, 0.5, 0.80]}",
                    "shape: box, dimensions: [0.09, 0.10, 0.16], pose: {xyz: [0.9, 0.5, 0.82]}"},
                   {"goal: {xyz: [0.4, -0.5, 0.90]}", "goal: {xyz: [0.4, -0.5, 0.92]}"}});
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
    expectSoundPlan(world, tp, task.goal);
    expectBoxHeldInFrontOfThePalm(planner, tp, {0.09, 0.10, 0.16});
  }
}

TEST(Manipulation, PalmSearchFindsAThinPalm)
{
  // The FANUC with its 5 cm palm made a 2 mm plate whose face is 7.3 cm behind the
  // tool point: between the centimetres of a walk by fixed steps, which went on past it.
  std::string text = readText(ssg_test::robotsDir() + "/lrmate200ic.urdf.xacro");
  const std::string palm = "<origin xyz=\"0 0 0.025\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.04 0.09 0.05\"/>";
  const auto at = text.find(palm);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, palm.size(),
               "<origin xyz=\"0 0 0.046\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.04 0.09 0.002\"/>");
  const std::string robots = ssg_test::tempDir() + "/thin_palm_robots";
  std::filesystem::create_directories(robots);
  std::filesystem::copy_file(ssg_test::robotsDir() + "/common.xacro", robots + "/common.xacro",
                             std::filesystem::copy_options::overwrite_existing);
  ssg_test::writeFile("thin_palm_robots/lrmate200ic.urdf.xacro", text);
  const std::string scene = R"(name: thin_palm
frame: world
robots:
  - name: fanuc
    model: lrmate200ic
    base_pose: {xyz: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [0, 0, 1], home: [0.0, 0.0, 0.0, 0.0, -1.0, 0.0]}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.02, 0.05], pose: {xyz: [0.5, 0.0, 0.1]}}
)";
  const ssg::World world = loadText("thin_palm.yaml", scene, robots);
  const ssg::ManipulationPlanner planner(world);
  EXPECT_NEAR(planner.palmGap(0), 0.12 - 0.047, 1.5e-3);
}

TEST(Manipulation, FencedRowHandsThroughTheWindows)
{
  const ssg::World world = loadText("fenced_row_3.yaml", ssg_bench::fencedRowScene(3));
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    for (const bool centralized : {false, true})
    {
      SCOPED_TRACE("seed " + std::to_string(seed) + (centralized ? ", centralized" : ", ssg"));
      ssg::ManipulationOptions o;
      o.motion.seed = seed;
      o.centralized = centralized;
      const ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
      ASSERT_TRUE(tp.ok()) << ssg::taskCodeName(tp.code) << ": " << tp.message;
      EXPECT_EQ(ids(world, tp.sequence), (std::vector<std::string>{"f1/arm", "f2/arm", "f3/arm"}));
      ASSERT_EQ(tp.meet_points.size(), 2u);
      for (std::size_t k = 0; k < 2; ++k)
      {
        // Fence k stands at x = 1.1 (k + 0.5); its window is |y| < 0.25, 0.5 < z < 1.0.
        const Eigen::Vector3d& m = tp.meet_points[k];
        EXPECT_NEAR(m.x(), 1.1 * (static_cast<double>(k) + 0.5), 0.15) << "meet point " << k;
        EXPECT_LT(std::abs(m.y()), 0.25) << "meet point " << k;
        EXPECT_GT(m.z(), 0.5) << "meet point " << k;
        EXPECT_LT(m.z(), 1.0) << "meet point " << k;
      }
      if (!centralized)
        expectSoundPlan(world, tp, task.goal);
    }
}

TEST(Manipulation, RrtStarGrowsFromTheOtherEndWhenTheTightOneFails)
{
  // The last arm of a fenced row takes the can from its window to the goal table. Its
  // tree grown only from the less clear end, at the table, found no path within 0.5 s
  // for seed 2 (1 of 5 planned) nor within 2 s for seed 1 (0 of 5); grown from the other
  // end after half the time, 5 of 5 within 0.5 s.
  expectRrtStarPlans(loadText("fenced_row_3.yaml", ssg_bench::fencedRowScene(3)), 0, 0.5);
}

TEST(Manipulation, BadInputHasItsOwnCode)
{
  const ssg::World world = load("planar_3arm");
  ssg::ManipulationPlanner planner(world);
  ssg::ManipulationOptions o;
  o.motion.time_limit = 0.5;
  auto at = [](double x, double y, double z) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  };
  EXPECT_EQ(planner.plan("mug", at(1.299, 0, 0), o).code, ssg::TaskCode::UNKNOWN_OBJECT);
  EXPECT_EQ(planner.plan("puck", at(NAN, 0, 0), o).code, ssg::TaskCode::INVALID_INPUT);
  EXPECT_EQ(planner.plan("puck", at(5, 5, 0), o).code, ssg::TaskCode::NO_GOAL_ARM);
  // Inside r3's reach sphere but not on its tool circle: no arm configuration puts it there.
  EXPECT_EQ(planner.plan("puck", at(1.1, 0, 0), o).code, ssg::TaskCode::NO_IK_SOLUTION);
  // A goal inside another arm's base.
  const auto inside = planner.plan("puck", at(0.5, 0, 0), o);
  EXPECT_EQ(inside.code, ssg::TaskCode::GOAL_IN_COLLISION) << inside.message;
  EXPECT_NE(inside.message.find("r2/base_link"), std::string::npos) << inside.message;
  // The planner still serves after the failures.
  EXPECT_TRUE(planner.plan("puck", at(1.299, 0, 0), o).ok());

  const ssg::World far = load("planar_parallel");  // the two pairs share no workspace
  ssg::ManipulationPlanner p2(far);
  const auto tp = p2.plan("o1", at(0.6, -0.15, 0), o);
  EXPECT_EQ(tp.code, ssg::TaskCode::DISCONNECTED) << tp.message;
}

TEST(Manipulation, AnArmThatStartsInCollisionIsNamedBeforeAnyHandoff)
{
  // The two-table handoff with a box where the receiver's (movo/right's) upper arm is:
  // the task fails at once, naming the arm and what it touches, not after looking for
  // handoffs that it could never move to.
  std::string text = readText(ssg_test::scenesDir() + "/movo_two_tables.yaml");
  const std::string bodies = "bodies:\n";
  const auto at = text.find(bodies);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + bodies.size(),
              "  - {name: blocker, shape: box, dimensions: [0.2, 0.2, 0.2], pose: {xyz: [0.15, 0.27, 1.2]}}\n");
  const ssg::World world = loadText("movo_blocked_receiver.yaml", text);
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  const ssg::TaskPlan tp = planner.plan(task.object, task.goal, ssg::ManipulationOptions());
  EXPECT_EQ(tp.code, ssg::TaskCode::START_IN_COLLISION) << tp.message;
  EXPECT_EQ(tp.message.rfind("movo/right starts in collision: ", 0), 0u) << tp.message;
  EXPECT_NE(tp.message.find("obstacle/blocker"), std::string::npos) << tp.message;
  EXPECT_TRUE(tp.meet_points.empty());
  EXPECT_TRUE(tp.legs.empty());
}

TEST(Manipulation, SpaceTimeCheckFindsArmsThatMeetOnlyWhenBothMove)
{
  // Two neighbours of the six-arm ring, 0.5 m apart, their 0.3 m links side by side at
  // home, each swinging on its own (the other at home). Both swung towards each other,
  // they overlap by 0.1 m; r3 swinging away instead, they never touch. (The ring with a
  // second puck, out of the way.)
  std::string text = readText(ssg_test::scenesDir() + "/planar_6arm.yaml");
  const std::string objects = "objects:\n";
  ASSERT_NE(text.find(objects), std::string::npos);
  text.insert(text.find(objects) + objects.size(),
              "  - {name: puck2, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [0.0, -1.5, 0.0]}}\n");
  const ssg::World world = loadText("planar_6arm_two_pucks.yaml", text);
  ssg::ManipulationPlanner planner(world);
  ssg::CollisionWorld& cw = planner.collisionWorld();
  auto swing = [&](std::size_t arm, double to) {
    ssg::TaskPlan tp;
    tp.code = ssg::TaskCode::SUCCESS;
    tp.object = arm == 1 ? "puck" : "puck2";  // each task its own
    tp.object_start = tp.object_end = world.objectPose(tp.object);  // (left where it lies)
    tp.sequence = {static_cast<int>(arm)};
    ssg::Leg leg;
    leg.arm = static_cast<int>(arm);
    leg.purpose = "swing";
    const auto& m = cw.armModel(planner.collisionArm(arm));
    leg.trajectory = ssg::timePath({planner.home(arm), {to}}, m.jointNames(), m.limits(), 1.0, 0.05);
    tp.legs.push_back(leg);
    // Alone, the swing is free.
    for (const auto& q : leg.trajectory.q)
      EXPECT_FALSE(cw.inCollision(planner.collisionArm(arm), q));
    return tp;
  };
  ASSERT_EQ(world.arms()[1].id, "r2/arm");
  ASSERT_EQ(world.arms()[2].id, "r3/arm");
  const auto meet = ssg::scheduleTasks(planner, {swing(1, -M_PI / 2), swing(2, M_PI / 2)});
  EXPECT_FALSE(meet.concurrent[1]);
  EXPECT_GT(meet.offsets[1], 0.0);
  const auto apart = ssg::scheduleTasks(planner, {swing(1, -M_PI / 2), swing(2, -M_PI / 2)});
  EXPECT_TRUE(apart.concurrent[1]);
  EXPECT_DOUBLE_EQ(apart.offsets[1], 0.0);

  // A brush between samples: both swing out and back, just far enough to touch for a
  // moment, at 2.5 s. Sampled every 1 s they never touch; the check, asked for spans of
  // up to 1 s, still finds it.
  const int c2 = planner.collisionArm(1), c3 = planner.collisionArm(2);
  auto touch = [&](double phi) {
    cw.setConfiguration(c3, {phi});
    const bool hit = cw.inCollision(c2, {-phi});
    cw.setConfiguration(c3, planner.home(2));
    return hit;
  };
  double lo = 0.0, hi = M_PI / 2;  // free, touching
  ASSERT_FALSE(touch(lo));
  ASSERT_TRUE(touch(hi));
  while (hi - lo > 1e-4)
    (touch(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  const double phi = hi + 0.02;
  auto brush = [&](std::size_t arm, double sign) {
    ssg::TaskPlan tp = swing(arm, sign * phi);
    ssg::Leg& leg = tp.legs[0];
    const auto& m = cw.armModel(planner.collisionArm(arm));
    leg.trajectory =
        ssg::timePath({planner.home(arm), {sign * phi}, planner.home(arm)}, m.jointNames(), m.limits(), 1.0, 0.05);
    const auto& q = leg.trajectory.q;
    const auto apex = std::max_element(q.begin(), q.end(), [&](const auto& x, const auto& y) {
      return std::abs(x[0]) < std::abs(y[0]);
    });
    leg.start_time = 2.5 - leg.trajectory.t[static_cast<std::size_t>(apex - q.begin())];
    EXPECT_GE(leg.start_time, 0.0);
    return tp;
  };
  const std::vector<ssg::TaskPlan> brushes{brush(1, -1.0), brush(2, 1.0)};
  auto at = [&](const ssg::TaskPlan& tp, double t) { return tp.legs[0].trajectory.at(t - tp.legs[0].start_time); };
  auto touchAt = [&](double t) {
    cw.setConfiguration(c3, at(brushes[1], t));
    const bool hit = cw.inCollision(c2, at(brushes[0], t));
    cw.setConfiguration(c3, planner.home(2));
    return hit;
  };
  bool touched = false;
  for (double t = 0.0; t < 6.0; t += 0.001)
    touched |= touchAt(t);
  ASSERT_TRUE(touched) << "the two arms should touch for a moment";
  for (double t = 0.0; t < 6.0; t += 1.0)
    ASSERT_FALSE(touchAt(t)) << "at t " << t << " s: the brush should fall between whole seconds";
  const auto brushed = ssg::scheduleTasks(planner, brushes, 1.0);
  EXPECT_FALSE(brushed.concurrent[1]);

  // What a task puts down stays there: r2 carries the puck to -60 deg, lets it go and
  // goes home; long after, r3 swings (another object its task's) through where the puck
  // lies (to 90 deg), or short of it (to 30 deg). Two tasks that move one object never
  // run together.
  ssg::TaskPlan put = swing(1, -M_PI / 3);
  put.legs[0].kind = ssg::Leg::TRANSFER;  // the puck at the tool point
  ssg::TaskPlan back = swing(1, 0.0);
  {
    const auto& m = cw.armModel(c2);
    back.legs[0].trajectory = ssg::timePath({{-M_PI / 3}, planner.home(1)}, m.jointNames(), m.limits(), 1.0, 0.05);
  }
  back.legs[0].start_time = put.legs[0].trajectory.duration();
  put.legs.push_back(back.legs[0]);
  put.events = {{ssg::GraspEvent::GRASP, 1, 0.0}, {ssg::GraspEvent::RELEASE, 1, back.legs[0].start_time}};
  put.object_end = cw.toolPose(c2, {-M_PI / 3});
  auto later = [&](double to, const std::string& object) {
    ssg::TaskPlan tp = swing(2, to);
    tp.legs[0].start_time = 10.0;
    tp.object = object;
    tp.object_start = tp.object_end = world.objectPose(object);
    return tp;
  };
  EXPECT_FALSE(ssg::scheduleTasks(planner, {put, later(M_PI / 2, "puck2")}).concurrent[1]);
  EXPECT_TRUE(ssg::scheduleTasks(planner, {put, later(M_PI / 6, "puck2")}).concurrent[1]);
  EXPECT_FALSE(ssg::scheduleTasks(planner, {put, later(M_PI / 6, "puck")}).concurrent[1]);
}

TEST(Manipulation, OverlappedLegsRunSoonerAndStaySound)
{
  // With overlap: the legs of the plan of one arm at a time (the same arms, purposes and
  // trajectories), each starting no later, the events at the ends of the same legs; the
  // plan sound when replayed; two arms moving at once, and the MOVO handoff 5 s sooner.
  struct Case
  {
    const char* scene;
    std::size_t task;
    double sooner;  // [s], at least
  };
  for (const Case& c : {Case{"movo_two_tables", 0, 5.0}, Case{"movo_three_tables", 0, 5.0},
                        Case{"movo_three_tables", 1, 0.0}, Case{"grocery_four_arms", 0, 5.0}})
  {
    const ssg::World world = load(c.scene);
    ssg::ManipulationPlanner planner(world);
    const auto& task = world.scene().tasks.at(c.task);
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
    {
      SCOPED_TRACE(std::string(c.scene) + " " + task.name + " seed " + std::to_string(seed));
      ssg::ManipulationOptions o;
      o.motion.seed = seed;
      const ssg::TaskPlan one = planner.plan(task.object, task.goal, o);
      o.overlap = true;
      const ssg::TaskPlan both = planner.plan(task.object, task.goal, o);
      ASSERT_TRUE(one.ok()) << one.message;
      ASSERT_TRUE(both.ok()) << both.message;
      expectSoundPlan(world, both, task.goal, nullptr, true);
      ASSERT_EQ(both.legs.size(), one.legs.size());
      bool together = false;
      for (std::size_t k = 0; k < one.legs.size(); ++k)
      {
        const ssg::Leg &a = one.legs[k], &b = both.legs[k];
        EXPECT_EQ(b.arm, a.arm);
        EXPECT_EQ(b.purpose, a.purpose);
        EXPECT_EQ(b.trajectory.q, a.trajectory.q) << a.purpose;
        EXPECT_EQ(b.trajectory.t, a.trajectory.t) << a.purpose;
        EXPECT_LE(b.start_time, a.start_time + 1e-9) << a.purpose;
        for (std::size_t j = 0; j < k; ++j)
          together |= both.legs[j].arm != b.arm &&
                      both.legs[j].end() > b.start_time + 1e-6;
      }
      ASSERT_EQ(both.events.size(), one.events.size());
      for (std::size_t e = 0; e < one.events.size(); ++e)
      {
        EXPECT_EQ(both.events[e].kind, one.events[e].kind);
        EXPECT_EQ(both.events[e].arm, one.events[e].arm);
        // (at the end of the same leg)
        std::size_t at = one.legs.size();  // the last leg that ends then
        for (std::size_t k = 0; k < one.legs.size(); ++k)
          if (std::abs(one.legs[k].end() - one.events[e].time) < 1e-9)
            at = k;
        ASSERT_LT(at, one.legs.size());
        EXPECT_NEAR(both.events[e].time, both.legs[at].end(), 1e-9);
      }
      EXPECT_TRUE(together || c.sooner == 0.0);
      EXPECT_LE(both.end(), one.end() - c.sooner);
    }
  }
}

TEST(Manipulation, OverlapWaitsWhereArmsWouldMeet)
{
  // The cereal of the three tables: the receiver's first leg could start at once (its
  // arm is free), but on some seeds it would then meet the giver taking the cereal out
  // of its clutter; the space-time check has it start later, where the plan replays
  // clean. (Seeds 1 to 16: with the head turned to the tables, seed 14 is the one
  // where, started at 0, the receiver touches the giver.)
  const ssg::World world = load("movo_three_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(1);
  int would_meet = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::ManipulationOptions o;
    o.motion.seed = seed;
    o.overlap = true;
    ssg::TaskPlan tp = planner.plan(task.object, task.goal, o);
    ASSERT_TRUE(tp.ok()) << tp.message;
    expectSoundPlan(world, tp, task.goal, nullptr, true);
    const auto receive =
        std::find_if(tp.legs.begin(), tp.legs.end(), [](const ssg::Leg& l) { return l.purpose == "receive"; });
    ASSERT_NE(receive, tp.legs.end());
    const double planned = receive->start_time;
    receive->start_time = 0.0;  // its arm's first leg: free from the start
    const auto problems = ssg::checkPlan(world, tp, task.goal);
    if (problems.empty())
      continue;
    ++would_meet;
    EXPECT_GT(planned, 0.5);
    EXPECT_NE(problems[0].find("contact"), std::string::npos) << problems[0];
    EXPECT_NE(problems[0].find("movo/right"), std::string::npos) << problems[0];
  }
  EXPECT_GE(would_meet, 1);
}

TEST(Manipulation, DisjointPairsRunConcurrentlySharedArmsWait)
{
  ssg::World world = load("planar_parallel");
  ssg::ManipulationPlanner planner(world);
  const std::vector<ssg::TaskPlan> plans = ssg::planTasks(world, planner, world.scene().tasks, {});
  std::vector<Eigen::Isometry3d> goals;
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    ASSERT_TRUE(plans[i].ok()) << plans[i].message;
    goals.push_back(world.scene().tasks[i].goal);
  }
  EXPECT_EQ(ids(world, plans[0].sequence), (std::vector<std::string>{"r1/arm", "r2/arm"}));
  EXPECT_EQ(ids(world, plans[1].sequence), (std::vector<std::string>{"r3/arm", "r4/arm"}));
  const auto sc = ssg::scheduleTasks(planner, plans);
  EXPECT_DOUBLE_EQ(sc.offsets[1], 0.0);
  EXPECT_TRUE(sc.concurrent[1]);
  // Replayed together, at the same time.
  for (const auto& problems : ssg::checkPlans(world, plans, goals, sc.offsets))
    EXPECT_TRUE(problems.empty()) << problems.front();

  // The grocery's two tasks need the same arms: the second waits for the first.
  const ssg::World grocery = load("grocery_four_arms");
  ssg::ManipulationPlanner gp(grocery);
  std::vector<ssg::TaskPlan> gplans;
  for (const auto& t : grocery.scene().tasks)
    gplans.push_back(gp.plan(t.object, t.goal, ssg::ManipulationOptions{}));
  ASSERT_TRUE(gplans[0].ok() && gplans[1].ok());
  const auto gs = ssg::scheduleTasks(gp, gplans);
  EXPECT_FALSE(gs.concurrent[1]);
  EXPECT_NEAR(gs.offsets[1], gplans[0].end(), 1e-9);
}

TEST(Manipulation, TasksInTurnPlanAroundWhatTheTasksBeforePutDown)
{
  // The three-table scene: the pringles go to table 1, then the cereal, 10 cm beside it.
  // Planned each from the scene as it was, the cereal's place runs into the pringles
  // where they now stand; planned in turn, around them. The replay of the two together,
  // on the schedule, tells them apart.
  ssg::World world = load("movo_three_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& tasks = world.scene().tasks;
  ASSERT_EQ(tasks.size(), 2u);
  ASSERT_EQ(tasks[0].object, "pringles");
  const Eigen::Isometry3d pringles_at = world.objectPose("pringles");
  const std::vector<Eigen::Isometry3d> goals{tasks[0].goal, tasks[1].goal};
  std::vector<ssg::TaskPlan> apart;
  for (const auto& t : tasks)
    apart.push_back(planner.plan(t.object, t.goal, {}));
  ASSERT_TRUE(apart[0].ok() && apart[1].ok());
  const auto sa = ssg::scheduleTasks(planner, apart);
  EXPECT_FALSE(sa.concurrent[1]);  // the MOVO's two arms both
  const auto found = ssg::checkPlans(world, apart, goals, sa.offsets);
  EXPECT_TRUE(found[0].empty()) << found[0].front();
  EXPECT_TRUE(says(found[1], "object/pringles")) << (found[1].empty() ? "sound" : found[1].front());
  // Alone, each is sound: only the replay together sees the pringles put down.
  EXPECT_TRUE(ssg::checkPlan(world, apart[1], goals[1]).empty());

  const std::vector<ssg::TaskPlan> in_turn = ssg::planTasks(world, planner, tasks, {});
  ASSERT_TRUE(in_turn[0].ok() && in_turn[1].ok()) << in_turn[1].message;
  EXPECT_EQ(in_turn[1].task, tasks[1].name);
  EXPECT_LT((in_turn[0].object_end.translation() - goals[0].translation()).norm(), 0.01);
  EXPECT_TRUE(in_turn[1].object_start.isApprox(world.objectPose("cereal")));
  EXPECT_TRUE(world.objectPose("pringles").isApprox(pringles_at));  // the World as it was
  const auto st = ssg::scheduleTasks(planner, in_turn);
  for (const auto& problems : ssg::checkPlans(world, in_turn, goals, st.offsets))
    EXPECT_TRUE(problems.empty()) << problems.front();
  // The grocery: the tea box packed beside the soup can.
  ssg::World grocery = load("grocery_four_arms");
  ssg::ManipulationPlanner gp(grocery);
  const auto packed = ssg::planTasks(grocery, gp, grocery.scene().tasks, {});
  ASSERT_TRUE(packed[0].ok() && packed[1].ok()) << packed[1].message;
  const auto gs = ssg::scheduleTasks(gp, packed);
  for (const auto& problems : ssg::checkPlans(grocery, packed, {grocery.scene().tasks[0].goal,
                                                                grocery.scene().tasks[1].goal}, gs.offsets))
    EXPECT_TRUE(problems.empty()) << problems.front();
  // A planner of another World plans none of these.
  EXPECT_THROW(ssg::planTasks(grocery, planner, grocery.scene().tasks, {}), std::invalid_argument);

  // One object there and back: the second task takes it where the first put it (r2 hands
  // it back to r1), after the first; the two replay sound together, each object's
  // grippers allowed by both.
  ssg::World parallel = load("planar_parallel");
  ssg::ManipulationPlanner pp(parallel);
  const ssg::TaskSpec there = parallel.scene().tasks.at(0);
  ASSERT_EQ(there.object, "o1");
  ssg::TaskSpec back = there;
  back.name = "back";
  back.goal = parallel.objectPose("o1");
  const auto twice = ssg::planTasks(parallel, pp, {there, back}, {});
  ASSERT_TRUE(twice[0].ok() && twice[1].ok()) << twice[1].message;
  EXPECT_EQ(ids(parallel, twice[1].sequence), (std::vector<std::string>{"r2/arm", "r1/arm"}));
  EXPECT_TRUE(twice[1].object_start.isApprox(twice[0].object_end));
  const auto ps = ssg::scheduleTasks(pp, twice);
  EXPECT_FALSE(ps.concurrent[1]);
  EXPECT_NEAR(ps.offsets[1], twice[0].end(), 1e-9);
  for (const auto& problems : ssg::checkPlans(parallel, twice, {there.goal, back.goal}, ps.offsets))
    EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(PlanCheck, AnArmInTwoTasksAtOnceIsNamed)
{
  // Two tasks that need one arm at the same time: the replay names them and stops there
  // (it cannot say where the arm is), and does not throw.
  const ssg::World world = load("planar_parallel");
  ssg::ManipulationPlanner planner(world);
  const ssg::TaskSpec& task = world.scene().tasks.at(0);
  const ssg::TaskPlan tp = planner.plan(task.object, task.goal, ssg::ManipulationOptions());
  ASSERT_TRUE(tp.ok()) << tp.message;
  const auto both = ssg::checkPlans(world, {tp, tp}, {task.goal, task.goal}, {0.0, 0.0});
  EXPECT_TRUE(both[0].empty()) << both[0].front();
  EXPECT_TRUE(says(both[1], "starts before its arm's leg before it ends"))
      << (both[1].empty() ? "sound" : both[1].front());

  // r1 stands still holding o1 while r2 comes to take it: a second task that has r1
  // take o2 then does not use r1 in two legs at once, but r1 would hold two objects.
  const auto receive = std::find_if(tp.legs.begin(), tp.legs.end(), [](const ssg::Leg& l) { return l.purpose == "receive"; });
  ASSERT_NE(receive, tp.legs.end());
  const int r1 = tp.sequence.front();
  ssg::TaskPlan other;
  other.task = "carry_o2";
  other.object = "o2";
  other.code = ssg::TaskCode::SUCCESS;
  other.sequence = {r1};
  ssg::Leg wait;
  wait.arm = r1;
  wait.kind = ssg::Leg::TRANSIT;
  wait.purpose = "pick";
  const std::vector<double> q = [&] {
    for (auto l = tp.legs.rbegin(); l != tp.legs.rend(); ++l)
      if (l->arm == r1 && l->end() <= receive->start_time + 1e-9)
        return l->trajectory.q.back();
    return std::vector<double>();
  }();
  ASSERT_FALSE(q.empty());
  wait.trajectory.t = {0.0, 0.1};
  wait.trajectory.q = {q, q};
  other.legs = {wait};
  other.events = {{ssg::GraspEvent::GRASP, r1, 0.1}};
  const auto held =
      ssg::checkPlans(world, {tp, other}, {task.goal, world.scene().tasks.at(1).goal}, {0.0, receive->start_time});
  EXPECT_TRUE(says(held[1], "r1/arm takes o2 at t ") && says(held[1], " s while it holds o1"))
      << (held[1].empty() ? "sound" : held[1].front());
}

namespace
{
/// Where every arm of @p tp is at plan time @p t (home before its first leg).
std::map<std::size_t, std::vector<double>> armsAt(const ssg::ManipulationPlanner& planner, const ssg::TaskPlan& tp,
                                                  double t)
{
  std::map<std::size_t, std::vector<double>> q;
  for (std::size_t a = 0; a < planner.world().arms().size(); ++a)
    q[a] = planner.home(a);
  for (const auto& leg : tp.legs)
    if (leg.start_time <= t)
      q[static_cast<std::size_t>(leg.arm)] = leg.trajectory.at(t - leg.start_time);
  return q;
}

/// Each arm's first leg in @p tp starts where @p start has it.
void expectStartsFrom(const ssg::TaskPlan& tp, const std::map<std::size_t, std::vector<double>>& start)
{
  std::set<int> seen;
  for (const auto& leg : tp.legs)
  {
    if (!seen.insert(leg.arm).second)
      continue;
    const auto& q0 = start.at(static_cast<std::size_t>(leg.arm));
    for (std::size_t j = 0; j < q0.size(); ++j)
      EXPECT_NEAR(leg.trajectory.q.front()[j], q0[j], 1e-9) << leg.purpose << ", joint " << j;
  }
}
}  // namespace

// What the execution monitor replans from: the arms where a run stopped, the object on
// its table or in a gripper.
TEST(Manipulation, ReplansFromWhereTheArmsStopped)
{
  const ssg::World world = load("movo_two_tables");
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  ssg::ManipulationOptions o;
  o.motion.seed = 3;
  const ssg::TaskPlan first = planner.plan(task.object, task.goal, o);
  ASSERT_TRUE(first.ok()) << first.message;
  const auto legOf = [&](const std::string& purpose) {
    return *std::find_if(first.legs.begin(), first.legs.end(), [&](const ssg::Leg& l) { return l.purpose == purpose; });
  };

  // Stopped half way to the pick: the object still on its table.
  {
    const ssg::Leg& pick = legOf("pick");
    ssg::ManipulationOptions from = o;
    from.start.joints = armsAt(planner, first, pick.start_time + 0.5 * pick.trajectory.duration());
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, from);
    ASSERT_TRUE(tp.ok()) << tp.message;
    EXPECT_EQ(ids(world, tp.sequence), ids(world, first.sequence));
    expectStartsFrom(tp, from.start.joints);
    ASSERT_FALSE(tp.events.empty());
    EXPECT_EQ(tp.events.front().kind, ssg::GraspEvent::GRASP);
    EXPECT_EQ(tp.events.front().arm, first.sequence.front());
    EXPECT_LT((tp.object_end.translation() - task.goal.translation()).norm(), 0.01);
  }
  // Stopped as it was to lift the object: the holder goes on with it, lifting it clear
  // first; the next arm's grasp is the plan's first event.
  {
    const ssg::Leg& lift = legOf("lift");
    ssg::ManipulationOptions from = o;
    from.start.joints = armsAt(planner, first, lift.start_time);
    from.start.holder = lift.arm;
    from.start.grasp = lift.grasp;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, from);
    ASSERT_TRUE(tp.ok()) << tp.message;
    EXPECT_EQ(ids(world, tp.sequence), ids(world, first.sequence));
    expectStartsFrom(tp, from.start.joints);
    EXPECT_EQ(tp.legs.front().purpose, "lift");
    EXPECT_EQ(tp.legs.front().kind, ssg::Leg::TRANSFER);
    ASSERT_FALSE(tp.events.empty());
    EXPECT_EQ(tp.events.front().kind, ssg::GraspEvent::GRASP);
    EXPECT_EQ(tp.events.front().arm, first.sequence.back());
    const ssg::CollisionWorld& cw = planner.collisionWorld();
    const int c = planner.collisionArm(static_cast<std::size_t>(lift.arm));
    const Eigen::Isometry3d held = cw.toolPose(c, from.start.joints.at(static_cast<std::size_t>(lift.arm))) * lift.grasp;
    EXPECT_LT((tp.object_start.translation() - held.translation()).norm(), 1e-9);
    EXPECT_LT((tp.object_end.translation() - task.goal.translation()).norm(), 0.01);
  }
  // Held by the arm that places it: no handoff left.
  {
    const ssg::Leg& to_goal = legOf("to goal");
    ssg::ManipulationOptions from = o;
    from.start.joints = armsAt(planner, first, to_goal.start_time + 0.5 * to_goal.trajectory.duration());
    from.start.holder = to_goal.arm;
    from.start.grasp = to_goal.grasp;
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, from);
    ASSERT_TRUE(tp.ok()) << tp.message;
    EXPECT_EQ(ids(world, tp.sequence), std::vector<std::string>{world.arms()[to_goal.arm].id});
    EXPECT_TRUE(tp.meet_points.empty());
    ASSERT_FALSE(tp.events.empty());
    EXPECT_EQ(tp.events.front().kind, ssg::GraspEvent::RELEASE);
    EXPECT_LT((tp.object_end.translation() - task.goal.translation()).norm(), 0.01);
  }
  // Bad starts are refused, naming what is wrong.
  {
    ssg::ManipulationOptions from = o;
    from.start.joints[0] = {0.0};
    const ssg::TaskPlan tp = planner.plan(task.object, task.goal, from);
    EXPECT_EQ(tp.code, ssg::TaskCode::INVALID_INPUT);
    EXPECT_NE(tp.message.find("joints, given 1"), std::string::npos) << tp.message;
    from.start.joints.clear();
    from.start.holder = 7;
    EXPECT_EQ(planner.plan(task.object, task.goal, from).code, ssg::TaskCode::INVALID_INPUT);
  }
  // The planner is as it was: the first plan again.
  const ssg::TaskPlan again = planner.plan(task.object, task.goal, o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.legs.size(), first.legs.size());
}
