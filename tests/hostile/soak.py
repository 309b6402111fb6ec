#!/usr/bin/env python3
"""A bounded soak of gaussrxd with wrk on loopback: SOAK_SECONDS (60) at
SOAK_CONNECTIONS (256), valid and invalid requests mixed. Two wrk processes
share the connections, so that each answer can be judged: one sends only
valid requests (examples, fixtures, batches: each must be 200 with a
solution), one only invalid ones (malformed JSON, bad physics, wrong types,
wrong content type, method or path: each must be a 4xx JSON error); soak.lua
picks the bodies. Checks: no failed valid request, no 5xx (wrk's view and the
daemon's own log), no socket errors, VmRSS at the end within 10 % of its value
after the first 10 s, and the daemon still answers and exits 0 on SIGTERM.

    BUILD=build SOAK_SECONDS=60 python3 tests/hostile/soak.py     (make soak)

Last line "N passed, N failed".
"""

import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import catalogue  # noqa: E402
import hlib  # noqa: E402

SECONDS = int(os.environ.get("SOAK_SECONDS", "60"))
CONNECTIONS = int(os.environ.get("SOAK_CONNECTIONS", "256"))
# The baseline: after the first 10 s (a third of a shorter run).
BASELINE_AT = min(10.0, SECONDS / 3.0)
RSS_TOLERANCE = 0.10


def write_manifests(d):
    import json
    os.makedirs(d, exist_ok=True)
    valid, invalid = [], []

    def body(name, data):
        p = os.path.join(d, name)
        with open(p, "wb") as f:
            f.write(data)
        return p

    docs = []
    for p in hlib.example_paths() + hlib.fixture_paths():
        raw = hlib.read(p)
        docs.append(json.loads(raw))
        valid.append(("POST", "/v1/solve", "application/json", body("v-" + os.path.basename(p), raw)))
    valid.append(("POST", "/v1/solve", "application/json", body("v-base.json", catalogue.dumps(catalogue.base()).encode())))
    valid.append(("POST", "/v1/solve/batch", "application/json",
                  body("v-batch-8.json", json.dumps({"cases": docs[:8]}).encode())))
    valid.append(("POST", "/v1/solve/batch", "application/json",
                  body("v-batch-mixed.json", json.dumps({"cases": [catalogue.base(), {"carrier": 1}] * 4}).encode())))
    pick = {"malformed/double-comma", "truncated/292-of-586", "number/nan", "number/1e400", "type/carrier.mass=string",
            "type/loads=object", "mass/load-negative", "mass/carrier-zero", "inertia/asymmetric",
            "inertia/indefinite", "orientation/det-minus-1", "orientation/not-orthonormal", "axis/zero",
            "names/duplicate-loads", "loads/zero", "utf8/name-ff-fe", "depth/arrays-2000", "empty-body",
            "malformed/binary"}
    for c in catalogue.cases():
        if c.name in pick or c.name.startswith("truncated/"):
            invalid.append(("POST", "/v1/solve", "application/json", body("i-%d.json" % len(invalid), c.body)))
    good = catalogue.dumps(catalogue.base()).encode()
    invalid.append(("POST", "/v1/solve", "text/plain", body("i-ctype.json", good)))
    invalid.append(("POST", "/v1/solve", "-", body("i-noctype.json", good)))
    invalid.append(("GET", "/v1/solve", "-", "-"))
    invalid.append(("PUT", "/v1/solve/batch", "application/json", body("i-put.json", good)))
    invalid.append(("GET", "/nope", "-", "-"))
    invalid.append(("POST", "/v1/solve/batch", "application/json", body("i-batch-malformed.json", b'{"cases": [')))
    paths = {}
    for kind, rows in (("valid", valid), ("invalid", invalid)):
        p = os.path.join(d, kind + ".tsv")
        with open(p, "w") as f:
            for row in rows:
                f.write("\t".join(row) + "\n")
        paths[kind] = (p, len(rows))
    return paths


def run_wrk(port, manifest, kind, conns, seconds, out):
    cmd = ["wrk", "-t1", "-c%d" % conns, "-d%ds" % seconds, "--timeout", "10s", "--latency",
           "-s", os.path.join(hlib.HERE, "soak.lua"), "http://127.0.0.1:%d/" % port, "--", manifest, kind]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=seconds + 120)
    out[kind] = p.stdout + p.stderr


def parse(text):
    m = re.search(r"^SOAK (.*)$", text, re.M)
    if not m:
        return None
    fields = {}
    rest = m.group(1)
    fb = rest.split(" first_bad=", 1)
    for kv in fb[0].split():
        k, v = kv.split("=", 1)
        fields[k] = v if k == "kind" else float(v)
    fields["first_bad"] = fb[1] if len(fb) > 1 else ""
    rps = re.search(r"Requests/sec:\s+([\d.]+)", text)
    fields["rps"] = float(rps.group(1)) if rps else 0.0
    return fields


def main():
    r = hlib.Runner("soak")
    if subprocess.run(["sh", "-c", "command -v wrk"], capture_output=True).returncode != 0:
        r.fail("wrk is installed (make deps)")
        return r.finish()
    paths = write_manifests(os.path.join(hlib.OUT, "bodies"))
    # Each connection has one request in flight at most: with --batch-queue at
    # the connection count the daemon has no reason to shed (503) any batch.
    d = hlib.Daemon("soak", ["--max-connections", str(max(1024, 2 * CONNECTIONS)), "--timeout", "30",
                             "--batch-queue", str(max(64, CONNECTIONS))],
                    drop_request_lines=True).start()
    st, _, _ = hlib.solve(d.port, catalogue.dumps(catalogue.base()).encode())
    r.check("the daemon answers before the soak", st == 200)
    n_valid = max(1, CONNECTIONS * 3 // 4)
    n_invalid = max(1, CONNECTIONS - n_valid)
    r.section("wrk %d s: %d connections of valid requests (%d bodies), %d of invalid ones (%d)" %
              (SECONDS, n_valid, paths["valid"][1], n_invalid, paths["invalid"][1]))
    out = {}
    threads = [threading.Thread(target=run_wrk, args=(d.port, paths["valid"][0], "valid", n_valid, SECONDS, out)),
               threading.Thread(target=run_wrk, args=(d.port, paths["invalid"][0], "invalid", n_invalid, SECONDS,
                                                      out))]
    t0 = time.time()
    for t in threads:
        t.start()
    samples = []
    baseline = None
    while any(t.is_alive() for t in threads):
        el = time.time() - t0
        try:
            kb = d.rss_kb()
        except OSError:
            break
        samples.append((el, kb))
        if baseline is None and el >= BASELINE_AT:
            baseline = kb
        if el < SECONDS - 0.5:
            end_kb = kb
        time.sleep(0.5)
    for t in threads:
        t.join()
    alive = d.alive()
    r.check("the daemon is alive after the soak", alive, d.log_text()[-2000:])
    if not alive:
        return r.finish()
    final_kb = d.rss_kb()
    peak_kb = max(kb for _, kb in samples) if samples else 0

    def around(t):
        """The median of the samples within 1 s of t: one sample is noisy
        (glibc's arenas grow and trim as the threads allocate)."""
        near = sorted(kb for el, kb in samples if abs(el - t) <= 1.0)
        return near[len(near) // 2] if near else None

    baseline = around(BASELINE_AT) or baseline
    last_t = max((el for el, _ in samples if el < SECONDS - 0.5), default=None)
    end_kb = (around(last_t - 1.0) if last_t is not None else None) or end_kb
    v, i = parse(out.get("valid", "")), parse(out.get("invalid", ""))
    for kind, res in (("valid", v), ("invalid", i)):
        r.check("wrk (%s) ran and reported" % kind, res is not None, out.get(kind, "")[-1500:])
    if v is None or i is None:
        return r.finish()
    total = v["requests"] + i["requests"]
    r.note("soak %d s at %d connections: %d requests (%.0f/s): valid %d (%d failed), invalid %d (%d not a 4xx); "
           "5xx %d; socket errors valid %d/%d/%d/%d, invalid %d/%d/%d/%d (connect/read/write/timeout); "
           "latency valid p50 %.2f ms p99 %.2f ms max %.1f ms" %
           (SECONDS, CONNECTIONS, total, v["rps"] + i["rps"], v["requests"], v["bad"], i["requests"], i["bad"],
            v["s5xx"] + i["s5xx"], v["connect"], v["read"], v["write"], v["timeout"], i["connect"], i["read"],
            i["write"], i["timeout"], v["p50_ms"], v["p99_ms"], v["max_ms"]))
    r.check("valid requests: %d, none failed (%d)" % (v["requests"], v["bad"]),
            v["requests"] > 0 and v["bad"] == 0, v["first_bad"])
    r.check("invalid requests: %d, every one a 4xx JSON error (%d not)" % (i["requests"], i["bad"]),
            i["requests"] > 0 and i["bad"] == 0, i["first_bad"])
    r.check("no 5xx seen by wrk (%d)" % (v["s5xx"] + i["s5xx"]), v["s5xx"] + i["s5xx"] == 0)
    server_5xx = sum(n for k, n in d.request_lines.items() if k >= 500)
    server_0 = d.request_lines.get(0, 0)
    r.check("no 5xx in the daemon's log (%d of %d request lines; %d ended unanswered)" %
            (server_5xx, sum(d.request_lines.values()), server_0), server_5xx == 0)
    errs = sum(v[k] + i[k] for k in ("connect", "read", "write", "timeout"))
    r.check("no socket errors or timeouts (%d)" % errs, errs == 0)
    r.note("VmRSS (median within 1 s): %d kB after %.0f s, %d kB at the end, %d kB peak, %d kB after wrk stopped" %
           (baseline or 0, BASELINE_AT, end_kb, peak_kb, final_kb))
    if baseline:
        change = (end_kb - baseline) / baseline
        r.check("VmRSS at the end within %d %% of that after %.0f s (%d -> %d kB, %+.1f %%)" %
                (RSS_TOLERANCE * 100, BASELINE_AT, baseline, end_kb, change * 100),
                abs(change) <= RSS_TOLERANCE)
    st, _, _ = hlib.solve(d.port, catalogue.dumps(catalogue.base()).encode())
    r.check("the daemon answers after the soak", st == 200)
    rc = d.stop()
    r.check("SIGTERM: exit status %s" % rc, rc == 0)
    return r.finish()


if __name__ == "__main__":
    sys.exit(main())
