#include "ssg_core/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "yaml_reader.h"

namespace fs = std::filesystem;

namespace ssg
{
namespace
{
/// The scene file's reader: shapes and bodies besides what YamlReader reads.
class Reader : public YamlReader<SceneError>
{
public:
  using YamlReader::YamlReader;

  Shape shape(const YAML::Node& body, const std::string& path) const
  {
    Shape s;
    const std::string type = str(body["shape"], join(path, "shape"));
    if (type == "box")
      s.type = Shape::BOX;
    else if (type == "cylinder")
      s.type = Shape::CYLINDER;
    else if (type == "sphere")
      s.type = Shape::SPHERE;
    else
      fail(join(path, "shape"), "unknown shape '" + type + "' (known: box, cylinder, sphere)");
    const std::string dpath = join(path, "dimensions");
    s.dimensions = numbers(body["dimensions"], dpath, Shape::dimensionCount(s.type));
    for (std::size_t i = 0; i < s.dimensions.size(); ++i)
      if (s.dimensions[i] <= 0.0)
        fail(index(dpath, i), "dimensions must be positive");
    return s;
  }

  BodySpec bodySpec(const YAML::Node& n, const std::string& path, bool movable) const
  {
    if (movable)
      keys(n, path, {"name", "shape", "dimensions", "pose", "mass"}, {"name", "shape", "dimensions", "pose"});
    else
      keys(n, path, {"name", "shape", "dimensions", "pose"}, {"name", "shape", "dimensions", "pose"});
    BodySpec b;
    b.name = str(n["name"], join(path, "name"));
    b.shape = shape(n, path);
    b.pose = pose(n["pose"], join(path, "pose"));
    if (movable)
      b.mass = n["mass"] ? positive(n["mass"], join(path, "mass")) : 0.1;
    return b;
  }
};

void unique(const Reader& r, std::set<std::string>& seen, const std::string& name, const std::string& path)
{
  if (!seen.insert(name).second)
    r.fail(path, "duplicate name '" + name + "'");
}
}  // namespace

const char* DisturbanceSpec::actionName(Action a)
{
  switch (a)
  {
    case MOVE_BASE: return "move_base";
    case MOVE_OBJECT: return "move_object";
    case ADD_OBSTACLE: return "add_obstacle";
    case REMOVE_OBSTACLE: return "remove_obstacle";
  }
  return "?";
}

const RobotSpec* Scene::robot(const std::string& n) const
{
  for (const auto& r : robots)
    if (r.name == n)
      return &r;
  return nullptr;
}

const BodySpec* Scene::object(const std::string& n) const
{
  for (const auto& o : objects)
    if (o.name == n)
      return &o;
  return nullptr;
}

std::vector<Obstacle> Scene::obstacles() const
{
  std::vector<Obstacle> out;
  for (const auto& b : bodies)
    out.push_back(Obstacle{b.name, b.shape, b.pose});
  return out;
}

std::string robotsDirFor(const std::string& scene_file, const std::string& robots_dir)
{
  // Resolved as the kernel does (through symlinks such as catkin_ws/src), so that
  // "pkg/../../config/robots" means what it says for xacro too.
  std::error_code ec;
  const fs::path dir = robots_dir.empty() ? fs::absolute(scene_file).parent_path() / ".." / "robots" : fs::path(robots_dir);
  const fs::path resolved = fs::weakly_canonical(dir, ec);
  return ec ? dir.lexically_normal().string() : resolved.string();
}

static Scene parseScene(const std::string& file, const std::string& robots_dir_arg);

Scene loadScene(const std::string& file, const std::string& robots_dir_arg)
{
  try
  {
    return parseScene(file, robots_dir_arg);
  }
  catch (const YAML::Exception& e)
  {
    // A node that is not what its reader expected (a list as a key, say).
    throw SceneError(file + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

static Scene parseScene(const std::string& file, const std::string& robots_dir_arg)
{
  Reader r(file);
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(file);
  }
  catch (const YAML::BadFile&)
  {
    throw SceneError(file + ": cannot open the file");
  }
  catch (const YAML::Exception& e)
  {
    throw SceneError(file + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  const std::string robots_dir = robotsDirFor(file, robots_dir_arg);

  Scene s;
  s.file = file;
  // locations, base_poses and goals are the task layer's (ssg_task reads and checks them).
  r.keys(root, "",
         {"name", "frame", "graph", "robots", "bodies", "objects", "cameras", "tasks", "disturbances", "locations",
          "base_poses", "goals"},
         {"name", "robots"});
  s.name = r.str(root["name"], "name");
  if (root["frame"])
    s.frame = r.str(root["frame"], "frame");

  if (const auto g = root["graph"])
  {
    r.keys(g, "graph", {"reach_model", "weight", "voxel_size", "samples", "volume_gain"}, {});
    if (g["reach_model"])
    {
      const std::string m = r.str(g["reach_model"], "graph.reach_model");
      if (m == "sphere")
        s.graph.reach_model = GraphSpec::SPHERE;
      else if (m == "volume")
        s.graph.reach_model = GraphSpec::VOLUME;
      else
        r.fail("graph.reach_model", "unknown reach model '" + m + "' (known: sphere, volume)");
    }
    if (g["weight"])
    {
      const std::string w = r.str(g["weight"], "graph.weight");
      if (w == "hops")
        s.graph.weight = GraphSpec::HOPS;
      else if (w == "obstacle_count")
        s.graph.weight = GraphSpec::OBSTACLE_COUNT;
      else if (w == "obstacle_volume")
        s.graph.weight = GraphSpec::OBSTACLE_VOLUME;
      else
        r.fail("graph.weight", "unknown weight '" + w + "' (known: hops, obstacle_count, obstacle_volume)");
    }
    if (g["voxel_size"])
      s.graph.voxel_size = r.positive(g["voxel_size"], "graph.voxel_size");
    if (g["samples"])
      s.graph.samples = r.positiveInt(g["samples"], "graph.samples");
    if (g["volume_gain"])
      s.graph.volume_gain = r.positive(g["volume_gain"], "graph.volume_gain");
  }

  std::set<std::string> names;  // robots, bodies and objects share one namespace
  const YAML::Node robots = r.list(root["robots"], "robots");
  if (robots.size() == 0)
    r.fail("robots", "a scene needs at least one robot");
  for (std::size_t i = 0; i < robots.size(); ++i)
  {
    const std::string p = Reader::index("robots", i);
    const YAML::Node n = robots[i];
    r.keys(n, p, {"name", "model", "args", "base_pose", "mobile", "base_frame", "joints", "arms"},
           {"name", "model", "base_pose", "arms"});
    RobotSpec rs;
    rs.name = r.str(n["name"], p + ".name");
    unique(r, names, rs.name, p + ".name");
    rs.model = r.str(n["model"], p + ".model");
    if (!fs::exists(fs::path(robots_dir) / (rs.model + ".urdf.xacro")))
    {
      std::string known;
      if (fs::is_directory(robots_dir))
      {
        std::set<std::string> models;
        for (const auto& e : fs::directory_iterator(robots_dir))
        {
          const std::string f = e.path().filename().string();
          const std::string ext = ".urdf.xacro";
          if (f.size() > ext.size() && f.compare(f.size() - ext.size(), ext.size(), ext) == 0)
            models.insert(f.substr(0, f.size() - ext.size()));
        }
        for (const auto& m : models)
          known += (known.empty() ? "" : ", ") + m;
      }
      const std::string where =
          !fs::is_directory(robots_dir)
              ? "no folder " + robots_dir +
                    "; the models are looked for in robots/ beside the scene's folder, or where"
                    " --robots-dir or the robots_dir parameter says"
          : known.empty() ? "no *.urdf.xacro in " + robots_dir
                          : "known in " + robots_dir + ": " + known;
      r.fail(p + ".model", "unknown model '" + rs.model + "' (" + where + ")");
    }
    if (const auto a = n["args"])
    {
      if (!a.IsMap())
        r.fail(p + ".args", "expected a mapping of xacro arguments, got " + Reader::kindOf(a));
      for (const auto& kv : a)
      {
        const std::string k = kv.first.as<std::string>();
        if (!kv.second.IsScalar())
          r.fail(p + ".args." + k, "expected a scalar, got " + Reader::kindOf(kv.second));
        rs.args[k] = kv.second.Scalar();
      }
    }
    rs.base_pose = r.pose(n["base_pose"], p + ".base_pose");
    if (n["mobile"])
      rs.mobile = r.boolean(n["mobile"], p + ".mobile");
    rs.base_frame = n["base_frame"] ? r.str(n["base_frame"], p + ".base_frame") : rs.name + "/base_link";
    if (const auto j = n["joints"])
    {
      if (!j.IsMap())
        r.fail(p + ".joints", "expected a mapping of joint name to value, got " + Reader::kindOf(j));
      for (const auto& kv : j)
      {
        const std::string k = kv.first.as<std::string>();
        rs.joints[k] = r.num(kv.second, p + ".joints." + k);
      }
    }
    const YAML::Node arms = r.list(n["arms"], p + ".arms");
    if (arms.size() == 0)
      r.fail(p + ".arms", "a robot needs at least one arm");
    std::set<std::string> arm_names;
    for (std::size_t k = 0; k < arms.size(); ++k)
    {
      const std::string ap = Reader::index(p + ".arms", k);
      r.keys(arms[k], ap, {"name", "root", "tip", "home", "approach"}, {"name", "root", "tip"});
      ArmSpec as;
      as.name = r.str(arms[k]["name"], ap + ".name");
      unique(r, arm_names, as.name, ap + ".name");
      as.root = r.str(arms[k]["root"], ap + ".root");
      as.tip = r.str(arms[k]["tip"], ap + ".tip");
      if (arms[k]["home"])
        as.home = r.numbers(arms[k]["home"], ap + ".home", 0);
      if (arms[k]["approach"])
      {
        const auto v = r.numbers(arms[k]["approach"], ap + ".approach", 3);
        as.approach = Eigen::Vector3d(v[0], v[1], v[2]);
        if (as.approach.norm() < 1e-9)
          r.fail(ap + ".approach", "the approach axis must not be zero");
        as.approach.normalize();
      }
      rs.arms.push_back(as);
    }
    s.robots.push_back(rs);
  }

  if (const auto b = root["bodies"])
  {
    r.list(b, "bodies");
    for (std::size_t i = 0; i < b.size(); ++i)
    {
      const std::string p = Reader::index("bodies", i);
      s.bodies.push_back(r.bodySpec(b[i], p, false));
      unique(r, names, s.bodies.back().name, p + ".name");
    }
  }
  if (const auto o = root["objects"])
  {
    r.list(o, "objects");
    for (std::size_t i = 0; i < o.size(); ++i)
    {
      const std::string p = Reader::index("objects", i);
      s.objects.push_back(r.bodySpec(o[i], p, true));
      unique(r, names, s.objects.back().name, p + ".name");
    }
  }

  if (const auto c = root["cameras"])
  {
    r.list(c, "cameras");
    std::set<std::string> cam_names;
    for (std::size_t i = 0; i < c.size(); ++i)
    {
      const std::string p = Reader::index("cameras", i);
      const YAML::Node n = c[i];
      r.keys(n, p, {"name", "parent", "pose", "width", "height", "fov", "range", "rate", "noise"},
             {"name", "parent", "pose", "width", "height", "fov", "range", "rate"});
      CameraSpec cs;
      cs.name = r.str(n["name"], p + ".name");
      unique(r, cam_names, cs.name, p + ".name");
      cs.parent = r.str(n["parent"], p + ".parent");
      if (cs.parent != s.frame)
      {
        const auto slash = cs.parent.find('/');
        if (slash == std::string::npos || !s.robot(cs.parent.substr(0, slash)))
          r.fail(p + ".parent", "expected '" + s.frame + "' or '<robot>/<link>' of a robot of the scene, got '" +
                                    cs.parent + "'");
      }
      cs.pose = r.pose(n["pose"], p + ".pose");
      cs.width = r.positiveInt(n["width"], p + ".width");
      cs.height = r.positiveInt(n["height"], p + ".height");
      cs.fov = r.positive(n["fov"], p + ".fov");
      if (cs.fov >= M_PI)
        r.fail(p + ".fov", "the horizontal field of view must be below pi rad");
      const auto range = r.numbers(n["range"], p + ".range", 2);
      if (range[0] < 0.0 || range[1] <= range[0])
        r.fail(p + ".range", "expected [min, max] with 0 <= min < max");
      cs.range_min = range[0];
      cs.range_max = range[1];
      cs.rate = r.positive(n["rate"], p + ".rate");
      if (n["noise"])
      {
        cs.noise = r.num(n["noise"], p + ".noise");
        if (cs.noise < 0.0)
          r.fail(p + ".noise", "the noise must not be negative");
      }
      s.cameras.push_back(cs);
    }
  }

  if (const auto t = root["tasks"])
  {
    r.list(t, "tasks");
    std::set<std::string> task_names;
    for (std::size_t i = 0; i < t.size(); ++i)
    {
      const std::string p = Reader::index("tasks", i);
      r.keys(t[i], p, {"name", "object", "goal"}, {"object", "goal"});
      TaskSpec ts;
      ts.name = t[i]["name"] ? r.str(t[i]["name"], p + ".name") : "task" + std::to_string(i);
      unique(r, task_names, ts.name, p + ".name");
      ts.object = r.str(t[i]["object"], p + ".object");
      if (!s.object(ts.object))
        r.fail(p + ".object", "unknown object '" + ts.object + "'");
      ts.goal = r.pose(t[i]["goal"], p + ".goal");
      s.tasks.push_back(ts);
    }
  }

  if (const auto d = root["disturbances"])
  {
    r.list(d, "disturbances");
    std::set<std::string> obstacles;
    for (const auto& b : s.bodies)
      obstacles.insert(b.name);
    double last_t = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      const std::string p = Reader::index("disturbances", i);
      const YAML::Node n = d[i];
      r.keys(n, p, {"t", "action", "target", "pose", "body"}, {"t", "action"});
      DisturbanceSpec ds;
      ds.t = r.num(n["t"], p + ".t");
      if (ds.t < last_t)
        r.fail(p + ".t", "disturbances must be in time order and t >= 0");
      last_t = ds.t;
      const std::string a = r.str(n["action"], p + ".action");
      auto need = [&](const char* key, bool wanted) {
        if (wanted && !n[key])
          r.fail(p + "." + key, std::string("missing required key for action ") + a);
        if (!wanted && n[key])
          r.fail(p + "." + key, std::string("not used by action ") + a);
      };
      if (a == "move_base" || a == "move_object")
      {
        ds.action = a == "move_base" ? DisturbanceSpec::MOVE_BASE : DisturbanceSpec::MOVE_OBJECT;
        need("target", true);
        need("pose", true);
        need("body", false);
        ds.target = r.str(n["target"], p + ".target");
        if (ds.action == DisturbanceSpec::MOVE_BASE)
        {
          const RobotSpec* rob = s.robot(ds.target);
          if (!rob)
            r.fail(p + ".target", "unknown robot '" + ds.target + "'");
          if (!rob->mobile)
            r.fail(p + ".target", "robot '" + ds.target + "' is not mobile");
        }
        else if (!s.object(ds.target))
          r.fail(p + ".target", "unknown object '" + ds.target + "'");
        ds.pose = r.pose(n["pose"], p + ".pose");
      }
      else if (a == "add_obstacle")
      {
        ds.action = DisturbanceSpec::ADD_OBSTACLE;
        need("body", true);
        need("target", false);
        need("pose", false);
        ds.body = r.bodySpec(n["body"], p + ".body", false);
        ds.target = ds.body->name;
        if (names.count(ds.target) || obstacles.count(ds.target))
          r.fail(p + ".body.name", "duplicate name '" + ds.target + "'");
        obstacles.insert(ds.target);
      }
      else if (a == "remove_obstacle")
      {
        ds.action = DisturbanceSpec::REMOVE_OBSTACLE;
        need("target", true);
        need("pose", false);
        need("body", false);
        ds.target = r.str(n["target"], p + ".target");
        if (!obstacles.erase(ds.target))
          r.fail(p + ".target", "no obstacle '" + ds.target + "' exists at that time");
      }
      else
        r.fail(p + ".action", "unknown action '" + a + "' (known: move_base, move_object, add_obstacle, remove_obstacle)");
      s.disturbances.push_back(ds);
    }
  }
  return s;
}
}  // namespace ssg
