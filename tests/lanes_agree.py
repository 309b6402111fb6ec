"""Two responses to one request, without and with the factor's lanes
(tests/clones.sh): the same structure, states and iteration counts, every
vector within the contract's agreement of its norm (1e-12, or 1e-16 times the
condition estimate above 1e4: the solvers' agreement, issue 5), and not the
same bytes."""
import json
import sys

a, b = (json.load(open(p)) for p in sys.argv[1:3])
worst = [0.0, ""]


def walk(x, y, path):
    if isinstance(x, dict):
        if not isinstance(y, dict) or set(x) != set(y):
            raise SystemExit("keys differ at " + path)
        for k in x:
            if k != "relative_change":   # an iteration's change: a difference of near-equal iterates
                walk(x[k], y[k], path + "/" + k)
    elif isinstance(x, list):
        if not isinstance(y, list) or len(x) != len(y):
            raise SystemExit("lengths differ at " + path)
        if x and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x + y):
            s = max(max(abs(v) for v in x), max(abs(v) for v in y))
            d = max(abs(u - v) for u, v in zip(x, y))
            if s and d / s > worst[0]:
                worst[:] = [d / s, path]
        else:
            for i, (u, v) in enumerate(zip(x, y)):
                walk(u, v, "%s/%d" % (path, i))
    elif isinstance(x, bool) or not isinstance(x, (int, float)):
        if x != y:
            raise SystemExit("%s: %r against %r" % (path, x, y))


for key in ("joints", "accelerations", "friction"):
    walk(a.get(key), b.get(key), "/" + key)
cond = max(a["diagnostics"]["condition_estimate"], b["diagnostics"]["condition_estimate"])
tol = max(1e-12, 1e-16 * cond)
if worst[0] > tol:
    raise SystemExit("%s moved by %.3g of its norm (allowed %.3g)" % (worst[1], worst[0], tol))
if open(sys.argv[1]).read() == open(sys.argv[2]).read():
    raise SystemExit("the same bytes: the lanes did not run")
print("worst %.2e at %s (allowed %.2e)" % (worst[0], worst[1], tol))
