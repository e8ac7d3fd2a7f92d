"""The geometric facts of the task layer, from the scene and the arms' reach: which
arm reaches which location from which base pose, which arms can hand over (a D-SSG
edge: their reach spheres meet), where each base is, where each item stands, and the
motion layer's estimate of each action's duration. No ROS: the knowledge base node
feeds it from the graph, perception and the execution results, and the plan_tasks
command line from the scene file alone.

Reach is the D-SSG's sphere model (thesis Def. 4.2.1), an outer bound: a point reaches
when it is at least `margin` inside the sphere (0 by default: the D-SSG's own test);
two arms can hand over when their spheres overlap by 2 * margin (a D-SSG edge). Base poses: a fixed robot has one,
"<robot>_base"; a mobile robot has its start, "<robot>_start", and the scene's
base_poses. The pose a base is at takes the base's actual pose (a pushed base changes
its reach facts: the filter then sees it); the others their nominal ones.

Scene keys read here (the rest is the C++ scene loader's):
  locations:  [{name, kind: surface | container, center: [x, y, z], size: [sx, sy]}]
              z is the height items stand on [m]; size the region's extent [m]
  base_poses: [{name, robot, pose: {xyz, rpy}}]   (mobile robots only)
  goals:      ["(in soup_can bag)", ...]"""
import math

import yaml

from ssg_task.pddl import PddlError, parse_fact, valid_name

# Duration model [s]: an arm's tool moves at TOOL_SPEED between home and where it works,
# plus a fixed part for the grasp, lift and approach moves; a base drives at the
# simulator's base speed and turn rate.
GRIP_TIME = 6.0
TOOL_SPEED = 0.25
HANDOVER_TIME = 10.0
BASE_SPEED = 0.2
BASE_TURN = 0.5


class SceneError(ValueError):
    """The scene's task-layer part is malformed; the message names the key."""


def pddl_name(name):
    """An arm id or a scene name as a PDDL name: "movo/left" -> "movo_left"."""
    n = name.replace("/", "_").lower()
    if not valid_name(n):
        raise SceneError("'%s' cannot be a PDDL name (a letter, then letters, digits, '_' or '-')" % name)
    return n


def yaw_of(q):
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _num_list(v, n, where):
    if not isinstance(v, (list, tuple)) or len(v) != n:
        raise SceneError("%s: needs %d numbers" % (where, n))
    try:
        out = [float(x) for x in v]
    except (TypeError, ValueError):
        raise SceneError("%s: needs %d numbers, got %r" % (where, n, v))
    if not all(math.isfinite(x) for x in out):
        raise SceneError("%s: not finite" % where)
    return out


def _keys(d, where, allowed, required):
    if not isinstance(d, dict):
        raise SceneError("%s: needs a map" % where)
    for k in d:
        if k not in allowed:
            raise SceneError("%s.%s: unknown key (known: %s)" % (where, k, ", ".join(sorted(allowed))))
    for k in required:
        if k not in d:
            raise SceneError("%s.%s: missing" % (where, k))


class BasePose:
    """A planar base pose: x, y [m], yaw [rad] (bases drive on the floor)."""

    def __init__(self, x, y, z, yaw):
        self.x, self.y, self.z, self.yaw = x, y, z, yaw

    @staticmethod
    def from_scene(node, where):
        _keys(node, where, {"xyz", "rpy", "quat"}, {"xyz"})
        xyz = _num_list(node["xyz"], 3, where + ".xyz")
        if "quat" in node:
            yaw = yaw_of(_num_list(node["quat"], 4, where + ".quat"))
        else:
            yaw = _num_list(node.get("rpy", [0, 0, 0]), 3, where + ".rpy")[2]
        return BasePose(xyz[0], xyz[1], xyz[2], yaw)

    def apply(self, p):
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1], self.z + p[2])

    def near(self, other, dist=0.05, turn=0.1):
        d = math.hypot(self.x - other.x, self.y - other.y)
        dyaw = abs((self.yaw - other.yaw + math.pi) % (2 * math.pi) - math.pi)
        return d <= dist and dyaw <= turn

    def as_list(self):
        return [self.x, self.y, self.z, self.yaw]


def _rotation(q):
    """The rotation matrix of unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def _dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


class TaskWorld:
    """The task layer's view of a scene: robots and their base poses, arms and their
    reach, locations, items and goals."""

    def __init__(self, scene, reach, margin=0.0):
        """@p scene: the scene file as loaded YAML; @p reach: ssg_graph --reach-json's
        content (each arm's reach sphere in its robot's base frame)."""
        if not isinstance(scene, dict):
            raise SceneError("the scene is not a map")
        self.margin = float(margin)
        self.name = str(scene.get("name", "scene"))
        self.arms = {}        # pddl name -> {"id", "robot", "center", "radius"}
        self.robots = {}      # pddl name -> {"name", "mobile", "pose": BasePose (actual), "arms": [...]}
        self.poses = {}       # pddl name -> (robot pddl name, nominal BasePose)
        self.base_at = {}     # robot -> pose name
        for a in reach.get("arms", []):
            r = pddl_name(a["robot"])
            if r not in self.robots:
                b = a["base"]
                self.robots[r] = {"name": a["robot"], "mobile": bool(a["mobile"]), "arms": [],
                                  "pose": BasePose(b[0], b[1], b[2], yaw_of(b[3:7]))}
            n = pddl_name(a["id"])
            self.arms[n] = {"id": a["id"], "robot": r, "center": list(a["center"]), "radius": float(a["radius"]),
                            "root": list(a.get("root", [0, 0, 0, 0, 0, 0, 1]))}
            self.robots[r]["arms"].append(n)
        if not self.arms:
            raise SceneError("no arms in the reach data")
        for r, info in self.robots.items():
            p = r + ("_start" if info["mobile"] else "_base")
            self.poses[p] = (r, info["pose"])
            self.base_at[r] = p
        for i, bp in enumerate(scene.get("base_poses") or []):
            where = "base_poses[%d]" % i
            _keys(bp, where, {"name", "robot", "pose"}, {"name", "robot", "pose"})
            r = pddl_name(str(bp["robot"]))
            if r not in self.robots:
                raise SceneError("%s.robot: unknown robot '%s'" % (where, bp["robot"]))
            if not self.robots[r]["mobile"]:
                raise SceneError("%s.robot: '%s' is not mobile" % (where, bp["robot"]))
            n = pddl_name(str(bp["name"]))
            if n in self.poses:
                raise SceneError("%s.name: '%s' is named twice" % (where, bp["name"]))
            self.poses[n] = (r, BasePose.from_scene(bp["pose"], where + ".pose"))
        self.locations = {}   # name -> {"kind", "center", "size"}
        for i, loc in enumerate(scene.get("locations") or []):
            where = "locations[%d]" % i
            _keys(loc, where, {"name", "kind", "center", "size"}, {"name", "kind", "center", "size"})
            if loc["kind"] not in ("surface", "container"):
                raise SceneError("%s.kind: '%s' (known: surface, container)" % (where, loc["kind"]))
            n = pddl_name(str(loc["name"]))
            if n in self.locations:
                raise SceneError("%s.name: '%s' is named twice" % (where, loc["name"]))
            size = _num_list(loc["size"], 2, where + ".size")
            if min(size) <= 0:
                raise SceneError("%s.size: must be > 0" % where)
            self.locations[n] = {"kind": loc["kind"], "center": _num_list(loc["center"], 3, where + ".center"),
                                 "size": size, "name": str(loc["name"])}
        self.items = {}       # pddl name -> {"name", "shape", "dimensions", "position", "height"}
        for i, o in enumerate(scene.get("objects") or []):
            n = pddl_name(str(o["name"]))
            dims = [float(x) for x in o["dimensions"]]
            height = dims[1] if o["shape"] == "cylinder" else dims[2] if o["shape"] == "box" else 2 * dims[0]
            radius = dims[0] if o["shape"] == "cylinder" else 0.5 * math.hypot(dims[0], dims[1]) \
                if o["shape"] == "box" else dims[0]
            self.items[n] = {"name": str(o["name"]), "shape": o["shape"], "dimensions": dims, "height": height,
                             "radius": radius, "position": [float(x) for x in o["pose"]["xyz"]], "held_by": None}
        self.goals = []
        for i, g in enumerate(scene.get("goals") or []):
            try:
                self.goals.append(parse_fact(g))
            except PddlError as e:
                raise SceneError("goals[%d]: %s" % (i, e))

    @staticmethod
    def load(scene_path, reach, margin=0.0):
        with open(scene_path) as f:
            scene = yaml.safe_load(f)
        return TaskWorld(scene, reach, margin)

    # ---- geometry -------------------------------------------------------------------
    def pose_geometry(self, pose):
        """Where base pose @p pose is: the base's actual pose when it is there, else nominal."""
        robot, nominal = self.poses[pose]
        return self.robots[robot]["pose"] if self.base_at[robot] == pose else nominal

    def reach_center(self, arm, pose):
        return self.pose_geometry(pose).apply(self.arms[arm]["center"])

    def reaches_point(self, arm, pose, point):
        return _dist(point, self.reach_center(arm, pose)) <= self.arms[arm]["radius"] - self.margin

    def location_of(self, position):
        """The container whose region holds @p position (an item's centre), or None. (An
        item on a surface stands at a spot of its own, "at_<item>", whose reach is that of
        where it stands: a table is larger than what one arm reaches.)"""
        for n, l in sorted(self.locations.items()):
            if l["kind"] != "container":
                continue
            c, s = l["center"], l["size"]
            if abs(position[0] - c[0]) <= s[0] / 2 and abs(position[1] - c[1]) <= s[1] / 2 and \
                    -0.02 <= position[2] - c[2] <= 0.4:
                return n
        return None

    def arm_poses(self, arm):
        r = self.arms[arm]["robot"]
        return sorted(p for p, (rr, _) in self.poses.items() if rr == r)

    # ---- updates --------------------------------------------------------------------
    def set_base(self, robot, pose):
        """Robot @p robot's base is at BasePose @p pose: it is at the named pose near it,
        else still at the one it was at (displaced: its reach follows the base)."""
        self.robots[robot]["pose"] = pose
        for n, (r, nominal) in sorted(self.poses.items()):
            if r == robot and nominal.near(pose):
                self.base_at[robot] = n
                return

    def base_from_root(self, arm, root_xyz, root_quat):
        """The BasePose of @p arm's robot whose arm root is at @p root_xyz, @p root_quat
        (the world frame; what the D-SSG's nodes give): base = root * root_in_base^-1."""
        rib = self.arms[arm]["root"]
        r_root, r_rib = _rotation(root_quat), _rotation(rib[3:7])
        r_base = [[sum(r_root[i][k] * r_rib[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
        t = [root_xyz[i] - sum(r_base[i][k] * rib[k] for k in range(3)) for i in range(3)]
        return BasePose(t[0], t[1], t[2], math.atan2(r_base[1][0], r_base[0][0]))

    def set_item(self, item, position=None, held_by=None):
        it = self.items[item]
        it["held_by"] = held_by
        if position is not None:
            it["position"] = list(position)

    # ---- the knowledge ----------------------------------------------------------------
    def item_location(self, item):
        it = self.items[item]
        if it["held_by"] is not None:
            return None
        return self.location_of(it["position"]) or "at_" + item

    def location_points(self):
        """{location: where items stand there}: the scene's locations' centres, and the
        spot of each item that stands where no container holds it."""
        out = {n: l["center"] for n, l in self.locations.items()}
        for i, it in self.items.items():
            loc = self.item_location(i)
            if loc is not None and loc not in self.locations:
                out[loc] = it["position"]
        return out

    def instances(self):
        out = {l: "location" for l in self.location_points()}
        for r in self.robots:
            out[r] = "robot"
        for a in self.arms:
            out[a] = "arm"
        for p in self.poses:
            out[p] = "basepose"
        for i in self.items:
            out[i] = "item"
        return out

    def all_locations(self):
        return sorted(self.location_points())

    def reach_facts(self):
        out = set()
        points = sorted(self.location_points().items())
        for a in sorted(self.arms):
            for p in self.arm_poses(a):
                for l, point in points:
                    if self.reaches_point(a, p, point):
                        out.add(("reaches", a, l, p))
        return out

    def handover_facts(self):
        out = set()
        for g in sorted(self.arms):
            for t in sorted(self.arms):
                if g == t:
                    continue
                same = self.arms[g]["robot"] == self.arms[t]["robot"]
                for bg in self.arm_poses(g):
                    for bt in self.arm_poses(t):
                        if same and bg != bt:
                            continue
                        d = _dist(self.reach_center(g, bg), self.reach_center(t, bt))
                        if d < self.arms[g]["radius"] + self.arms[t]["radius"] - 2 * self.margin:
                            out.add(("can_handover", g, bg, t, bt))
        return out

    def state_facts(self):
        out = set()
        for r, info in self.robots.items():
            if info["mobile"]:
                out.add(("mobile", r))
            out.add(("base_at", self.base_at[r]))
        for p, (r, _) in self.poses.items():
            out.add(("pose_of", p, r))
        held = {it["held_by"] for it in self.items.values() if it["held_by"]}
        for a in self.arms:
            if a not in held:
                out.add(("free", a))
        for i, it in self.items.items():
            if it["held_by"] is not None:
                out.add(("holding", it["held_by"], i))
            else:
                out.add(("in", i, self.item_location(i)))
        return out

    def facts(self):
        return self.state_facts() | self.reach_facts() | self.handover_facts()

    def durations(self):
        """{(function, args...): seconds}: the motion layer's estimates."""
        out = {}
        points = sorted(self.location_points().items())
        for a, info in sorted(self.arms.items()):
            home = self.reach_center(a, self.base_at[info["robot"]])
            for l, point in points:
                d = _dist(home, point)
                t = round(GRIP_TIME + 2.0 * d / TOOL_SPEED, 1)
                out[("pick_time", a, l)] = t
                out[("place_time", a, l)] = t
            for b in sorted(self.arms):
                if b != a:
                    d = _dist(home, self.reach_center(b, self.base_at[self.arms[b]["robot"]]))
                    out[("handover_time", a, b)] = round(HANDOVER_TIME + d / TOOL_SPEED, 1)
        for r in self.robots:
            for p in sorted(x for x, (rr, _) in self.poses.items() if rr == r):
                for q in sorted(x for x, (rr, _) in self.poses.items() if rr == r):
                    a, b = self.pose_geometry(p), self.poses[q][1]
                    dyaw = abs((a.yaw - b.yaw + math.pi) % (2 * math.pi) - math.pi)
                    out[("move_time", r, p, q)] = round(1.0 + math.hypot(a.x - b.x, a.y - b.y) / BASE_SPEED
                                                        + dyaw / BASE_TURN, 1)
        return out

    # What the geometry decides, and so what refresh() sets again when it changes.
    GEOMETRIC = ("reaches", "can_handover", "base_at", "in")

    def refresh(self, kb):
        """Brings KnowledgeBase @p kb up to this world after a base or an item moved: its new
        instances, the GEOMETRIC facts exactly as the geometry gives them, the durations."""
        for n, t in sorted(self.instances().items()):
            if n not in kb.instances:
                kb.add_instance(n, t)
        facts = self.facts()
        for pred in self.GEOMETRIC:
            kb.set_facts(pred, [f for f in facts if f[0] == pred])
        if kb.domain.temporal:
            for k, v in sorted(self.durations().items()):
                kb.set_function(k[0], k[1:], v)

    def fill(self, kb, goals=True):
        """Puts this world's instances, facts, durations (and goals) into KnowledgeBase @p kb."""
        for n, t in sorted(self.instances().items()):
            kb.add_instance(n, t)
        for f in sorted(self.facts()):
            kb.add_fact(f)
        if kb.domain.temporal:
            for k, v in sorted(self.durations().items()):
                kb.set_function(k[0], k[1:], v)
        if goals:
            for g in self.goals:
                kb.add_goal(g)
