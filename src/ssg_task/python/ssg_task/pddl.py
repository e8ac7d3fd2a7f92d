"""A small reader of the PDDL this package writes and reads: s-expressions, the domain's
types, predicates, functions and action schemas (their parameters, the atoms their
preconditions need and the predicates their effects change), and ground facts such as
"(in soup_can bag)". Planning itself is unified-planning's (planning.py)."""
import re

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


class PddlError(ValueError):
    """Malformed PDDL text; the message says where."""


def parse_sexp(text):
    """The s-expressions of @p text (comments after ';' dropped) as nested lists of
    lower-case strings. Raises PddlError on unbalanced parentheses."""
    text = "\n".join(line.split(";", 1)[0] for line in text.splitlines())
    stack, out = [], []
    for tok in _TOKEN.findall(text):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if not stack:
                raise PddlError("unbalanced ')'")
            e = stack.pop()
            (stack[-1] if stack else out).append(e)
        else:
            (stack[-1] if stack else out).append(tok.lower())
    if stack:
        raise PddlError("unbalanced '(': %d left open" % len(stack))
    return out


def _typed_list(items):
    """[?a, ?b, -, arm, ?c, -, item] -> [(?a, arm), (?b, arm), (?c, item)]."""
    out, pending = [], []
    k = 0
    while k < len(items):
        if items[k] == "-":
            if k + 1 >= len(items) or not pending:
                raise PddlError("a '-' with no type or nothing before it in %s" % " ".join(items))
            out += [(p, items[k + 1]) for p in pending]
            pending, k = [], k + 2
        else:
            pending.append(items[k])
            k += 1
    out += [(p, "object") for p in pending]
    return out


_SKIPPED = {"or", "imply", "forall", "exists", "when", "=", "<", ">", "<=", ">=", "increase", "decrease", "assign",
            "scale-up", "scale-down"}


def _atoms(e, through_not, out):
    """The atoms of a condition or an effect, through and, at start, at end and over all,
    and with @p through_not through not as well (an effect's deletes); what the domains
    here do not use (disjunctions, quantifiers, numeric terms) is passed over."""
    if not isinstance(e, list) or not e:
        return out
    head = e[0]
    if head == "and":
        for x in e[1:]:
            _atoms(x, through_not, out)
    elif head in ("at", "over") and len(e) == 3:
        _atoms(e[2], through_not, out)
    elif head == "not":
        if through_not and len(e) == 2:
            _atoms(e[1], through_not, out)
    elif head not in _SKIPPED:
        out.append(tuple(e))
    return out


class Action:
    def __init__(self, name, params, needs, changes, durative):
        self.name = name
        self.params = params      # [(?var, type)]
        self.needs = needs        # atoms of its preconditions, with variables
        self.changes = changes    # the predicates its effects add or delete
        self.durative = durative


class Domain:
    """A domain's names: types (with parents), predicates and functions (typed
    parameters), actions (Action)."""

    def __init__(self, text):
        top = parse_sexp(text)
        if len(top) != 1 or not isinstance(top[0], list) or top[0][:1] != ["define"]:
            raise PddlError("a domain is one (define (domain NAME) ...)")
        d = top[0]
        self.text = text
        self.name = None
        self.requirements = []
        self.types = {}        # type -> parent
        self.predicates = {}   # name -> [type]
        self.functions = {}    # name -> [type]
        self.actions = {}      # name -> Action
        for part in d[1:]:
            if not isinstance(part, list) or not part:
                raise PddlError("unexpected '%s' in the domain" % part)
            key = part[0]
            if key == "domain":
                self.name = part[1]
            elif key == ":requirements":
                self.requirements = part[1:]
            elif key == ":types":
                for t, parent in _typed_list(part[1:]):
                    self.types[t] = parent
            elif key == ":predicates":
                for p in part[1:]:
                    self.predicates[p[0]] = [t for _, t in _typed_list(p[1:])]
            elif key == ":functions":
                for f in part[1:]:
                    if isinstance(f, list):
                        self.functions[f[0]] = [t for _, t in _typed_list(f[1:])]
            elif key in (":action", ":durative-action"):
                name, fields = part[1], dict(zip(part[2::2], part[3::2]))
                params = _typed_list(fields.get(":parameters", []))
                cond = fields.get(":precondition", fields.get(":condition", []))
                eff = fields.get(":effect", [])
                self.actions[name] = Action(name, params, _atoms(cond, False, []),
                                            {atom[0] for atom in _atoms(eff, True, [])}, key == ":durative-action")
        if self.name is None:
            raise PddlError("the domain has no name")
        self.temporal = any(a.durative for a in self.actions.values())

    def static_predicates(self):
        """The predicates that no action changes."""
        changed = set()
        for a in self.actions.values():
            changed |= a.changes
        return {p for p in self.predicates if p not in changed}

    def is_a(self, t, wanted):
        """Whether type @p t is @p wanted or one of its subtypes."""
        seen = set()
        while t is not None and t not in seen:
            if t == wanted:
                return True
            seen.add(t)
            t = self.types.get(t)
        return wanted == "object"


_NAME = re.compile(r"^[a-z][a-z0-9_\-]*$")


def valid_name(name):
    """Whether @p name is a PDDL name (a letter, then letters, digits, '_' or '-')."""
    return bool(_NAME.match(name))


def parse_fact(text, variables=False):
    """"(in soup_can bag)" -> ("in", "soup_can", "bag"); with @p variables, arguments may
    be "?x" (a query's pattern). Raises PddlError naming what is wrong."""
    if not isinstance(text, str):
        raise PddlError("a fact is a string such as '(in soup_can bag)', got %r" % (text,))
    try:
        e = parse_sexp(text)
    except PddlError as err:
        raise PddlError("'%s': %s" % (text, err))
    if len(e) != 1 or not isinstance(e[0], list) or not e[0]:
        raise PddlError("'%s' is not one fact such as '(in soup_can bag)'" % text)
    atom = e[0]
    if any(isinstance(x, list) for x in atom):
        raise PddlError("'%s': a fact is a predicate and its arguments, nothing nested" % text)
    for k, x in enumerate(atom):
        if not valid_name(x) and not (variables and k > 0 and x.startswith("?") and valid_name(x[1:])):
            raise PddlError("'%s': '%s' is not a PDDL name" % (text, x))
    return tuple(atom)


def fact_text(fact):
    return "(" + " ".join(fact) + ")"
