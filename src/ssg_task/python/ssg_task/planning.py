"""Task planning through unified-planning (pinned in requirements.txt), in one
long-lived worker process: the library's cold start (1 to 2 s) is paid once, a planner
that overruns its time limit is killed with its process (TAMER has no time limit of its
own) and the worker started again, and nothing a planner does can take its caller down.

Engines: "lpg" (temporal, LPG-td through up-lpg; fast on large problems), "tamer"
(temporal, up-tamer; the best makespans on small ones) and "fast-downward" (classical,
up-fast-downward). Every plan is checked by the library's own validator before it is
returned; a plan that it rejects is an error, never a result."""
import os
import pickle
import select
import shutil
import subprocess
import sys
import time
from fractions import Fraction

from ssg_task.plan_format import PlanAction

ENGINES = {"lpg": True, "tamer": True, "fast-downward": False}  # name -> temporal
PKG_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def domain_file(temporal):
    """The package's domain file for a temporal or a classical engine."""
    here = os.path.join(PKG_DIR, "pddl")
    if not os.path.isdir(here):  # installed: share/ssg_task/pddl
        import rospkg  # only when not run from the source tree
        here = os.path.join(rospkg.RosPack().get_path("ssg_task"), "pddl")
    return os.path.join(here, "ssg_manipulation_temporal.pddl" if temporal else "ssg_manipulation.pddl")


class PlanResult:
    """What a planning request gave. status: "solved", "unsolvable", "timeout", "invalid"
    (the validator rejected the plan), "error" (the problem or the engine failed)."""

    def __init__(self, status, actions=(), message="", planning_time=0.0, engine="", validated=False):
        self.status, self.actions, self.message = status, list(actions), message
        self.planning_time, self.engine, self.validated = planning_time, engine, validated

    @property
    def ok(self):
        return self.status == "solved"

    @property
    def makespan(self):
        return max((a.end for a in self.actions), default=0.0)


# ---- in the worker -------------------------------------------------------------------
def _env():
    import unified_planning.shortcuts as ups
    env = ups.get_environment()
    env.credits_stream = None
    env.error_used_name = True
    if "ssg-lpg" not in env.factory.engines:
        env.factory.add_engine("ssg-lpg", "ssg_task.lpg_engine", "SsgLpgEngine")
    return env


def _engine_name(engine):
    return "ssg-lpg" if engine == "lpg" else engine


def _to_actions(plan):
    from unified_planning.plans import SequentialPlan, TimeTriggeredPlan
    out = []
    if isinstance(plan, TimeTriggeredPlan):
        for start, ai, dur in plan.timed_actions:
            out.append(PlanAction(float(start), ai.action.name, [str(p) for p in ai.actual_parameters],
                                  float(dur) if dur is not None else 0.0))
    elif isinstance(plan, SequentialPlan):
        for k, ai in enumerate(plan.actions):
            out.append(PlanAction(float(k), ai.action.name, [str(p) for p in ai.actual_parameters], 1.0))
    else:
        raise ValueError("unexpected plan kind %s" % type(plan).__name__)
    return out


def _to_up_plan(problem, actions, temporal):
    import unified_planning as up
    em = problem.environment.expression_manager
    acts = []
    for a in actions:
        if not problem.has_action(a.name):
            raise ValueError("the problem has no action '%s'" % a.name)
        for x in a.args:
            if not problem.has_object(x):
                raise ValueError("%s: unknown object '%s'" % (a.text(), x))
        ai = up.plans.ActionInstance(problem.action(a.name), tuple(em.ObjectExp(problem.object(x)) for x in a.args))
        acts.append((Fraction(a.start).limit_denominator(10 ** 6), ai,
                     Fraction(a.duration).limit_denominator(10 ** 6)) if temporal else ai)
    return up.plans.TimeTriggeredPlan(acts) if temporal else up.plans.SequentialPlan(acts)


def _validate(problem, plan):
    import unified_planning.shortcuts as ups
    from unified_planning.engines import ValidationResultStatus
    with ups.PlanValidator(problem_kind=problem.kind, plan_kind=plan.kind) as v:
        r = v.validate(problem, plan)
    if r.status == ValidationResultStatus.VALID:
        return True, ""
    why = [str(m.message) for m in (r.log_messages or [])]
    if getattr(r, "reason", None) is not None:
        why.append(r.reason.name.lower().replace("_", " "))
    if getattr(r, "inapplicable_action", None) is not None:
        why.append("at %s" % r.inapplicable_action)
    return False, ", ".join(why) or "invalid"


def handle(req):
    """One request, in the worker (or in-process, for tests): {"op": "plan" | "validate",
    "domain", "problem" (texts), "engine", "timeout", "seed" (LPG's), "plan" (PlanActions,
    validate)}."""
    from unified_planning.engines import PlanGenerationResultStatus as S
    from unified_planning.io import PDDLReader
    _env()
    t0 = time.monotonic()
    try:
        problem = PDDLReader().parse_problem_string(req["domain"], req["problem"])
    except Exception as e:  # the library raises several kinds for bad PDDL
        return PlanResult("error", message="the problem does not parse: %s" % e)
    temporal = req.get("temporal", True)
    if req["op"] == "validate":
        try:
            ok, why = _validate(problem, _to_up_plan(problem, req["plan"], temporal))
        except Exception as e:
            return PlanResult("invalid", message="the plan does not fit the problem: %s" % e)
        return PlanResult("solved" if ok else "invalid", req["plan"], "" if ok else why, validated=ok)
    import unified_planning.shortcuts as ups
    engine = req["engine"]
    # LPG's local search is randomised: its seed makes a plan reproducible.
    params = {"-seed": str(int(req.get("seed", 1)))} if engine == "lpg" else {}
    try:
        with ups.OneshotPlanner(name=_engine_name(engine), params=params) as p:
            kwargs = {"timeout": req["timeout"]} if engine != "tamer" else {}
            r = p.solve(problem, **kwargs)
    except Exception as e:
        return PlanResult("error", message="%s failed: %s" % (engine, e), engine=engine)
    dt = time.monotonic() - t0
    if r.status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY) and r.plan is not None:
        ok, why = _validate(problem, r.plan)
        acts = _to_actions(r.plan)
        if not ok:
            return PlanResult("invalid", acts, "the validator rejected %s's plan: %s" % (engine, why), dt, engine)
        return PlanResult("solved", acts, "", dt, engine, True)
    if r.status == S.TIMEOUT:
        return PlanResult("timeout", message="%s found no plan within %.1f s" % (engine, req["timeout"]),
                          planning_time=dt, engine=engine)
    if r.status in (S.UNSOLVABLE_PROVEN, S.UNSOLVABLE_INCOMPLETELY):
        return PlanResult("unsolvable", message="%s: the goals cannot be reached from the state" % engine,
                          planning_time=dt, engine=engine)
    # (LPG ends an unsolvable problem with an internal error)
    return PlanResult("unsolvable" if engine == "lpg" else "error",
                      message="%s found no plan (%s)" % (engine, r.status.name.lower()), planning_time=dt, engine=engine)


def _worker_main():
    """The worker: requests and results as pickles on its standard input and output
    (which it keeps for them alone: what the engines print goes to standard error)."""
    import warnings
    warnings.filterwarnings("ignore")
    proto_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    proto_in = os.fdopen(os.dup(0), "rb")
    _env()  # (the library's cold start, once)
    pickle.dump("ready", proto_out)
    proto_out.flush()
    while True:
        try:
            req = pickle.load(proto_in)
        except EOFError:
            return
        if req is None:
            return
        try:
            res = handle(req)
        except Exception as e:
            res = PlanResult("error", message="unexpected failure: %s" % e)
        pickle.dump(res, proto_out)
        proto_out.flush()


def worker_python():
    """The Python that runs the worker: $SSG_TASK_PYTHON, else the first python3 on PATH
    (the venv's, where scripts/env.sh puts it first: it has unified-planning), else this one."""
    return os.environ.get("SSG_TASK_PYTHON") or shutil.which("python3") or sys.executable


class TaskPlanner:
    """Plans and validates in a worker process that stays alive between requests."""

    def __init__(self):
        self._proc = None
        self.restarts = 0

    def _wait(self, seconds):
        r, _, _ = select.select([self._proc.stdout], [], [], max(0.0, seconds))
        return bool(r)

    def _start(self):
        env = dict(os.environ)
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        env["PYTHONPATH"] = here + os.pathsep + env.get("PYTHONPATH", "")
        self._proc = subprocess.Popen([worker_python(), "-c", "from ssg_task.planning import _worker_main; _worker_main()"],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
        try:
            if not self._wait(60.0) or pickle.load(self._proc.stdout) != "ready":
                raise EOFError
        except (EOFError, pickle.UnpicklingError):
            self._kill()
            raise RuntimeError("the planning worker did not start (is unified-planning installed? see requirements.txt)")

    def _kill(self):
        if self._proc is not None:
            self._proc.kill()
            self._proc.wait(5.0)
        self._proc = None

    def warm(self):
        """Starts the worker (and pays the library's cold start) now."""
        if self._proc is None or self._proc.poll() is not None:
            self._start()

    def close(self):
        if self._proc is not None and self._proc.poll() is None:
            try:
                pickle.dump(None, self._proc.stdin)
                self._proc.stdin.flush()
                self._proc.wait(2.0)
            except (OSError, subprocess.TimeoutExpired):
                pass
        self._kill()

    def _ask(self, req, wait):
        self.warm()
        t0 = time.monotonic()
        try:
            pickle.dump(req, self._proc.stdin)
            self._proc.stdin.flush()
        except OSError:
            self._kill()
            return PlanResult("error", message="the planning worker died")
        if not self._wait(wait):
            self._kill()
            self.restarts += 1
            return PlanResult("timeout", message="%s found no plan within %.1f s (stopped)" % (
                req.get("engine", "the validator"), req.get("timeout", wait)), planning_time=time.monotonic() - t0,
                engine=req.get("engine", ""))
        try:
            res = pickle.load(self._proc.stdout)
        except (EOFError, pickle.UnpicklingError):
            self._kill()
            return PlanResult("error", message="the planning worker died")
        res.planning_time = time.monotonic() - t0
        return res

    def plan(self, domain_text, problem_text, engine="lpg", time_limit=10.0, seed=1):
        """A validated plan, or why not. @p seed: LPG's (its search is randomised)."""
        if engine not in ENGINES:
            return PlanResult("error", message="unknown engine '%s' (known: %s)" % (engine, ", ".join(sorted(ENGINES))))
        req = {"op": "plan", "domain": domain_text, "problem": problem_text, "engine": engine,
               "timeout": float(time_limit), "temporal": ENGINES[engine], "seed": int(seed)}
        return self._ask(req, float(time_limit) + 2.0)

    def validate(self, domain_text, problem_text, actions, temporal=True):
        req = {"op": "validate", "domain": domain_text, "problem": problem_text, "plan": list(actions),
               "temporal": temporal}
        return self._ask(req, 30.0)
