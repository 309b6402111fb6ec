#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz harnesses:

    OUT/solve/   request documents: examples/*.json, the shared fixtures, the
                 small cases of tests/hostile/catalogue.py, and batches of them
    OUT/routes/  the same as requests in fuzz_routes.c's text form, plus the
                 daemon's other routes, methods, content types and lengths

    python3 tests/fuzz/seeds.py --out tests/fuzz/corpus --examples examples \
        --fixtures ../shared/fixtures            (make fuzz-seeds)

File names are derived from the inputs, so that rerunning it changes only
what changed. Bodies past --max-len (65536) are left out.
"""

import argparse
import hashlib
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "hostile"))

import catalogue  # noqa: E402


def slug(name):
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("_")[:80]


def route(method, path, body=None, content_type="application/json", extra=()):
    lines = ["%s %s" % (method, path)]
    if content_type is not None and body is not None:
        lines.append("Content-Type: %s" % content_type)
    if body is not None:
        lines.append("Content-Length: %d" % len(body))
    lines.extend(extra)
    return ("\n".join(lines) + "\n\n").encode("latin-1") + (body or b"")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--examples", default="examples")
    ap.add_argument("--fixtures", default=None)
    ap.add_argument("--max-len", type=int, default=65536)
    a = ap.parse_args()

    docs = []          # (name, bytes)
    for d, prefix in ((a.examples, "ex"), (a.fixtures, "fx")):
        if d and os.path.isdir(d):
            for f in sorted(os.listdir(d)):
                if f.endswith(".json") and not f.endswith(".expected.json"):
                    with open(os.path.join(d, f), "rb") as fh:
                        raw = fh.read()
                    docs.append(("%s-%s" % (prefix, f.replace(".request.json", "").replace(".json", "")), raw))
    valid = [json.loads(raw) for _, raw in docs]
    compact = [("%s-compact" % n, json.dumps(v, separators=(",", ":")).encode()) for (n, _), v in zip(docs, valid)]
    bad = [("bad-" + slug(c.name), c.body) for c in catalogue.cases() if not c.big and c.content_type ==
           "application/json"]
    batches = [("batch-" + slug(c.name), c.body) for c in catalogue.batch_cases()]
    if valid:
        batches.append(("batch-all-valid", json.dumps({"cases": valid}).encode()))
        bad_docs = []
        for c in catalogue.cases():
            if c.big or c.status not in (413, 422):
                continue
            try:
                bad_docs.append(json.loads(c.body))
            except (ValueError, RecursionError):
                pass
        batches.append(("batch-valid-and-invalid", json.dumps({"cases": valid[:3] + bad_docs[:12]}).encode()))
    # A friction case, then bigger systems, then releases of growing size, on
    # one scratch: what the daemon's per-thread solution goes through.
    base = catalogue.base()
    four = json.loads(json.dumps(base))
    for i in range(2):
        ld = json.loads(json.dumps(base["loads"][0]))
        ld["name"] = "more-%d" % i
        four["loads"].append(ld)
    rel2 = json.loads(json.dumps(base))
    rel2["options"] = {"release": ["ball"]}
    rel4 = json.loads(json.dumps(four))
    rel4["options"] = {"release": "all"}
    fric = json.loads(json.dumps(base))
    fric["loads"][1]["joint"]["friction"] = {"coefficient": 0.3, "radius": 0.05}
    batches.append(("batch-sizes-and-releases", json.dumps({"cases": [fric, four, base, rel2, rel4]}).encode()))

    solve_seeds = docs + compact + bad + batches
    route_seeds = [("post-" + n, route("POST", "/v1/solve", b)) for n, b in docs + bad[:60]]
    route_seeds += [("batch-" + n, route("POST", "/v1/solve/batch", b)) for n, b in batches]
    small = compact[0][1] if compact else b"{}"
    route_seeds += [
        ("get-healthz", route("GET", "/healthz")),
        ("head-healthz", route("HEAD", "/healthz")),
        ("get-metrics", route("GET", "/metrics")),
        ("get-schema-request", route("GET", "/v1/schema/request")),
        ("get-schema-response", route("GET", "/v1/schema/response")),
        ("get-openapi", route("GET", "/openapi.json?x=1")),
        ("get-solve", route("GET", "/v1/solve")),
        ("put-batch", route("PUT", "/v1/solve/batch", small)),
        ("post-healthz", route("POST", "/healthz", small)),
        ("delete-metrics", route("DELETE", "/metrics")),
        ("get-unknown", route("GET", "/nope")),
        ("get-trailing-slash", route("GET", "/v1/solve/")),
        ("post-text-plain", route("POST", "/v1/solve", small, content_type="text/plain")),
        ("post-no-type", route("POST", "/v1/solve", small, content_type=None)),
        ("post-json-charset", route("POST", "/v1/solve", small, content_type="Application/JSON; charset=utf-8")),
        ("post-jsonx", route("POST", "/v1/solve", small, content_type="application/jsonx")),
        ("post-declared-huge", route("POST", "/v1/solve", small, extra=["Content-Length: 99999999999"])),
        ("post-too-large-flag", route("POST", "/v1/solve", small, extra=["X-Too-Large: 1"])),
        ("post-chunked", route("POST", "/v1/solve/batch", b'{"cases":[]}', extra=["Content-Length: -1"])),
        ("post-empty", route("POST", "/v1/solve", b"")),
        ("method-empty", b" /v1/solve\n\n"),
        ("no-path", b"GET\n\n"),
    ]

    for sub, seeds in (("solve", solve_seeds), ("routes", route_seeds)):
        d = os.path.join(a.out, sub)
        os.makedirs(d, exist_ok=True)
        names = set()
        for name, body in seeds:
            if len(body) > a.max_len:
                continue
            fname = "%s-%s" % (slug(name), hashlib.sha1(body).hexdigest()[:8])
            names.add(fname)
            with open(os.path.join(d, fname), "wb") as fh:
                fh.write(body)
        for old in os.listdir(d):
            if old not in names:
                os.remove(os.path.join(d, old))
        print("%s: %d seeds" % (d, len(names)))


if __name__ == "__main__":
    main()
