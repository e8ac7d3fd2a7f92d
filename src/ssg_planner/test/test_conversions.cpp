// Message conversions round-trip without a master, and malformed messages are refused
// with a message that names the field.
#include <gtest/gtest.h>

#include <limits>
#include <set>

#include "ssg_planner/conversions.h"
#include "ssg_planner/markers.h"
#include "test_helpers.h"

namespace
{
ssg::Obstacle shape(const std::string& id, ssg::Shape::Type t, std::vector<double> d, const Eigen::Vector3d& p)
{
  ssg::Obstacle o;
  o.id = id;
  o.shape.type = t;
  o.shape.dimensions = std::move(d);
  o.pose = Eigen::Isometry3d::Identity();
  o.pose.translation() = p;
  o.pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return o;
}
}  // namespace

TEST(Conversions, ObstaclesRoundTrip)
{
  const std::vector<ssg::Obstacle> in = {shape("b", ssg::Shape::BOX, {0.1, 0.2, 0.3}, {1, 2, 3}),
                                         shape("c", ssg::Shape::CYLINDER, {0.05, 0.4}, {0, 1, 0}),
                                         shape("s", ssg::Shape::SPHERE, {0.07}, {-1, 0, 2})};
  ssg_msgs::ObstacleArray msg;
  for (const auto& o : in)
    msg.obstacles.push_back(ssg::toMsg(o));
  // SolidPrimitive keeps a cylinder as [height, radius].
  EXPECT_DOUBLE_EQ(msg.obstacles[1].shape.dimensions[shape_msgs::SolidPrimitive::CYLINDER_HEIGHT], 0.4);
  std::vector<ssg::Obstacle> out;
  std::string error;
  ASSERT_TRUE(ssg::fromMsg(msg, out, error)) << error;
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
  {
    EXPECT_EQ(out[i].id, in[i].id);
    EXPECT_EQ(out[i].shape.type, in[i].shape.type);
    EXPECT_EQ(out[i].shape.dimensions, in[i].shape.dimensions);
    EXPECT_TRUE(out[i].pose.isApprox(in[i].pose, 1e-12));
  }
}

TEST(Conversions, MalformedObstaclesAreRefused)
{
  const ssg_msgs::Obstacle good = ssg::toMsg(shape("b", ssg::Shape::BOX, {0.1, 0.2, 0.3}, {1, 2, 3}));
  auto refuse = [&](ssg_msgs::Obstacle bad, const std::string& needle) {
    ssg_msgs::ObstacleArray msg;
    msg.obstacles = {good, bad};
    std::vector<ssg::Obstacle> out = {shape("keep", ssg::Shape::SPHERE, {1.0}, {0, 0, 0})};
    std::string error;
    EXPECT_FALSE(ssg::fromMsg(msg, out, error));
    EXPECT_NE(error.find(needle), std::string::npos) << error;
    ASSERT_EQ(out.size(), 1u);  // left as it was
    EXPECT_EQ(out[0].id, "keep");
  };
  auto b = good;
  b.id = "nan";
  b.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  refuse(b, "obstacles[1] ('nan').pose: position");
  b = good;
  b.id = "q";
  b.pose.orientation.w = 3.0;
  refuse(b, "not a unit quaternion");
  b = good;
  b.id = "t";
  b.shape.type = 42;
  refuse(b, "shape.type 42");
  b = good;
  b.id = "d";
  b.shape.dimensions = {0.1};
  refuse(b, "expected 3 values");
  b = good;
  b.id = "neg";
  b.shape.dimensions = {0.1, -1, 0.1};
  refuse(b, "finite and positive");
  b = good;  // same id twice
  refuse(b, "duplicate");
  b = good;
  b.id = "";
  refuse(b, "id is empty");
}

TEST(Conversions, GraphMessageCarriesNodesEdgesAndChanges)
{
  ssg::SharedSpaceGraph g;
  ssg::ArmDescription a;
  a.id = "r1/arm";
  a.robot = "r1";
  a.arm = "arm";
  a.sphere.radius = 0.3;
  g.addArm(a);
  a.id = "r2/arm";
  a.robot = "r2";
  a.base_pose.translation() = Eigen::Vector3d(0.5, 0, 0);
  a.mobile = true;
  g.addArm(a);
  const auto ch = g.build();
  const auto m = ssg::toMsg(g, ch, {}, "world", ros::Time(12.5));
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.version, 1u);
  ASSERT_EQ(m.nodes.size(), 2u);
  EXPECT_EQ(m.nodes[1].id, "r2/arm");
  EXPECT_TRUE(m.nodes[1].mobile);
  EXPECT_DOUBLE_EQ(m.nodes[1].base_pose.position.x, 0.5);
  EXPECT_DOUBLE_EQ(m.nodes[1].reach_radius, 0.3);
  ASSERT_EQ(m.edges.size(), 1u);
  EXPECT_EQ(m.edges_added, std::vector<std::uint32_t>{0});
  EXPECT_NEAR(m.edges[0].shared_center.x, 0.25, 1e-12);

  const auto markers = ssg::graphMarkers(g, {}, "world", ros::Time(1.0));
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETEALL);
  bool has_edges = false;
  for (const auto& mk : markers.markers)
    has_edges |= mk.ns == "edges" && mk.points.size() == 2;
  EXPECT_TRUE(has_edges);
}

TEST(Conversions, PoseRoundTrip)
{
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(1, -2, 3);
  p.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  Eigen::Isometry3d q;
  std::string error;
  ASSERT_TRUE(ssg::fromMsg(ssg::toMsg(p), q, error));
  EXPECT_TRUE(q.isApprox(p, 1e-12));
  EXPECT_TRUE(ssg::fromMsg(ssg::toTransform(p)).isApprox(p, 1e-12));
}

// A trajectory message and back: velocities only where the message gives them.
TEST(Conversions, TrajectoryRoundTrip)
{
  ssg::Trajectory tr;
  tr.joint_names = {"r1/joint_1", "r1/joint_2"};
  tr.t = {0.0, 0.5, 1.25};
  tr.q = {{0.0, 0.1}, {0.2, 0.3}, {0.4, 0.5}};
  const auto m = ssg::toMsg(tr);
  for (const auto& p : m.points)
    EXPECT_TRUE(p.velocities.empty());
  auto back = ssg::fromMsg(m);
  EXPECT_EQ(back.joint_names, tr.joint_names);
  EXPECT_EQ(back.t, tr.t);
  EXPECT_EQ(back.q, tr.q);
  EXPECT_TRUE(back.v.empty());

  tr.v = {{0.0, 0.0}, {0.4, 0.4}, {0.0, 0.0}};
  back = ssg::fromMsg(ssg::toMsg(tr));
  EXPECT_EQ(back.v, tr.v);
  auto partial = ssg::toMsg(tr);
  partial.points[0].velocities.clear();
  back = ssg::fromMsg(partial);
  ASSERT_EQ(back.v.size(), 3u);
  EXPECT_TRUE(back.v[0].empty());
  EXPECT_EQ(back.v[1], tr.v[1]);
}

TEST(Conversions, PlanningSceneGoesToTheArmPlannerAndBadScenesAreRefused)
{
  ssg::WorldOptions wo;
  wo.cache_dir = ssg_test::tempDir() + "/reach";
  const ssg::World world = ssg::World::load(ssg_test::scenesDir() + "/planar3dof_2arm.yaml", wo);
  // The caller: r1 holds the puck and may touch r2's tool link; r2 stands elsewhere.
  ssg::ManipulationPlanner caller(world);
  ssg::CollisionWorld& cw = caller.collisionWorld();
  const int r1 = caller.collisionArm(0), r2 = caller.collisionArm(1);
  cw.setConfiguration(r2, {0.4, -0.3, 0.2});
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.translation() = Eigen::Vector3d(0.01, 0.0, 0.0);
  cw.attach(r1, "puck", world.scene().object("puck")->shape, grasp);
  cw.allow("r1/tool_link", "r2/tool_link");
  const auto req = ssg::toPlanArmMotion(world, caller, {0, 0, 0}, {0.1, 0.1, 0.1}, ssg::PlanOptions());
  ASSERT_EQ(req.held.size(), 1u);
  EXPECT_EQ(req.held[0].arm, "r1/arm");
  EXPECT_TRUE(req.objects.empty());  // the one object is held
  ASSERT_EQ(req.allowed_a.size(), cw.allowedBeyond(caller.builtAllowed()).size());
  EXPECT_EQ(req.others.name.size(), 6u);

  // The arm planner's side: the same scene, as built, then the request's.
  ssg::ManipulationPlanner callee(world);
  std::string error;
  ASSERT_TRUE(ssg::applyPlanningScene(world, callee, req, error)) << error;
  ssg::CollisionWorld& other = callee.collisionWorld();
  ssg::Obstacle held;
  ASSERT_TRUE(other.heldObject(callee.collisionArm(0), held));
  EXPECT_EQ(held.id, "puck");
  EXPECT_TRUE(held.pose.isApprox(grasp, 1e-12));
  EXPECT_TRUE(other.allowed("r1/tool_link", "r2/tool_link"));
  EXPECT_EQ(other.allowedBeyond(callee.builtAllowed()), cw.allowedBeyond(caller.builtAllowed()));
  callee.restore();
  EXPECT_FALSE(other.holding(callee.collisionArm(0)));
  EXPECT_FALSE(other.allowed("r1/tool_link", "r2/tool_link"));

  // Bad scenes name the field and leave the world as built.
  auto bad = req;
  bad.held[0].arm = "r9/arm";
  EXPECT_FALSE(ssg::applyPlanningScene(world, callee, bad, error));
  EXPECT_NE(error.find("held[0].arm"), std::string::npos) << error;
  bad = req;
  bad.held[0].object.id = "anvil";
  EXPECT_FALSE(ssg::applyPlanningScene(world, callee, bad, error));
  EXPECT_NE(error.find("held[0].object"), std::string::npos) << error;
  bad = req;
  bad.allowed_b.pop_back();
  EXPECT_FALSE(ssg::applyPlanningScene(world, callee, bad, error));
  EXPECT_NE(error.find("allowed_a and allowed_b"), std::string::npos) << error;
  EXPECT_FALSE(other.holding(callee.collisionArm(0)));

  // The answer back: the trajectory's points are the path.
  ssg_msgs::PlanArmMotion::Response res;
  res.result.val = ssg_msgs::ResultCode::SUCCESS;
  res.trajectory.joint_names = {"r1/joint1", "r1/joint2", "r1/joint3"};
  res.trajectory.points.resize(2);
  res.trajectory.points[1].time_from_start = ros::Duration(0.5);
  res.trajectory.points[0].positions = {0, 0, 0};
  res.trajectory.points[1].positions = {0.1, 0.1, 0.1};
  const ssg::PlanResult r = ssg::fromPlanArmMotion(res);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.trajectory.joint_names[0], "joint1");
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_DOUBLE_EQ(r.trajectory.t[1], 0.5);
  res.trajectory.points.clear();
  EXPECT_FALSE(ssg::fromPlanArmMotion(res).ok());  // SUCCESS with nothing in it
}

TEST(Conversions, APlanNamesEachJointByItsRobot)
{
  // The grocery's two FANUCs both have a joint_1: in the plan message each leg's joints
  // are "<robot>/<joint>", as the arm planners name them, in the arm's joint order.
  ssg::WorldOptions wo;
  wo.cache_dir = ssg_test::tempDir() + "/reach";
  const ssg::World world = ssg::World::load(ssg_test::scenesDir() + "/grocery_four_arms.yaml", wo);
  ssg::ManipulationPlanner planner(world);
  const auto& task = world.scene().tasks.at(0);
  const ssg::TaskPlan tp = planner.plan(task.object, task.goal, ssg::ManipulationOptions());
  ASSERT_TRUE(tp.ok()) << tp.message;
  const ssg_msgs::ManipulationPlan m = ssg::toMsg(world, tp);
  ASSERT_EQ(m.legs.size(), tp.legs.size());
  std::set<std::string> fanuc_joints;
  for (std::size_t k = 0; k < m.legs.size(); ++k)
  {
    const ssg::WorldArm& arm = world.arms()[static_cast<std::size_t>(tp.legs[k].arm)];
    const std::string robot = world.scene().robots[arm.robot].name;
    const auto& names = arm.chain->jointNames();
    ASSERT_EQ(m.legs[k].trajectory.joint_names.size(), names.size());
    for (std::size_t j = 0; j < names.size(); ++j)
    {
      EXPECT_EQ(m.legs[k].trajectory.joint_names[j], robot + "/" + names[j]);
      if (robot.rfind("fanuc", 0) == 0)
        fanuc_joints.insert(m.legs[k].trajectory.joint_names[j]);
    }
  }
  EXPECT_TRUE(fanuc_joints.count("fanuc_a/joint_1") && fanuc_joints.count("fanuc_b/joint_1"));
  // Its grasps and releases, in time order, by arm id.
  ASSERT_EQ(m.events.size(), tp.events.size());
  ASSERT_FALSE(m.events.empty());
  EXPECT_EQ(m.events.front().kind, ssg_msgs::GraspEvent::GRASP);
  EXPECT_EQ(m.events.front().arm, world.arms()[static_cast<std::size_t>(tp.sequence.front())].id);
  EXPECT_EQ(m.events.back().kind, ssg_msgs::GraspEvent::RELEASE);
  for (std::size_t k = 1; k < m.events.size(); ++k)
    EXPECT_LE(m.events[k - 1].time, m.events[k].time);
}

TEST(Conversions, AStartStateNamesWhatIsWrongWithIt)
{
  ssg::WorldOptions wo;
  wo.cache_dir = ssg_test::tempDir() + "/reach";
  const ssg::World world = ssg::World::load(ssg_test::scenesDir() + "/grocery_four_arms.yaml", wo);
  std::size_t fanuc_b = 0;
  for (std::size_t a = 0; a < world.arms().size(); ++a)
    if (world.arms()[a].id == "fanuc_b/arm")
      fanuc_b = a;
  sensor_msgs::JointState js;
  for (const auto& j : world.arms()[fanuc_b].chain->jointNames())
  {
    js.name.push_back("fanuc_b/" + j);
    js.position.push_back(0.1);
  }
  geometry_msgs::Pose grasp;
  grasp.orientation.w = 1.0;
  ssg::ManipulationOptions::Start st;
  std::string why;
  ASSERT_TRUE(ssg::startFromMsg(world, js, "fanuc_b/arm", grasp, st, why)) << why;
  ASSERT_EQ(st.joints.size(), 1u);
  EXPECT_EQ(st.joints.at(fanuc_b), std::vector<double>(js.name.size(), 0.1));
  EXPECT_EQ(st.holder, static_cast<int>(fanuc_b));
  const auto refused = [&](sensor_msgs::JointState j, const std::string& holder, const std::string& says) {
    ssg::ManipulationOptions::Start s;
    std::string e;
    EXPECT_FALSE(ssg::startFromMsg(world, j, holder, grasp, s, e)) << says;
    EXPECT_NE(e.find(says), std::string::npos) << e;
  };
  refused(js, "fanuc_c/arm", "holder: no arm fanuc_c/arm");
  auto bad = js;
  bad.name[0] = "fanuc_b/joint_9";
  refused(bad, "", "some of its joints but not fanuc_b/joint_1");
  // Other joints (a gripper's, say) are left out.
  bad = js;
  bad.name.push_back("fanuc_b/finger_joint");
  bad.position.push_back(0.01);
  EXPECT_TRUE(ssg::startFromMsg(world, bad, "", grasp, st, why)) << why;
  EXPECT_EQ(st.joints.size(), 1u);
  bad = js;
  bad.position[2] = std::nan("");
  refused(bad, "", "joint fanuc_b/joint_3 is not finite");
  bad = js;
  bad.name.pop_back();
  bad.position.pop_back();
  refused(bad, "", "some of its joints but not fanuc_b/joint_6");
  bad = js;
  bad.name[1] = bad.name[0];
  refused(bad, "", "named twice");
  bad = js;
  bad.position.pop_back();
  refused(bad, "", "names but");
}
