"""Each arm's reach sphere, from the C++ core (ssg_graph --reach-json), so that the task
layer's reach is the D-SSG's own."""
import json
import subprocess


def ssg_graph():
    """The ssg_graph executable of the catkin workspace."""
    from catkin.find_in_workspaces import find_in_workspaces
    found = find_in_workspaces(search_dirs=["libexec"], project="ssg_planner", path="ssg_graph", first_match_only=True)
    if not found:
        raise RuntimeError("ssg_planner's ssg_graph is not built (make build; source scripts/env.sh)")
    return found[0]


def load_reach(scene_path, robots_dir=None, timeout=120.0):
    """ssg_graph's reach data for @p scene_path. Raises RuntimeError with ssg_graph's
    message when the scene does not load."""
    cmd = [ssg_graph(), "--scene", scene_path, "--reach-json", "-"]
    if robots_dir:
        cmd += ["--robots-dir", robots_dir]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                       timeout=timeout, text=True, start_new_session=True)
    if p.returncode != 0:
        raise RuntimeError((p.stderr.strip() or p.stdout.strip() or
                            "ssg_graph failed (exit %d) on %s" % (p.returncode, scene_path)).splitlines()[-1])
    return json.loads(p.stdout)
