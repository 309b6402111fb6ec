#!/usr/bin/env python3
"""A third route for frictionless requests: physics.md §2-§3 in plain Python.

    kkt_reference.py FILE      prints joints[].force/moment, accelerations and
                               least_constraint in the response format's shape

Only for checking the Simbody peer (compare.py --reference kkt) where gaussrx is
not at hand: it builds the constraint rows J, c of physics.md §2 (carrier
coordinates, held directions as given), solves the full KKT system
[M Jᵀ; J 0] [q̈; −λ] = [M a; −c] by Gaussian elimination with partial pivoting
and one step of iterative refinement, and reports R_i = B_v λ_v, M_i = B_ω λ_ω.
No friction, no release (it says so and exits 3). Python 3 standard library only.
"""
import json
import math
import sys


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


def mv(m, v):
    return [dot(r, v) for r in m]


def tr(m):
    return [list(c) for c in zip(*m)]


def mm(a, b):
    bt = tr(b)
    return [[dot(r, c) for c in bt] for r in a]


def inv3(m):
    d = dot(m[0], cross(m[1], m[2]))
    cols = [cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1])]
    return [[c[i] / d for c in cols] for i in range(3)]


def nearest_rotation(m):
    R = m
    for _ in range(40):
        Rit = tr(inv3(R))
        R = [[0.5 * (R[i][j] + Rit[i][j]) for j in range(3)] for i in range(3)]
    return R


def perp2(e):
    t = [1.0, 0.0, 0.0] if abs(e[0]) < 0.6 else [0.0, 1.0, 0.0]
    a = unit([t[i] - dot(t, e) * e[i] for i in range(3)])
    return [a, cross(e, a)]


def solve(A, b):
    """Gaussian elimination with partial pivoting (A is copied)."""
    n = len(b)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for k in range(n):
        p = max(range(k, n), key=lambda i: abs(M[i][k]))
        M[k], M[p] = M[p], M[k]
        piv = M[k][k]
        rowk = M[k]
        for i in range(k + 1, n):
            f = M[i][k] / piv
            if f:
                Mi = M[i]
                for j in range(k, n + 1):
                    Mi[j] -= f * rowk[j]
    x = [0.0] * n
    for i in range(n - 1, -1, -1):
        x[i] = (M[i][n] - sum(M[i][j] * x[j] for j in range(i + 1, n))) / M[i][i]
    return x


def body(b, C, g):
    I = b["inertia"]
    I = I if isinstance(I[0], list) else [[I[0], 0, 0], [0, I[1], 0], [0, 0, I[2]]]
    I = [[0.5 * (I[i][j] + I[j][i]) for j in range(3)] for i in range(3)]
    w = b["omega"]
    if "free_acceleration" in b:
        fa = b["free_acceleration"]
        lin, ang = fa.get("linear", [0, 0, 0]), fa.get("angular", [0, 0, 0])
    else:
        act = b.get("active", {})
        F, Mo = act.get("force", [0, 0, 0]), act.get("moment", [0, 0, 0])
        lin = [F[i] / b["mass"] + mv(C, g)[i] for i in range(3)]
        Iw = mv(I, w)
        ang = mv(inv3(I), [Mo[i] - cross(w, Iw)[i] for i in range(3)])
    return I, lin, ang


def main():
    doc = json.load(open(sys.argv[1]))
    if "release" in doc.get("options", {}) or any(
            l["joint"].get("friction", {}).get("coefficient", 0) > 0 for l in doc["loads"]):
        print(json.dumps({"status": "skipped", "reason": "kkt_reference: no friction, no release"}))
        return 3
    g = doc.get("gravity", [0.0, 0.0, 0.0])
    car = doc["carrier"]
    car["omega"] = car.get("angular_velocity", [0.0, 0.0, 0.0])
    E = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]
    bodies = [(car, E)]
    for l in doc["loads"]:
        o = l.get("orientation")
        if o is None:
            C = E
        elif isinstance(o, dict):
            q = o["quaternion"]
            n = math.sqrt(dot(q, q))
            w, x, y, z = (c / n for c in q)
            R = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                 [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                 [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
            C = tr(R)
        else:
            C = nearest_rotation(o)
        l["omega"] = l.get("angular_velocity", mv(C, car["omega"]))
        bodies.append((l, C))
    nb = len(bodies)
    n = 6 * nb
    # mass matrix and free accelerations, carrier coordinates
    Mdiag = [[0.0] * n for _ in range(n)]
    a = [0.0] * n
    info = []
    for k, (b, C) in enumerate(bodies):
        I, lin, ang = body(b, C, g)
        Ic = mm(mm(tr(C), I), C)
        for i in range(3):
            Mdiag[6 * k + i][6 * k + i] = b["mass"]
            for j in range(3):
                Mdiag[6 * k + 3 + i][6 * k + 3 + j] = Ic[i][j]
        a[6 * k:6 * k + 3] = mv(tr(C), lin)
        a[6 * k + 3:6 * k + 6] = mv(tr(C), ang)
        info.append((I, lin, ang))
    w0 = car["omega"]
    rows, c, owners = [], [], []
    for li, l in enumerate(doc["loads"]):
        k = li + 1
        C = bodies[k][1]
        j = l["joint"]
        t = j["type"]
        ax = unit(j["axis"]) if "axis" in j else None
        if t == "custom":
            con = j["constrained"]
            Bv = [unit(e) for e in con.get("translation", [])]
            Bw = [unit(e) for e in con.get("rotation", [])]
        else:
            p = perp2(ax) if ax else []
            Bv = {"fixed": E, "spherical": E, "revolute": E, "prismatic": p, "cylindrical": p, "planar": [ax]}[t]
            Bw = {"fixed": E, "spherical": [], "revolute": p, "prismatic": E, "cylindrical": p, "planar": E}[t]
        wi = mv(tr(C), l["omega"])
        rho = mv(tr(C), j["pole"]["load"])
        r0 = j["pole"]["carrier"]
        vrel = j.get("relative_velocity", [0.0, 0.0, 0.0])
        civ = [cross(wi, cross(wi, rho))[i] - cross(w0, cross(w0, r0))[i] - 2 * cross(w0, vrel)[i] for i in range(3)]
        ciw = cross(wi, w0)
        for e in Bv:
            row = [0.0] * n
            # eᵀ[V̇_i − ρ̃ ω̇_i − V̇_0 + r̃0 ω̇_0]: −eᵀρ̃ω̇ = e·(ω̇ × ρ) = ω̇·(ρ × e),
            # eᵀr̃0ω̇_0 = e·(r0 × ω̇_0) = −ω̇_0·(r0 × e)
            re = cross(rho, e)
            r0e = cross(r0, e)
            for i in range(3):
                row[6 * k + i] = e[i]
                row[6 * k + 3 + i] = re[i]
                row[i] = -e[i]
                row[3 + i] = -r0e[i]
            rows.append(row)
            c.append(dot(e, civ))
            owners.append((li, "v", e))
        for e in Bw:
            row = [0.0] * n
            for i in range(3):
                row[6 * k + 3 + i] = e[i]
                row[3 + i] = -e[i]
            rows.append(row)
            c.append(dot(e, ciw))
            owners.append((li, "w", e))
    m = len(rows)
    N = n + m
    K = [[0.0] * N for _ in range(N)]
    rhs = [0.0] * N
    for i in range(n):
        for jj in range(n):
            K[i][jj] = Mdiag[i][jj]
        rhs[i] = dot(Mdiag[i], a)
    for r in range(m):
        for i in range(n):
            K[n + r][i] = rows[r][i]
            K[i][n + r] = -rows[r][i]  # M q̈ − Jᵀλ = M a
        rhs[n + r] = -c[r]
    x = solve(K, rhs)
    res = [rhs[i] - dot(K[i], x) for i in range(N)]
    dx = solve(K, res)
    x = [x[i] + dx[i] for i in range(N)]
    qdd, lam = x[:n], x[n:]
    out_j = []
    for li, l in enumerate(doc["loads"]):
        F, Mo = [0.0] * 3, [0.0] * 3
        for (o, kind, e), lv in zip(owners, lam):
            if o != li:
                continue
            tgt = F if kind == "v" else Mo
            for i in range(3):
                tgt[i] += e[i] * lv
        out_j.append({"load": l["name"], "type": l["joint"]["type"], "force": F, "moment": Mo})
    acc, dz = [], {}
    for k, (b, C) in enumerate(bodies):
        lin = mv(C, qdd[6 * k:6 * k + 3])
        ang = mv(C, qdd[6 * k + 3:6 * k + 6])
        acc.append((lin, ang))
        I, la, aa = info[k]
        dl = [la[i] - lin[i] for i in range(3)]
        da = [aa[i] - ang[i] for i in range(3)]
        dz[b.get("name", "carrier")] = 0.5 * (b["mass"] * dot(dl, dl) + dot(da, mv(I, da)))
    out = {"status": "ok", "joints": out_j,
           "accelerations": {"carrier": {"linear": acc[0][0], "angular": acc[0][1]},
                             "loads": [{"name": l["name"], "linear": acc[i + 1][0], "angular": acc[i + 1][1]}
                                       for i, l in enumerate(doc["loads"])]},
           "least_constraint": {"min_delta_z": sum(dz.values()), "by_body": dz}}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
