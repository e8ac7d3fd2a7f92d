// Scene files: every shipped scene loads; every kind of bad input fails at load with
// the file, the key path and the reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "ssg_core/scene.h"
#include "ssg_core/world.h"
#include "test_helpers.h"

using ssg::SceneError;

namespace
{
const char* VALID = R"(name: tiny
frame: world
graph: {reach_model: sphere, weight: hops}
robots:
  - name: r1
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, home: [0.0]}
  - name: r2
    model: planar_arm
    base_pose: {xyz: [0.5, 0, 0], quat: [0, 0, 0, 1]}
    mobile: true
    arms:
      - {name: arm, root: base_link, tip: tool_link}
bodies:
  - {name: box1, shape: box, dimensions: [0.1, 0.1, 0.1], pose: {xyz: [0.2, 0.2, 0]}}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.2, 0, 0]}, mass: 0.05}
cameras:
  - {name: cam, parent: world, pose: {xyz: [0, 0, 2]}, width: 64, height: 48, fov: 1.0, range: [0.3, 4.0], rate: 5}
tasks:
  - {name: t1, object: puck, goal: {xyz: [0.7, 0, 0]}}
disturbances:
  - {t: 1.0, action: move_base, target: r2, pose: {xyz: [0.6, 0, 0]}}
  - t: 2.0
    action: add_obstacle
    body: {name: newbox, shape: sphere, dimensions: [0.05], pose: {xyz: [0.3, 0, 0]}}
  - {t: 3.0, action: remove_obstacle, target: newbox}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture text lacks: " << from;
  if (pos != std::string::npos)
    text.replace(pos, from.size(), to);
  return text;
}

/// Loads @p text (as a scene file) and returns the error message, or "" when it loads.
std::string loadError(const std::string& text, bool world = false)
{
  static int counter = 0;
  const std::string file = ssg_test::writeFile("scene" + std::to_string(counter++) + ".yaml", text);
  try
  {
    if (world)
    {
      ssg::WorldOptions o;
      o.robots_dir = ssg_test::robotsDir();
      o.cache_dir.clear();
      ssg::World::load(file, o);
    }
    else
      ssg::loadScene(file, ssg_test::robotsDir());
  }
  catch (const SceneError& e)
  {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file, 0), 0u) << "the error does not start with the file name: " << what;
    return what;
  }
  return "";
}

void expectError(const std::string& text, const std::string& path, const std::string& reason, bool world = false)
{
  const std::string e = loadError(text, world);
  ASSERT_FALSE(e.empty()) << "expected an error at " << path;
  EXPECT_NE(e.find(": " + path + ": "), std::string::npos) << "key path '" << path << "' not in: " << e;
  EXPECT_NE(e.find(reason), std::string::npos) << "reason '" << reason << "' not in: " << e;
}
}  // namespace

TEST(Scene, ValidSceneLoadsEveryField)
{
  const std::string file = ssg_test::writeFile("valid.yaml", VALID);
  const ssg::Scene s = ssg::loadScene(file, ssg_test::robotsDir());
  EXPECT_EQ(s.name, "tiny");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].args.at("links"), "0.3");
  EXPECT_FALSE(s.robots[0].mobile);
  EXPECT_TRUE(s.robots[1].mobile);
  EXPECT_EQ(s.robots[1].base_frame, "r2/base_link");
  EXPECT_NEAR(s.robots[1].base_pose.translation().x(), 0.5, 1e-12);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].shape.type, ssg::Shape::BOX);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(s.objects[0].mass, 0.05);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].width, 64);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_EQ(s.tasks[0].object, "puck");
  ASSERT_EQ(s.disturbances.size(), 3u);
  EXPECT_EQ(s.disturbances[1].action, ssg::DisturbanceSpec::ADD_OBSTACLE);
  EXPECT_EQ(s.disturbances[1].body->shape.type, ssg::Shape::SPHERE);
}

TEST(Scene, EveryShippedSceneLoadsWithItsModels)
{
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(ssg_test::scenesDir()))
  {
    if (e.path().extension() != ".yaml")
      continue;
    ++count;
    SCOPED_TRACE(e.path().string());
    ssg::WorldOptions o;
    o.cache_dir.clear();
    EXPECT_NO_THROW({
      const ssg::World w = ssg::World::load(e.path().string(), o);
      EXPECT_GT(w.graph().nodes().size(), 0u);
      EXPECT_FALSE(w.scene().tasks.empty());
    });
  }
  EXPECT_GE(count, 9);
}

TEST(Scene, UnknownKeys)
{
  expectError(replaced(VALID, "frame: world", "frame: world\ncolour: red"), "colour", "unknown key");
  expectError(replaced(VALID, "mobile: true", "mobile: true\n    speed: 3"), "robots[1].speed", "unknown key");
  expectError(replaced(VALID, "rpy: [0, 0, 0]}", "rpy: [0, 0, 0], scale: 2}"), "robots[0].base_pose.scale",
              "unknown key");
}

TEST(Scene, MissingFields)
{
  expectError(replaced(VALID, "name: tiny\n", ""), "name", "missing required key");
  expectError(replaced(VALID, "    model: planar_arm\n    args", "    args"), "robots[0].model",
              "missing required key");
  expectError(replaced(VALID, "{name: arm, root: base_link, tip: tool_link}", "{name: arm, root: base_link}"),
              "robots[1].arms[0].tip", "missing required key");
  expectError(replaced(VALID, "{xyz: [0.2, 0.2, 0]}", "{rpy: [0, 0, 0]}"), "bodies[0].pose.xyz",
              "missing required key");
}

TEST(Scene, MistypedFields)
{
  expectError(replaced(VALID, "xyz: [0.5, 0, 0]", "xyz: [0.5, zero, 0]"), "robots[1].base_pose.xyz[1]",
              "expected a number");
  expectError(replaced(VALID, "xyz: [0.5, 0, 0]", "xyz: [0.5, 0]"), "robots[1].base_pose.xyz",
              "expected a list of 3 numbers");
  expectError(replaced(VALID, "mobile: true", "mobile: sometimes"), "robots[1].mobile", "expected true or false");
  expectError(replaced(VALID, "width: 64", "width: 6.5"), "cameras[0].width", "positive whole number");
  expectError(replaced(VALID, "args: {links: \"0.3\"}", "args: [0.3]"), "robots[0].args", "expected a mapping");
  expectError(replaced(VALID, "  - {name: box1, shape: box, dimensions: [0.1, 0.1, 0.1], pose: {xyz: [0.2, 0.2, 0]}}",
                       "  {name: box1}"),
              "bodies", "expected a list");
  expectError(replaced(VALID, "dimensions: [0.1, 0.1, 0.1]", "dimensions: [0.1, 0.1]"), "bodies[0].dimensions",
              "expected a list of 3 numbers");
  expectError(replaced(VALID, "dimensions: [0.1, 0.1, 0.1]", "dimensions: [0.1, -0.1, 0.1]"),
              "bodies[0].dimensions[1]", "positive");
  expectError(replaced(VALID, "shape: box", "shape: cone"), "bodies[0].shape", "unknown shape 'cone'");
  expectError(replaced(VALID, "weight: hops", "weight: heavy"), "graph.weight", "unknown weight");
}

TEST(Scene, NonFiniteNumbers)
{
  expectError(replaced(VALID, "xyz: [0.5, 0, 0]", "xyz: [.nan, 0, 0]"), "robots[1].base_pose.xyz[0]",
              "finite number");
  expectError(replaced(VALID, "xyz: [0.7, 0, 0]", "xyz: [0.7, .inf, 0]"), "tasks[0].goal.xyz[1]", "finite number");
  expectError(replaced(VALID, "mass: 0.05", "mass: -.inf"), "objects[0].mass", "finite number");
}

TEST(Scene, NonUnitQuaternion)
{
  expectError(replaced(VALID, "quat: [0, 0, 0, 1]", "quat: [0, 0, 0.5, 1]"), "robots[1].base_pose.quat",
              "unit norm");
  expectError(replaced(VALID, "quat: [0, 0, 0, 1]", "quat: [0, 0, 0, 1], rpy: [0, 0, 0]"), "robots[1].base_pose",
              "either rpy or quat");
}

TEST(Scene, DuplicateNames)
{
  expectError(replaced(VALID, "name: r2", "name: r1"), "robots[1].name", "duplicate name 'r1'");
  expectError(replaced(VALID, "name: box1", "name: puck"), "objects[0].name", "duplicate name 'puck'");
  expectError(replaced(VALID, "name: newbox", "name: box1"), "disturbances[1].body.name", "duplicate name");
}

TEST(Scene, AnUnknownModelSaysWhereModelsWereLookedFor)
{
  const std::string file = ssg_test::writeFile("models.yaml", VALID);
  const auto error = [&](const std::string& robots_dir) {
    try
    {
      ssg::loadScene(file, robots_dir);
    }
    catch (const std::exception& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string none = ssg_test::tempDir() + "/no_such_folder";
  EXPECT_NE(error(none).find("robots[0].model: unknown model 'planar_arm' (no folder " + none + "; "),
            std::string::npos)
      << error(none);
  const std::string empty = ssg_test::tempDir() + "/empty_models";
  std::filesystem::create_directories(empty);
  EXPECT_NE(error(empty).find("unknown model 'planar_arm' (no *.urdf.xacro in " + empty + ")"), std::string::npos)
      << error(empty);
}

TEST(Scene, UnknownReferences)
{
  expectError(replaced(VALID, "model: planar_arm\n    base_pose", "model: ur5\n    base_pose"), "robots[1].model",
              "unknown model 'ur5'");
  expectError(replaced(VALID, "object: puck", "object: mug"), "tasks[0].object", "unknown object 'mug'");
  expectError(replaced(VALID, "target: r2", "target: r1"), "disturbances[0].target", "not mobile");
  expectError(replaced(VALID, "target: newbox", "target: ghost"), "disturbances[2].target", "no obstacle 'ghost'");
  expectError(replaced(VALID, "parent: world", "parent: r9/link"), "cameras[0].parent", "robot of the scene");
}

TEST(Scene, BadYamlAndMissingFile)
{
  const std::string e = loadError("name: [unclosed\nrobots: []\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_NE(e.find("line "), std::string::npos) << e;
  EXPECT_THROW(ssg::loadScene("/nonexistent/scene.yaml"), SceneError);
  // A key that is not a string.
  const std::string k = loadError(std::string(VALID) + "[1, 2]: 3\n");
  EXPECT_NE(k.find("line "), std::string::npos) << k;
}

TEST(Scene, ModelLevelErrorsNameTheKey)
{
  expectError(replaced(VALID, "tip: tool_link, home: [0.0]", "tip: hand_link, home: [0.0]"), "robots[0].arms[0].tip",
              "no link 'hand_link'", true);
  expectError(replaced(VALID, "home: [0.0]", "home: [0.0, 1.0]"), "robots[0].arms[0].home", "expected 1 values", true);
  expectError(replaced(VALID, "home: [0.0]", "home: [4.0]"), "robots[0].arms[0].home[0]", "outside the limits", true);
  expectError(replaced(VALID, "    mobile: true", "    mobile: true\n    joints: {elbow: 0.1}"),
              "robots[1].joints.elbow", "no joint 'elbow'", true);
  expectError(replaced(VALID, "links: \"0.3\"", "links: \"0.3 abc\""), "robots[0].model", "xacro failed", true);
}

TEST(Scene, GoodSceneBuildsAWorld)
{
  EXPECT_EQ(loadError(VALID, true), "");
}
