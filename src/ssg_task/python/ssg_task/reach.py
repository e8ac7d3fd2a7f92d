"""Each arm's reach sphere, from the C++ core (ssg_graph --reach-json), so that the task
layer's reach is the D-SSG's own."""
import json
import shutil
import subprocess


def load_reach(scene_path, robots_dir=None, timeout=120.0):
    """ssg_graph's reach data for @p scene_path. Raises RuntimeError with ssg_graph's
    message when the scene does not load."""
    cmd = ["rosrun", "ssg_planner", "ssg_graph", "--scene", scene_path, "--reach-json", "-"]
    if robots_dir:
        cmd += ["--robots-dir", robots_dir]
    if shutil.which("rosrun") is None:
        raise RuntimeError("rosrun is not on PATH (source scripts/env.sh)")
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout, text=True)
    if p.returncode != 0:
        raise RuntimeError((p.stderr.strip() or p.stdout.strip() or "ssg_graph failed").splitlines()[-1])
    return json.loads(p.stdout)
