#!/usr/bin/env python3
"""Cross-check gaussrx against the Simbody peer, request by request.

    compare.py [--peer BIN] [--gaussrx BIN] [--reference gaussrx|expected]
               [--tol 1e-9] [--verbose] REQUEST.json|DIR ...

For every request the peer (simbody_peer) is run; its answer is compared with
the reference: `gaussrx solve FILE` (default), or with `--reference expected`
the fixture answer NAME.expected.json beside NAME.request.json, or with
`--reference kkt` kkt_reference.py (physics.md's KKT system in plain Python;
no release) — the last two validate the peer itself.

Measures (fixtures/README.md), per case, the largest of:
  force   max |Δ R_i|              / R,      R = max(max |R_i|, max |M_i| / 1 m)
  moment  max |Δ M_i|              / (R·1 m)
  linear  max |Δ V̇_b|             / A,      A = max(max |V̇_b|, max |ω̇_b|·1 m)
  angular max |Δ ω̇_b|             / (A/1 m)
over all joints and bodies (and, with options.release, the same again for the
state after separation: joints_after, accelerations_after,
relative_pole_accelerations, relative to A after release). A case passes when
that largest relative disagreement is below --tol. The relative difference of
min ΔZ (and, after a release, of ΔS and S⁻, S⁺) is printed too, for information (an energy can lose digits that the
accelerations keep, so it does not decide pass or fail).

Requests the peer cannot model (Coulomb friction) are skipped with the peer's
reason. The last line is `N passed, N failed`; the exit status is 1 if any case
failed (or nothing was compared), else 0.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run_json(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    try:
        doc = json.loads(p.stdout) if p.stdout.strip() else None
    except json.JSONDecodeError as e:
        doc = None
        p = subprocess.CompletedProcess(cmd, p.returncode, p.stdout, p.stderr + f"\n(bad JSON: {e})")
    return p.returncode, doc, p.stderr.strip()


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def diff(a, b):
    return norm([x - y for x, y in zip(a, b)])


def reactions(doc, key):
    return {j["load"]: j for j in doc.get(key, [])}


def accelerations(acc):
    out = {"<carrier>": acc["carrier"]}
    for l in acc.get("loads", []):
        out[l["name"]] = l
    return out


def compare_state(got, ref, jkey, akey, where):
    """Largest relative disagreement of one state (joints + accelerations)."""
    worst = (0.0, "")
    rj, gj = reactions(ref, jkey), reactions(got, jkey)
    if set(rj) != set(gj):
        return (math.inf, f"{where}: joints differ: {sorted(gj)} vs {sorted(rj)}")
    if rj:
        R = max(max(norm(j["force"]) for j in rj.values()),
                max(norm(j["moment"]) for j in rj.values()))
        R = R if R > 0 else 1.0
        for name, j in rj.items():
            ef = diff(gj[name]["force"], j["force"]) / R
            em = diff(gj[name]["moment"], j["moment"]) / R
            worst = max(worst, (ef, f"{where} force of {name}"), (em, f"{where} moment of {name}"))
    ra, ga = accelerations(ref[akey]), accelerations(got[akey])
    if set(ra) != set(ga):
        return (math.inf, f"{where}: bodies differ")
    A = max(max(norm(b["linear"]) for b in ra.values()), max(norm(b["angular"]) for b in ra.values()))
    A = A if A > 0 else 1.0
    for name, b in ra.items():
        el = diff(ga[name]["linear"], b["linear"]) / A
        ew = diff(ga[name]["angular"], b["angular"]) / A
        worst = max(worst, (el, f"{where} linear acceleration of {name}"),
                    (ew, f"{where} angular acceleration of {name}"))
    return worst


def rel(a, b, scale=0.0):
    """|a − b| relative to max(|b|, scale) (scale: for quantities that may vanish)."""
    return abs(a - b) / max(abs(b), scale, 1e-300) if a != b else 0.0


def compare(got, ref):
    worst = compare_state(got, ref, "joints", "accelerations", "")
    info = {"dz": rel(got["least_constraint"]["min_delta_z"], ref["least_constraint"]["min_delta_z"])}
    if "separation" in ref or "separation" in got:
        if "separation" not in ref or "separation" not in got:
            return (math.inf, "separation missing on one side"), info
        gs, rs = got["separation"], ref["separation"]
        worst = max(worst, compare_state(gs, rs, "joints_after", "accelerations_after", "after release:"))
        ra = accelerations(rs["accelerations_after"])
        A = max(max(norm(b["linear"]) for b in ra.values()), max(norm(b["angular"]) for b in ra.values())) or 1.0
        rr = {r["load"]: r for r in rs.get("relative_pole_accelerations", [])}
        gr = {r["load"]: r for r in gs.get("relative_pole_accelerations", [])}
        if set(rr) != set(gr):
            return (math.inf, "relative_pole_accelerations: loads differ"), info
        for name, r in rr.items():
            for k in ("linear", "angular"):
                worst = max(worst, (diff(gr[name][k], r[k]) / A, f"after release: relative pole acceleration ({k}) of {name}"))
        for k in ("delta_s", "energy_before", "energy_after", "min_delta_z_after"):
            if k in gs and k in rs:  # relative to ΔZ before (≥ ΔS, ΔZ after)
                info[k] = rel(gs[k], rs[k], abs(rs.get("min_delta_z_before", 0.0)))
    return worst, info


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--peer", default=os.path.join("build", "peer", "simbody_peer"))
    ap.add_argument("--gaussrx", default=os.path.join("build", "gaussrx"))
    ap.add_argument("--reference", choices=("gaussrx", "expected", "kkt"), default="gaussrx")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--verbose", "-v", action="store_true")
    ap.add_argument("requests", nargs="+", help="request files, or directories of them (*.request.json if any, else *.json but index.json)")
    a = ap.parse_args()
    paths = []
    for p in a.requests:
        if os.path.isdir(p):
            names = sorted(os.listdir(p))
            reqs = [f for f in names if f.endswith(".request.json")]  # a fixture directory
            if not reqs:
                reqs = [f for f in names if f.endswith(".json") and f != "index.json"]
            paths += [os.path.join(p, f) for f in reqs]
        else:
            paths.append(p)

    passed, failed, skipped = 0, 0, []
    worst = (-1.0, None, "")
    for path in paths:
        rc, peer, err = run_json([a.peer, path])
        if rc != 0 or peer is None:
            failed += 1
            print(f"FAIL {path}: peer exited {rc}: {err}")
            continue
        if peer.get("status") == "skipped":
            skipped.append((path, peer.get("reason", "")))
            continue
        if a.reference == "expected":
            ref_path = path.replace(".request.json", ".expected.json")
            try:
                with open(ref_path) as f:
                    ref = json.load(f)
            except OSError as e:
                failed += 1
                print(f"FAIL {path}: {e}")
                continue
        elif a.reference == "kkt":
            rc, ref, err = run_json([sys.executable, os.path.join(HERE, "kkt_reference.py"), path])
            if ref is not None and ref.get("status") == "skipped":
                skipped.append((path, ref.get("reason", "")))
                continue
            if ref is None or ref.get("status") != "ok":
                failed += 1
                print(f"FAIL {path}: kkt_reference exited {rc}: {err}")
                continue
        else:
            rc, ref, err = run_json([a.gaussrx, "solve", path])
            if ref is None or ref.get("status") != "ok":
                failed += 1
                msg = json.dumps(ref.get("error")) if ref else err
                print(f"FAIL {path}: gaussrx exited {rc}: {msg}")
                continue
        (e, what), info = compare(peer, ref)
        extra = " ".join(f"{k}={v:.1e}" for k, v in info.items())
        if e < a.tol:
            passed += 1
            if a.verbose:
                print(f"ok   {path}: {e:.2e} ({what.strip()}) {extra}")
        else:
            failed += 1
            print(f"FAIL {path}: {e:.2e} at {what.strip()} {extra}")
        if e > worst[0]:
            worst = (e, path, what.strip())

    for path, reason in skipped:
        print(f"skipped {path}: {reason}")
    if worst[1] is not None:
        print(f"worst: {worst[0]:.3e} in {worst[1]} ({worst[2]}); tolerance {a.tol:g}, reference {a.reference}")
    if skipped:
        print(f"{len(skipped)} skipped (reasons above)")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
