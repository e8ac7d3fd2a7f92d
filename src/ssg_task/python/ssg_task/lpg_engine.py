"""up-lpg's engine, reading the plan lines of the LPG-td 1.4 that it ships
("0.0002:   (PICK A0 B0 I0 S0) [8.0000])"), whose closing ')' up-lpg's own parser
refuses. Registered with unified-planning as "ssg-lpg" (planning.py)."""
import re
from fractions import Fraction

import unified_planning as up
from up_lpg.lpg_planner import LPGEngine

_LINE = re.compile(r"^([\d.]+)\s*:\s*\(\s*([^()]+?)\s*\)\s*(?:\[([\d.]+)\])?\s*\)?$")


class SsgLpgEngine(LPGEngine):
    @property
    def name(self):
        return "ssg-lpg"

    def _plan_from_file(self, problem, plan_filename, get_item_named):
        acts = []
        temporal = "CONTINUOUS_TIME" in problem.kind.features
        em = problem.environment.expression_manager
        with open(plan_filename) as f:
            for raw in f:
                line = raw.split(";", 1)[0].strip()
                if not line:
                    continue
                m = _LINE.match(line)
                if not m:
                    if "no solution" in line.lower():
                        return None
                    raise up.exceptions.UPException("LPG plan line not understood: %s" % line)
                words = m.group(2).lower().split()
                ai = up.plans.ActionInstance(get_item_named(words[0]),
                                             tuple(em.ObjectExp(get_item_named(w)) for w in words[1:]))
                acts.append((Fraction(m.group(1)), ai, Fraction(m.group(3) or "0")) if temporal else ai)
        return up.plans.TimeTriggeredPlan(acts) if temporal else up.plans.SequentialPlan(acts)
