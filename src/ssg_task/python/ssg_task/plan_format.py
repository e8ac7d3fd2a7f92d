"""Plans as text, in the format PDDL planners and validators use:
    0.000: (pick movo/left ...) [8.500]
one action a line: its start [s], the action and its arguments, its duration [s]."""
import re

from ssg_task.pddl import valid_name

_LINE = re.compile(r"^\s*(\d+(?:\.\d*)?)\s*:\s*\(\s*([^()]+?)\s*\)\s*(?:\[\s*(\d+(?:\.\d*)?)\s*\])?\s*$")


class PlanAction:
    """One action of a plan: when it starts and for how long [s], its name and arguments."""

    __slots__ = ("start", "name", "args", "duration")

    def __init__(self, start, name, args, duration):
        self.start, self.name, self.args, self.duration = float(start), name, tuple(args), float(duration)

    @property
    def end(self):
        return self.start + self.duration

    def text(self):
        return "(%s)" % " ".join((self.name,) + self.args)

    def __repr__(self):
        return "%.3f: %s [%.3f]" % (self.start, self.text(), self.duration)

    def __eq__(self, other):
        return (isinstance(other, PlanAction) and (self.name, self.args) == (other.name, other.args)
                and abs(self.start - other.start) < 1e-6 and abs(self.duration - other.duration) < 1e-6)


def write_plan(actions):
    """The plan as text, one line an action, in start order."""
    return "".join("%.3f: %s [%.3f]\n" % (a.start, a.text(), a.duration)
                   for a in sorted(actions, key=lambda a: (a.start, a.name, a.args)))


def parse_plan(text):
    """PlanActions from plan text; ';' comments and blank lines are skipped. A line
    without a duration takes 0. Raises ValueError naming the line that does not parse."""
    out = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split(";", 1)[0].strip()
        if not line:
            continue
        m = _LINE.match(line)
        if not m:
            raise ValueError("plan line %d: '%s' is not 'time: (action args) [duration]'" % (n, raw.strip()))
        words = m.group(2).lower().split()
        for w in words:
            if not valid_name(w):
                raise ValueError("plan line %d: '%s' is not a PDDL name" % (n, w))
        out.append(PlanAction(m.group(1), words[0], words[1:], m.group(3) or 0.0))
    return out
