"""A PDDL problem from the knowledge base: its instances as objects, its facts and (for
a temporal domain) its functions as the initial state, its goals. The text is the same
for the same knowledge, whatever the order it came in (sorted), so that it can be
compared with a golden file."""
from ssg_task.pddl import fact_text


def _fmt(v):
    s = ("%.3f" % v).rstrip("0").rstrip(".")
    return s if s not in ("", "-0") else "0"


MISSING = 1000.0  # [s] the value of a function the knowledge base has none for


def generate_problem(domain, snapshot, name="ssg_task", missing=MISSING):
    """The problem text. @p snapshot is KnowledgeBase.snapshot(). In a temporal domain
    every function gets a value for every tuple of arguments (the planners refuse an
    undefined one): those the knowledge base has none for take @p missing (the
    durations of actions whose preconditions never hold, such as a move between two
    robots' poses). Raises ValueError when there is no goal."""
    goals = sorted(snapshot["goals"])
    if not goals:
        raise ValueError("no goals: nothing to plan")
    by_type = {}
    for n, t in snapshot["instances"].items():
        by_type.setdefault(t, []).append(n)
    lines = ["(define (problem %s)" % name, "  (:domain %s)" % domain.name, "  (:objects"]
    for t in sorted(by_type):
        lines.append("    %s - %s" % (" ".join(sorted(by_type[t])), t))
    lines.append("  )")
    lines.append("  (:init")
    for f in sorted(snapshot["facts"]):
        lines.append("    " + fact_text(f))
    if domain.temporal:
        for fname, types in sorted(domain.functions.items()):
            for args in _ground(types, domain, snapshot["instances"]):
                key = (fname,) + args
                lines.append("    (= %s %s)" % (fact_text(key), _fmt(snapshot["functions"].get(key, missing))))
    lines.append("  )")
    lines.append("  (:goal (and")
    for g in goals:
        lines.append("    " + fact_text(g))
    lines.append("  ))")
    lines.append(")")
    return "\n".join(lines) + "\n"


def _ground(types, domain, instances):
    """Every tuple of instances of the given types, in sorted order."""
    pools = [sorted(n for n, t in instances.items() if domain.is_a(t, want)) for want in types]
    out = [()]
    for pool in pools:
        out = [o + (n,) for o in out for n in pool]
    return out
