"""The knowledge base: instances by type, ground facts, numeric functions and goals,
checked against the domain (a fact's predicate, arity and argument types), with a
version that grows with every change and listeners told of each one. No ROS: the
knowledge base node serves it."""
import math
import threading

from ssg_task.pddl import Domain, PddlError, fact_text, parse_fact, valid_name


class KnowledgeError(ValueError):
    """An update that does not fit the domain or the instances; the message names it."""


class KnowledgeBase:
    def __init__(self, domain):
        self.domain = domain if isinstance(domain, Domain) else Domain(domain)
        self.lock = threading.RLock()
        self.instances = {}   # name -> type
        self.facts = set()    # ground atoms (tuples)
        self.functions = {}   # (name, args...) -> value
        self.goals = set()
        self.version = 0
        self.listeners = []   # f(op, kind, item) after each change

    # ---- checks -------------------------------------------------------------------
    def _check_atom(self, atom, signatures, what):
        name, args = atom[0], atom[1:]
        if name not in signatures:
            raise KnowledgeError("%s %s: the domain has no %s '%s' (it has: %s)" % (
                what, fact_text(atom), "function" if what == "function" else "predicate", name,
                ", ".join(sorted(signatures))))
        types = signatures[name]
        if len(args) != len(types):
            raise KnowledgeError("%s %s: '%s' takes %d arguments, got %d" % (
                what, fact_text(atom), name, len(types), len(args)))
        for a, t in zip(args, types):
            if a not in self.instances:
                raise KnowledgeError("%s %s: unknown instance '%s'" % (what, fact_text(atom), a))
            if not self.domain.is_a(self.instances[a], t):
                raise KnowledgeError("%s %s: '%s' is a %s, not a %s" % (
                    what, fact_text(atom), a, self.instances[a], t))

    def _atom(self, fact, variables=False):
        if isinstance(fact, str):
            try:
                return parse_fact(fact, variables)
            except PddlError as e:
                raise KnowledgeError(str(e))
        return tuple(fact)

    def _changed(self, op, kind, item):
        self.version += 1
        for f in list(self.listeners):
            f(op, kind, item)

    # ---- updates ------------------------------------------------------------------
    def add_instance(self, name, type_):
        with self.lock:
            if not valid_name(name):
                raise KnowledgeError("instance '%s': not a PDDL name (a letter, then letters, digits, '_' or '-')"
                                     % name)
            if type_ not in self.domain.types:
                raise KnowledgeError("instance '%s': the domain has no type '%s' (it has: %s)" % (
                    name, type_, ", ".join(sorted(self.domain.types))))
            if self.instances.get(name) == type_:
                return False
            if name in self.instances:
                raise KnowledgeError("instance '%s' is a %s already" % (name, self.instances[name]))
            self.instances[name] = type_
            self._changed("add", "instance", (name, type_))
            return True

    def remove_instance(self, name):
        """Removes the instance and every fact, function and goal that names it."""
        with self.lock:
            if name not in self.instances:
                return False
            for f in [f for f in self.facts if name in f[1:]]:
                self.remove_fact(f)
            for k in [k for k in self.functions if name in k[1:]]:
                self._changed("remove", "function", (k, self.functions.pop(k)))
            for g in [g for g in self.goals if name in g[1:]]:
                self.remove_goal(g)
            t = self.instances.pop(name)
            self._changed("remove", "instance", (name, t))
            return True

    def _add(self, store, kind, fact):
        """Adds @p fact to @p store (facts or goals), checked; whether it was new."""
        with self.lock:
            atom = self._atom(fact)
            self._check_atom(atom, self.domain.predicates, kind)
            if atom in store:
                return False
            store.add(atom)
            self._changed("add", kind, atom)
            return True

    def _remove(self, store, kind, fact):
        with self.lock:
            atom = self._atom(fact)
            if atom not in store:
                return False
            store.discard(atom)
            self._changed("remove", kind, atom)
            return True

    def add_fact(self, fact):
        return self._add(self.facts, "fact", fact)

    def remove_fact(self, fact):
        return self._remove(self.facts, "fact", fact)

    def set_facts(self, predicate, facts):
        """Makes the facts of @p predicate exactly @p facts (what a recomputed geometric
        relation does); returns (added, removed)."""
        with self.lock:
            want = {self._atom(f) for f in facts}
            for a in want:
                if a[0] != predicate:
                    raise KnowledgeError("fact %s is not a '%s' fact" % (fact_text(a), predicate))
                self._check_atom(a, self.domain.predicates, "fact")
            have = {f for f in self.facts if f[0] == predicate}
            for f in sorted(have - want):
                self.remove_fact(f)
            for f in sorted(want - have):
                self.add_fact(f)
            return sorted(want - have), sorted(have - want)

    def set_function(self, name, args, value):
        with self.lock:
            key = (name,) + tuple(args)
            self._check_atom(key, self.domain.functions, "function")
            value = float(value)
            if not math.isfinite(value):
                raise KnowledgeError("function %s: value %r is not finite" % (fact_text(key), value))
            if self.functions.get(key) == value:
                return False
            self.functions[key] = value
            self._changed("add", "function", (key, value))
            return True

    def add_goal(self, fact):
        return self._add(self.goals, "goal", fact)

    def remove_goal(self, fact):
        return self._remove(self.goals, "goal", fact)

    def clear_goals(self):
        with self.lock:
            for g in sorted(self.goals):
                self.remove_goal(g)

    # ---- queries ------------------------------------------------------------------
    def of_type(self, type_):
        with self.lock:
            return sorted(n for n, t in self.instances.items() if self.domain.is_a(t, type_))

    def query(self, pattern):
        """The facts that match @p pattern: a fact whose arguments may be variables
        ("?x") that match anything, e.g. "(in ?i bag)"."""
        with self.lock:
            p = self._atom(pattern, variables=True)
            out = []
            for f in self.facts:
                if len(f) == len(p) and f[0] == p[0] and all(a.startswith("?") or a == b for a, b in zip(p[1:], f[1:])):
                    out.append(f)
            return sorted(out)

    def holds(self, fact):
        with self.lock:
            return self._atom(fact) in self.facts

    def static_facts(self):
        """The facts of predicates that no action changes."""
        with self.lock:
            static = self.domain.static_predicates()
            return {f for f in self.facts if f[0] in static}

    def restore(self, snap):
        """Puts the knowledge back as it was in @p snap (a snapshot()), change by change
        (the listeners hear each): what makes an update all or nothing."""
        with self.lock:
            for g in sorted(self.goals - snap["goals"]):
                self.remove_goal(g)
            for f in sorted(self.facts - snap["facts"]):
                self.remove_fact(f)
            for n in sorted(set(self.instances) - set(snap["instances"])):
                self.remove_instance(n)
            for n, t in sorted(snap["instances"].items()):
                if n not in self.instances:
                    self.add_instance(n, t)
            for f in sorted(snap["facts"] - self.facts):
                self.add_fact(f)
            for g in sorted(snap["goals"] - self.goals):
                self.add_goal(g)
            for k, v in sorted(snap["functions"].items()):
                self.set_function(k[0], k[1:], v)

    def snapshot(self):
        """A copy of the instances, facts, functions and goals, for problem generation."""
        with self.lock:
            return {"instances": dict(self.instances), "facts": set(self.facts), "functions": dict(self.functions),
                    "goals": set(self.goals), "version": self.version}
