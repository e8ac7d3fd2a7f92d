"""The filter of thesis 5.2 (Algorithm 3, line 5): the static facts of the problem that
the plan's preconditions rely on, the intersection of the problem's static facts with
the union of every plan action's preconditions. While the plan runs, a change of one of
these facts in the knowledge base (a base pushed so an arm no longer reaches a place, a
handover no longer possible) invalidates the actions that rely on it."""


def ground_preconditions(domain, action):
    """The atoms that PlanAction @p action's preconditions need, its arguments in place
    of the schema's variables. Raises ValueError for an action the domain lacks or the
    wrong number of arguments."""
    schema = domain.actions.get(action.name)
    if schema is None:
        raise ValueError("the domain has no action '%s'" % action.name)
    if len(schema.params) != len(action.args):
        raise ValueError("%s: '%s' takes %d arguments, got %d" % (action.text(), action.name, len(schema.params),
                                                                   len(action.args)))
    bind = {v: a for (v, _), a in zip(schema.params, action.args)}
    return {(atom[0],) + tuple(bind.get(x, x) for x in atom[1:]) for atom in schema.needs}


def construct_filter(domain, static_facts, plan):
    """{fact: [indices of the plan's actions that need it]}: the static facts that the
    plan relies on."""
    static = set(static_facts)
    out = {}
    for k, a in enumerate(plan):
        for f in ground_preconditions(domain, a):
            if f in static:
                out.setdefault(f, []).append(k)
    return out


def violated(filter_, facts):
    """The filter's facts that no longer hold in @p facts, each with the actions that need it."""
    return {f: ks for f, ks in filter_.items() if f not in facts}
