// What perception adds to the map: the detections that are none of the objects to be
// manipulated, none of the map's bodies and nothing the robots hold, counted once seen in
// three frames, grown when they show more, gone when missed in five; and the
// objects to be manipulated known by their shapes, posed as the scene's models are.
#include <gtest/gtest.h>

#include <cmath>

#include "ssg_perception/perceived_obstacles.h"
#include "ssg_perception/segmentation.h"

namespace
{
ssg::Obstacle box(const std::string& id, double x, double y, double z, double sx = 0.1, double sy = 0.1,
                  double sz = 0.1)
{
  return ssg::Obstacle{id, ssg::Shape{ssg::Shape::BOX, {sx, sy, sz}}, Eigen::Isometry3d(Eigen::Translation3d(x, y, z))};
}
}  // namespace

TEST(PerceivedObstacles, CountedWhenSeenInThreeFramesGoneWhenMissedInFive)
{
  ssg_perception::PerceivedObstacles p;
  const std::vector<ssg::Obstacle> none;
  const auto b = box("object_3", 1.0, 0.2, 0.8);
  EXPECT_FALSE(p.update({b}, none, none));
  EXPECT_FALSE(p.update({b}, none, none));
  EXPECT_TRUE(p.update({b}, none, none));  // the third frame running
  ASSERT_EQ(p.obstacles().size(), 1u);
  const std::string id = p.obstacles()[0].id;
  EXPECT_EQ(id.rfind("obstacle_", 0), 0u) << id;
  // the noise of each frame changes nothing, nor does a new tracker id, nor a frame that
  // shows less of it (an arm in front); one that shows 3 cm more does once that holds for
  // three frames running (not a glimpse), and it is then all that was seen of it
  EXPECT_FALSE(p.update({box("object_9", 1.005, 0.2, 0.8, 0.105)}, none, none));
  EXPECT_NEAR(p.obstacles()[0].center().x(), 1.0, 1e-12);
  EXPECT_FALSE(p.update({box("object_3", 1.0, 0.2, 0.8, 0.04)}, none, none));
  EXPECT_FALSE(p.update({box("object_3", 1.03, 0.2, 0.8)}, none, none));
  EXPECT_FALSE(p.update({box("object_3", 1.0, 0.2, 0.8)}, none, none));  // (back: the count starts again)
  EXPECT_FALSE(p.update({box("object_3", 1.03, 0.2, 0.8)}, none, none));
  EXPECT_FALSE(p.update({box("object_3", 1.03, 0.2, 0.8)}, none, none));
  EXPECT_TRUE(p.update({box("object_3", 1.03, 0.2, 0.8)}, none, none));
  EXPECT_NEAR(p.obstacles()[0].center().x(), 1.015, 1e-9);
  EXPECT_NEAR(p.obstacles()[0].shape.dimensions[0], 0.13, 1e-9);
  EXPECT_NEAR(p.obstacles()[0].shape.dimensions[1], 0.1, 1e-9);
  EXPECT_EQ(p.obstacles()[0].id, id);
  // missed (an arm in the way) for four frames: still there; the fifth: gone
  for (int k = 0; k < 4; ++k)
    EXPECT_FALSE(p.update({}, none, none));
  EXPECT_EQ(p.obstacles().size(), 1u);
  EXPECT_TRUE(p.update({}, none, none));
  EXPECT_TRUE(p.obstacles().empty());
  // seen twice, missed once (an arm in front), seen again: it counts
  p.update({b}, none, none);
  p.update({b}, none, none);
  EXPECT_FALSE(p.update({}, none, none));
  EXPECT_TRUE(p.update({b}, none, none));
  EXPECT_EQ(p.obstacles().size(), 1u);
  // a glimpse, then nothing there for five frames: forgotten, never counted
  ssg_perception::PerceivedObstacles q;
  q.update({box("object_7", 0.5, 0.5, 0.8)}, none, none);
  for (int k = 0; k < 5; ++k)
    EXPECT_FALSE(q.update({}, none, none));
  EXPECT_FALSE(q.update({box("object_7", 0.5, 0.5, 0.8)}, none, none));
  EXPECT_FALSE(q.update({box("object_7", 0.5, 0.5, 0.8)}, none, none));
  EXPECT_TRUE(q.obstacles().empty());
}

TEST(PerceivedObstacles, OneTheOctreeStillHoldsIsHiddenNotGone)
{
  ssg_perception::PerceivedObstacles p;
  const std::vector<ssg::Obstacle> none;
  const auto b = box("object_0", 1.0, 0.2, 0.8);
  for (int k = 0; k < 3; ++k)
    p.update({b}, none, none);
  ASSERT_EQ(p.obstacles().size(), 1u);
  bool in_octree = true;
  const auto still_there = [&](const ssg::Obstacle& o) {
    EXPECT_NEAR(o.center().x(), 1.0, 1e-12);
    return in_octree;
  };
  for (int k = 0; k < 20; ++k)  // hidden, the octree not cleared there
    EXPECT_FALSE(p.update({}, none, none, still_there));
  EXPECT_EQ(p.obstacles().size(), 1u);
  in_octree = false;  // the rays went through where it stood
  for (int k = 0; k < 4; ++k)
    EXPECT_FALSE(p.update({}, none, none, still_there));
  EXPECT_TRUE(p.update({}, none, none, still_there));
  EXPECT_TRUE(p.obstacles().empty());
}

TEST(PerceivedObstacles, TheMapsBodiesAndWhatTheRobotsTouchAreNone)
{
  ssg_perception::PerceivedObstacles p;
  const std::vector<ssg::Obstacle> map{box("can1", 1.0, -0.2, 0.8)};
  const std::vector<ssg::Obstacle> gripper{box("movo/left_ee_link", 0.5, 0.5, 0.9, 0.05, 0.05, 0.05)};
  const std::vector<ssg::Obstacle> seen{box("object_0", 1.01, -0.2, 0.8),   // the map's can1
                                        box("object_1", 0.55, 0.5, 0.9),    // in the left gripper
                                        box("object_2", 0.8, 0.0, 0.8)};    // new
  for (int k = 0; k < 3; ++k)
    p.update(seen, map, gripper);
  ASSERT_EQ(p.obstacles().size(), 1u);
  EXPECT_NEAR(p.obstacles()[0].center().x(), 0.8, 1e-12);
}

TEST(PerceivedObstacles, APartOfAnObjectFoundBeforeIsThatObject)
{
  const ssg::Obstacle pringles{"pringles", ssg::Shape{ssg::Shape::CYLINDER, {0.035, 0.12}},
                               Eigen::Isometry3d(Eigen::Translation3d(0.9, 0.5, 0.8))};
  // half of it, an arm in front: a thinner box where it stood
  EXPECT_TRUE(ssg_perception::partOfKnownObject(box("object_4", 0.91, 0.5, 0.78, 0.02, 0.07, 0.08), {pringles}));
  EXPECT_FALSE(ssg_perception::partOfKnownObject(box("object_5", 0.73, 0.46, 0.82), {pringles}));
}

namespace
{
/// A detection: @p shape at @p x, y, z, its points a 1 cm grid on its box round it.
ssg_perception::DetectedObject detected(const ssg::Shape& shape, double x, double y, double z)
{
  ssg_perception::DetectedObject d;
  d.shape = shape;
  d.pose = Eigen::Translation3d(x, y, z);
  const double r = shape.type == ssg::Shape::BOX ? shape.dimensions[0] / 2 : shape.dimensions[0];
  for (double dx = -r; dx <= r + 1e-9; dx += 0.01)
    for (double dy = -r; dy <= r + 1e-9; dy += 0.01)
      d.cloud.emplace_back(static_cast<float>(x + dx), static_cast<float>(y + dy), static_cast<float>(z));
  return d;
}
}  // namespace

TEST(PerceivedObstacles, AFrameSortedIntoTheObjectsToMoveAndTheObstacles)
{
  ssg::BodySpec pringles;
  pringles.name = "pringles";
  pringles.shape = ssg::Shape{ssg::Shape::CYLINDER, {0.035, 0.12}};
  const ssg::Shape box10{ssg::Shape::BOX, {0.1, 0.1, 0.1}};
  ssg_perception::Segmentation seg;
  seg.objects = {detected(ssg::Shape{ssg::Shape::CYLINDER, {0.034, 0.121}}, 0.9, 0.5, 0.8),  // the pringles
                 detected(box10, 0.7, 0.0, 0.79),                                          // an obstacle
                 detected(box10, 0.4, -0.5, 0.9)};                                         // in a gripper
  seg.loose = {detected(box10, 0.2, 0.8, 0.3),   // on the floor
               detected(box10, 0.0, 0.0, 1.06)};  // against a link (4 cm below it)
  const std::vector<std::string> ids{"object_0", "object_1", "object_2", "object_3", "object_4"};
  const std::vector<ssg::Obstacle> self{box("movo/torso", 0.0, 0.0, 1.2, 0.2, 0.2, 0.2)};
  const std::vector<ssg::Obstacle> tips{
      ssg::Obstacle{"", ssg::Shape{ssg::Shape::SPHERE, {0.15}}, Eigen::Isometry3d(Eigen::Translation3d(0.4, -0.45, 0.95))}};
  std::map<std::string, ssg::Obstacle> last_found;
  auto f = ssg_perception::sortFrame(seg, ids, {pringles}, last_found, self, tips);
  ASSERT_EQ(f.models, (std::vector<std::string>{"pringles", "", ""}));
  EXPECT_EQ(f.objects[0].shape.dimensions, pringles.shape.dimensions);  // as its model has it
  ASSERT_EQ(last_found.count("pringles"), 1u);
  ASSERT_EQ(f.obstacles.size(), 2u);
  EXPECT_EQ(f.obstacles[0].id, "object_1");
  EXPECT_EQ(f.obstacles[1].id, "object_3");
  // the octree leaves out the pringles, the ball round the tip and the box in it
  EXPECT_EQ(f.held_out.size(), 3u);
  // the next frame, an arm half in front of the pringles: a thinner box where it stood is it
  seg.objects = {detected(ssg::Shape{ssg::Shape::BOX, {0.07, 0.02, 0.12}}, 0.91, 0.5, 0.8)};
  seg.loose.clear();
  f = ssg_perception::sortFrame(seg, {"object_5"}, {pringles}, last_found, self, tips);
  EXPECT_EQ(f.models, (std::vector<std::string>{""}));
  EXPECT_TRUE(f.obstacles.empty());
  EXPECT_EQ(f.held_out.size(), 3u);  // (the pringles where last found, the tip, the part)
  EXPECT_THROW(ssg_perception::sortFrame(seg, {}, {pringles}, last_found, self, tips), std::invalid_argument);
}

TEST(PerceivedObstacles, ModelsByShapeAndPosedAsTheScenesAre)
{
  const std::vector<ssg::Shape> models{ssg::Shape{ssg::Shape::CYLINDER, {0.035, 0.12}},
                                       ssg::Shape{ssg::Shape::BOX, {0.06, 0.14, 0.20}}};
  EXPECT_EQ(ssg_perception::matchingModel(ssg::Shape{ssg::Shape::CYLINDER, {0.034, 0.121}}, models), 0);
  // a detection's x runs along its longer side
  EXPECT_EQ(ssg_perception::matchingModel(ssg::Shape{ssg::Shape::BOX, {0.143, 0.063, 0.201}}, models), 1);
  EXPECT_EQ(ssg_perception::matchingModel(ssg::Shape{ssg::Shape::BOX, {0.10, 0.10, 0.16}}, models), -1);
  EXPECT_EQ(ssg_perception::matchingModel(ssg::Shape{ssg::Shape::CYLINDER, {0.035, 0.16}}, models), -1);
  // the cereal seen with its long side along the world's x: the model (its x the short
  // side) turned a quarter, so that its 14 cm side lies along the world's x too
  const Eigen::Isometry3d seen(Eigen::Translation3d(0.3, 1.0, 0.84));
  const Eigen::Isometry3d pose = ssg_perception::poseForModel(seen, models[1]);
  EXPECT_TRUE(pose.translation().isApprox(seen.translation()));
  EXPECT_NEAR(std::abs((pose.linear() * Eigen::Vector3d::UnitY()).x()), 1.0, 1e-9);
  EXPECT_TRUE(ssg_perception::poseForModel(seen, models[0]).isApprox(seen));
}
