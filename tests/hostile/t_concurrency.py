#!/usr/bin/env python3
"""Responses under concurrency are byte-identical to the same requests sent
one at a time: every fixture and example, the small cases of the bad-input
catalogue, batches of them and the GET endpoints are first sent one by one,
then all at once from many threads over keep-alive connections, shuffled,
several times over; status, Content-Type and body must match byte for byte.

    BUILD=build python3 tests/hostile/t_concurrency.py    last line "N passed, N failed"

HOSTILE_THREADS (default 32), HOSTILE_ROUNDS (default 3).
"""

import json
import os
import random
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import catalogue  # noqa: E402
import hlib  # noqa: E402

THREADS = int(os.environ.get("HOSTILE_THREADS", "32"))
ROUNDS = int(os.environ.get("HOSTILE_ROUNDS", "3"))


def requests_to_send():
    reqs = []
    docs = []
    for p in hlib.example_paths() + hlib.fixture_paths():
        body = hlib.read(p)
        reqs.append(("POST", "/v1/solve", body, "application/json", os.path.basename(p)))
        docs.append(json.loads(body))
    for c in catalogue.cases():
        if not c.big and c.daemon == "default" and len(c.body) < 100000:
            reqs.append(("POST", "/v1/solve", c.body, c.content_type, c.name))
    reqs.append(("POST", "/v1/solve/batch", json.dumps({"cases": docs}).encode(), "application/json",
                 "batch of all fixtures and examples"))
    reqs.append(("POST", "/v1/solve/batch", json.dumps({"cases": [catalogue.base(), {"carrier": 1}] * 20}).encode(),
                 "application/json", "batch of 40, half invalid"))
    for path in ("/healthz", "/v1/schema/request", "/v1/schema/response", "/openapi.json", "/nope"):
        reqs.append(("GET", path, None, None, "GET " + path))
    return reqs


def send(sock, port, req):
    method, path, body, ctype, _ = req
    deadline = time.time() + 120 * hlib.SLOW
    sock.sendall(hlib.build_request(method, path, body, content_type=ctype) + (body or b""))
    r = hlib.read_response(sock, deadline)
    if r is None:
        return None
    return r.status, r.header("content-type"), r.body, r.header("connection")


def main():
    r = hlib.Runner("t_concurrency")
    if not hlib.fixture_paths():
        r.fail("fixtures", "none in %s" % hlib.FIXTURES)
        return r.finish()
    d = hlib.Daemon("concurrency", ["--threads", "2", "--solver-threads", "2"]).start()
    reqs = requests_to_send()

    r.section("%d requests one at a time" % len(reqs))
    ref = []
    for req in reqs:
        s = hlib.connect(d.port)
        ref.append(send(s, d.port, req))
        s.close()
    if not r.check("every request answered one at a time", all(x is not None for x in ref),
                   d.log_text()[-1500:]):
        d.stop()
        return r.finish()
    r.note("reference: %d requests, statuses %s" % (
        len(ref), sorted({x[0] for x in ref if x})))
    again = []
    for req in reqs:
        s = hlib.connect(d.port)
        again.append(send(s, d.port, req))
        s.close()
    r.check("the same again, one at a time: identical", again == ref)

    r.section("%d threads x %d rounds, shuffled, keep-alive" % (THREADS, ROUNDS))
    mismatches = []
    lost = []
    counts = [0]
    lock = threading.Lock()
    start = threading.Barrier(THREADS)

    def worker(seed):
        rnd = random.Random(seed)
        order = [i for _ in range(ROUNDS) for i in range(len(reqs))]
        rnd.shuffle(order)
        s = None
        start.wait()
        for i in order:
            try:
                if s is None:
                    s = hlib.connect(d.port)
                got = send(s, d.port, reqs[i])
            except OSError:
                got = None
            if got is None:
                with lock:
                    lost.append(reqs[i][4])
                if s is not None:
                    s.close()
                s = None
                if not d.alive():
                    break
                continue
            with lock:
                counts[0] += 1
                if got[:3] != ref[i][:3]:
                    mismatches.append((reqs[i][4], got[0], ref[i][0], len(got[2]), len(ref[i][2])))
            if got[3] == "close":
                s.close()
                s = None
        if s is not None:
            s.close()

    t0 = time.time()
    threads = [threading.Thread(target=worker, args=(k,)) for k in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    took = time.time() - t0
    r.note("%d concurrent responses in %.1f s: %d differ from the one-at-a-time bytes, %d lost" %
           (counts[0], took, len(mismatches), len(lost)))
    r.check("every concurrent request answered (%d lost)" % len(lost), not lost, lost[:5])
    r.check("every concurrent response byte-identical to its reference (%d differ)" % len(mismatches),
            not mismatches, mismatches[:5])
    rc = d.stop()
    r.check("SIGTERM: exit status %s" % rc, rc == 0, d.log_text()[-1500:])
    return r.finish()


if __name__ == "__main__":
    sys.exit(main())
