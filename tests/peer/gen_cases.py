#!/usr/bin/env python3
"""Generate random frictionless gaussrx requests for the Simbody cross-check.

    gen_cases.py [--seed 2024] [--count 240] --out DIR

Writes DIR/case-NNN.json (request-format.md) and DIR/index.json (what each case
holds). Python 3 standard library only; the same seed gives the same files.

Every case is a physically valid system:
  - every joint type (fixed, spherical, revolute, prismatic, cylindrical,
    planar, custom), load 0 of case k taking the types in turn; custom joints
    cycle through all 15 (held translations, held rotations) counts, with
    random, non-unit, non-orthogonal constrained directions;
  - random rotations, as matrices (a few off by 1e-8, which the solver must
    replace by the nearest rotation) or as [w,x,y,z] quaternions;
  - inertias of solid boxes or ellipsoids (so the principal moments obey the
    triangle inequality), rotated into random axes, sometimes diagonal triples;
  - load/carrier mass ratios between 1e-3 and 1e1, and a few cases out to 1e3
    (Simbody's reactions lose accuracy as eps x ratio^2);
  - angular velocities consistent with the joints: the relative angular
    velocity lies in the joint's free rotations (sometimes the load's angular
    velocity is left out: it defaults to the carrier's), the pole's relative
    velocity in its free translations;
  - random active forces and moments, some bodies by free_acceleration, gravity
    in about half of the cases; some cases release a subset of joints, or all.
"""
import argparse
import json
import math
import os
import random

TYPES = ["fixed", "spherical", "revolute", "prismatic", "cylindrical", "planar", "custom"]
# (held translations, held rotations), all but (0, 0)
CUSTOM_COUNTS = [(t, r) for t in range(4) for r in range(4) if t + r > 0]


# ---- small vector helpers ------------------------------------------------------

def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def scale(s, a):
    return [s * x for x in a]


def add(*vs):
    return [sum(c) for c in zip(*vs)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    return scale(1.0 / norm(a), a)


def matvec(m, v):
    return [dot(row, v) for row in m]


def transpose(m):
    return [list(c) for c in zip(*m)]


def matmul(a, b):
    bt = transpose(b)
    return [[dot(r, c) for c in bt] for r in a]


def det3(m):
    return dot(m[0], cross(m[1], m[2]))


def inverse3(m):
    d = det3(m)
    cols = [cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1])]
    return [[c[i] / d for c in cols] for i in range(3)]


def nearest_rotation(m):
    """Polar factor of m (the nearest rotation), by Newton: R <- (R + R^-T)/2."""
    R = m
    for _ in range(30):
        Rit = transpose(inverse3(R))
        R = [[0.5 * (R[i][j] + Rit[i][j]) for j in range(3)] for i in range(3)]
    return R


def gauss(rng, s=1.0):
    return [rng.gauss(0, s) for _ in range(3)]


def random_quaternion(rng):
    q = [rng.gauss(0, 1) for _ in range(4)]
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def quat_matrix(q):
    """Hamilton R(q): load coordinates -> carrier coordinates (request-format.md)."""
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def perp_basis(e):
    """Two unit vectors completing the unit vector e to an orthonormal frame."""
    t = [1.0, 0.0, 0.0] if abs(e[0]) < 0.6 else [0.0, 1.0, 0.0]
    a = unit(sub(t, scale(dot(t, e), e)))
    return a, cross(e, a)


def orthonormal_span(vs):
    """Gram-Schmidt basis of span(vs)."""
    out = []
    for v in vs:
        for u in out:
            v = sub(v, scale(dot(v, u), u))
        out.append(unit(v))
    return out


def complement(held):
    """Orthonormal basis of the orthogonal complement of span(held)."""
    basis = orthonormal_span(held)
    out = []
    for e in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]):
        v = list(e)
        for u in basis + out:
            v = sub(v, scale(dot(v, u), u))
        if norm(v) > 1e-6:
            out.append(unit(v))
        if len(basis) + len(out) == 3:
            break
    return out


def random_directions(rng, n):
    """n linearly independent, non-unit, non-orthogonal directions, well conditioned."""
    while True:
        vs = [scale(rng.uniform(0.3, 3.0), unit(gauss(rng))) for _ in range(n)]
        if n < 2:
            return vs
        # reject near-dependent sets (smallest Gram-Schmidt residual)
        us = [unit(v) for v in vs]
        ok = norm(cross(us[0], us[1])) > 0.25
        if n == 3:
            ok = ok and abs(det3(us)) > 0.2
        if ok:
            return vs


# ---- bodies ----------------------------------------------------------------

def inertia(rng, mass, size):
    """Principal moments of a solid box or ellipsoid, in random axes."""
    a, b, c = (size * rng.uniform(0.3, 1.5) for _ in range(3))
    k = mass / 12.0 if rng.random() < 0.5 else mass / 5.0  # box or ellipsoid (semi-axes)
    d = [k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b)]
    if rng.random() < 0.15:
        return d, d  # diagonal triple, own axes are principal
    Q = quat_matrix(random_quaternion(rng))
    full = matmul(matmul(Q, [[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]), transpose(Q))
    full = [[0.5 * (full[i][j] + full[j][i]) for j in range(3)] for i in range(3)]
    return full, full


def as_matrix(I):
    if isinstance(I[0], list):
        return I
    return [[I[0], 0, 0], [0, I[1], 0], [0, 0, I[2]]]


def loads_on(rng, body, mass, size, omega):
    """Active loading or free accelerations for one body (own axes)."""
    if rng.random() < 0.25:
        fa = {}
        if rng.random() < 0.9:
            fa["linear"] = gauss(rng, 2.0)
        if rng.random() < 0.9:
            fa["angular"] = gauss(rng, 0.3)
        body["free_acceleration"] = fa
    elif rng.random() < 0.05:
        pass  # neither: zero active force and moment
    else:
        act = {}
        if rng.random() < 0.95:
            act["force"] = gauss(rng, 10.0 * mass)
        if rng.random() < 0.9:
            act["moment"] = gauss(rng, 2.0 * mass * size * size)
        body["active"] = act


# ---- joints ----------------------------------------------------------------

def held_directions(jtype, axis):
    """Held translation / rotation directions (carrier axes), request-format.md table."""
    E = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
    p = list(perp_basis(axis)) if axis else []
    return {
        "fixed": (E, E), "spherical": (E, []), "revolute": (E, p),
        "prismatic": (p, E), "cylindrical": (p, p), "planar": ([axis], E),
    }[jtype]


def make_joint(rng, jtype, custom_counts, speed):
    joint = {"type": jtype,
             "pole": {"load": gauss(rng, 1.5), "carrier": gauss(rng, 3.0)}}
    axis = None
    if jtype in ("revolute", "prismatic", "cylindrical", "planar"):
        axis_raw = scale(rng.uniform(0.2, 3.0), unit(gauss(rng)))
        joint["axis"] = axis_raw
        axis = unit(axis_raw)
    if jtype == "custom":
        nt, nr = custom_counts
        ht, hr = random_directions(rng, nt), random_directions(rng, nr)
        c = {}
        if nt or rng.random() < 0.5:
            c["translation"] = ht
        if nr or rng.random() < 0.5:
            c["rotation"] = hr
        joint["constrained"] = c
        held_t, held_r = [unit(v) for v in ht], [unit(v) for v in hr]
    else:
        held_t, held_r = held_directions(jtype, axis)
    free_t, free_r = complement(held_t), complement(held_r)
    # relative velocity of the pole and relative angular velocity, free directions only
    v_rel = [0.0, 0.0, 0.0]
    for u in free_t:
        v_rel = add(v_rel, scale(rng.gauss(0, speed), u))
    w_rel = [0.0, 0.0, 0.0]
    mode = rng.random()
    if free_r and mode < 0.85:
        for u in free_r:
            w_rel = add(w_rel, scale(rng.gauss(0, 0.5), u))
    if free_t and rng.random() < 0.9:
        joint["relative_velocity"] = v_rel
    elif free_t:
        v_rel = [0.0, 0.0, 0.0]  # default: at relative rest
    return joint, w_rel


# ---- cases -----------------------------------------------------------------

def make_case(rng, k):
    extreme = k % 25 == 24  # a few cases with mass ratios out to 1e3
    n_loads = rng.choice([1, 1, 2, 3, 4, 5, 6, 8])
    if k % 40 == 39:
        n_loads = rng.randint(20, 40)
    m0 = 10 ** rng.uniform(2.0, 5.0)
    size0 = rng.uniform(1.0, 5.0)
    I0, _ = inertia(rng, m0, size0)
    w0 = gauss(rng, 0.3) if rng.random() < 0.9 else [0.0, 0.0, 0.0]
    carrier = {"name": "carrier" if rng.random() < 0.3 else "core", "mass": m0, "inertia": I0}
    if norm(w0) > 0 or rng.random() < 0.5:
        carrier["angular_velocity"] = w0
    loads_on(rng, carrier, m0, size0, w0)

    loads, summary = [], []
    for i in range(n_loads):
        if i == 0:
            jtype = TYPES[k % len(TYPES)]
        else:
            jtype = rng.choice(TYPES)
        counts = CUSTOM_COUNTS[(k // len(TYPES) + i) % len(CUSTOM_COUNTS)] if jtype == "custom" else None
        hi = 3.0 if extreme else 1.0
        mi = m0 * 10 ** rng.uniform(-3.0, hi)
        size = rng.uniform(0.5, 3.0)
        Ii, _ = inertia(rng, mi, size)
        q = random_quaternion(rng)
        R = quat_matrix(q)  # load -> carrier
        C = transpose(R)    # carrier -> load
        joint, w_rel = make_joint(rng, jtype, counts, speed=1.5)
        load = {"name": f"load-{i}-{jtype}", "mass": mi, "inertia": Ii}
        form = rng.random()
        if form < 0.45:
            load["orientation"] = {"quaternion": q}
        elif form < 0.5:
            load["orientation"] = {"quaternion": [x * (1 + 4e-7) for x in q]}
        elif form < 0.95:
            load["orientation"] = C
        else:
            # within the 1e-6 tolerance; the solver must take the nearest rotation
            noisy = [[x + rng.gauss(0, 1e-8) for x in row] for row in C]
            load["orientation"] = noisy
            C = nearest_rotation(noisy)  # what the solver will use
        if norm(w_rel) == 0 and rng.random() < 0.5:
            pass  # angular velocity left out: the carrier's
        else:
            w_abs = add(w0, w_rel)  # carrier axes
            load["angular_velocity"] = matvec(C, w_abs)
        loads_on(rng, load, mi, size, None)
        load["joint"] = joint
        loads.append(load)
        summary.append({"type": jtype, "custom_held": counts, "mass_ratio": mi / m0})

    req = {"carrier": carrier, "loads": loads}
    if rng.random() < 0.5:
        req["gravity"] = rng.choice([[0.0, 0.0, -9.81], gauss(rng, 5.0)])
    opts = {}
    if rng.random() < 0.2:
        names = [l["name"] for l in loads]
        if rng.random() < 0.3:
            opts["release"] = "all"
        else:
            opts["release"] = rng.sample(names, rng.randint(1, len(names)))
    if rng.random() < 0.3:
        opts["solver"] = rng.choice(["auto", "dense", "structured"])
    if opts:
        req["options"] = opts
    return req, {"loads": summary, "release": opts.get("release"), "solver": opts.get("solver", "auto")}


def main():
    ap = argparse.ArgumentParser(description="random frictionless gaussrx requests")
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--count", type=int, default=240)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    index = {"seed": a.seed, "count": a.count, "cases": {}}
    for k in range(a.count):
        req, summary = make_case(rng, k)
        name = f"case-{k:03d}.json"
        with open(os.path.join(a.out, name), "w") as f:
            json.dump(req, f, indent=1)
            f.write("\n")
        index["cases"][name] = summary
    types = sorted({l["type"] for c in index["cases"].values() for l in c["loads"]})
    index["joint_types"] = types
    index["custom_held_counts"] = sorted({tuple(l["custom_held"]) for c in index["cases"].values()
                                          for l in c["loads"] if l["custom_held"]})
    with open(os.path.join(a.out, "index.json"), "w") as f:
        json.dump(index, f, indent=1)
        f.write("\n")
    print(f"gen_cases: {a.count} cases (seed {a.seed}) in {a.out}; joint types: {', '.join(types)}")


if __name__ == "__main__":
    main()
