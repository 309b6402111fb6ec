#!/usr/bin/env python3
"""Hostile and broken request bodies: every case of catalogue.py gets its 4xx
JSON error (status, code, pointer, Content-Type), and after each one the daemon
answers a normal request with the very bytes it gave before. Then the HTTP
level: chunked uploads over the size limit, a refused Expect: 100-continue,
unknown methods and paths, and a few malformed requests MHD answers itself.

    BUILD=build python3 tests/hostile/t_input.py      last line "N passed, N failed"
"""

import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import catalogue  # noqa: E402
import hlib  # noqa: E402
from hlib import solve, request  # noqa: E402

QUICK = os.environ.get("HOSTILE_QUICK") == "1"    # skip the 10 MB and 100,000-deep bodies


def main():
    r = hlib.Runner("t_input")
    r.section("hostile bodies (catalogue.py)")
    d = hlib.Daemon("input", ["--timeout", "5"]).start()
    lim = hlib.Daemon("limits", ["--max-body", "1m", "--max-loads", "4", "--timeout", "5"]).start()
    ports = {"default": d.port, "limits": lim.port}
    good = catalogue.dumps(catalogue.base()).encode()
    ref = {}
    for name, port in ports.items():
        st, _, body = solve(port, good)
        r.check("%s daemon: the base request is solved (200)" % name, st == 200, body[:300])
        ref[port] = body

    def normal_ok(port):
        st, _, body = solve(port, good)
        return st == 200 and body == ref[port], st

    table = []
    for case in catalogue.cases() + catalogue.batch_cases():
        if QUICK and case.big:
            continue
        port = ports[case.daemon]
        path = "/v1/solve/batch" if case.name.startswith("batch/") else "/v1/solve"
        t0 = time.time()
        st, hdr, body = solve(port, case.body, path=path, content_type=case.content_type)
        took = time.time() - t0
        code, ptr = hlib.error_code(body)
        problems = []
        if case.status is not None and st != case.status:
            problems.append("status %s, want %s" % (st, case.status))
        if case.code is not None and code != case.code:
            problems.append("code %s, want %s" % (code, case.code))
        if case.pointer is not None and (ptr is None or not (ptr == case.pointer or
                                                             ptr.startswith(case.pointer + "/"))):
            problems.append("pointer %r, want %r" % (ptr, case.pointer))
        if st is not None and st >= 400 and hdr.get("content-type") != "application/json":
            problems.append("Content-Type %r" % hdr.get("content-type"))
        if st is not None and st >= 500:
            problems.append("a 5xx")
        if case.name == "batch/mixed" and st == 200:
            items = json.loads(body)["results"]
            got = [(it.get("index"), it.get("status")) for it in items]
            if got != [(0, "ok"), (1, "error"), (2, "error"), (3, "ok")]:
                problems.append("items %r" % got)
        nok, nst = normal_ok(port)
        if not nok:
            problems.append("the next normal request got %s (or other bytes)" % nst)
        label = "%-44s -> %s %s%s" % (case.name, st, code or "", " %s" % ptr[:60] if ptr else "")
        r.check(label, not problems, "; ".join(problems) + "\n" + body[:300].decode("utf-8", "replace"))
        table.append((case.name, st, code, round(took, 3)))

    r.section("HTTP level")
    # A chunked body over --max-body (1 MiB): read on and dropped, then 413.
    st, hdr, body = chunked(lim.port, 1536 * 1024)
    code, _ = hlib.error_code(body)
    r.check("chunked upload of 1.5 MiB over --max-body 1m -> %s %s" % (st, code),
            st == 413 and code == "too_large" and hdr.get("connection") == "close", body[:200])
    r.check("... then a normal request is answered", normal_ok(lim.port)[0])
    rss0 = lim.rss_kb()
    st, hdr, body = chunked(lim.port, 40 << 20)
    code, _ = hlib.error_code(body)
    r.note("chunked upload of 40 MiB over --max-body 1m: status %s %s (the daemon reads and drops up to "
           "2 x max-body + 1 MiB, then closes: no answer owed past that)" % (st, code))
    r.check("chunked 40 MiB -> 413 or cut off without an answer (no 2xx, no 5xx)",
            st is None or (st == 413 and code == "too_large"), (st, body[:200]))
    r.check("... the daemon did not keep it (RSS %d -> %d kB)" % (rss0, lim.rss_kb()),
            lim.rss_kb() < rss0 + 8 * 1024)
    r.check("... then a normal request is answered", normal_ok(lim.port)[0])

    big = b"x" * (3 << 20)
    s = hlib.connect(lim.port)
    s.sendall(hlib.build_request("POST", "/v1/solve", big, headers={"Expect": "100-continue"}))
    resp = hlib.read_response(s, time.time() + 10)
    s.close()
    code, _ = hlib.error_code(resp.body if resp else b"")
    r.check("Content-Length 3 MiB with Expect: 100-continue -> %s %s, before any body" %
            (resp and resp.status, code), resp is not None and resp.status == 413 and code == "too_large")

    for method, path, want, wcode in (("BREW", "/v1/solve", 405, "method_not_allowed"),
                                      ("GET", "/v1/solve", 405, "method_not_allowed"),
                                      ("DELETE", "/healthz", 405, "method_not_allowed"),
                                      ("GET", "/v1/solve/../healthz", 404, "not_found"),
                                      ("GET", "/" + "a" * 4000, 404, "not_found"),
                                      ("GET", "/v1/%00", 404, "not_found"),
                                      ("POST", "/nope", 404, "not_found")):
        st, hdr, body = request(d.port, method, path, body=good if method == "POST" else None)
        code, _ = hlib.error_code(body)
        r.check("%s %s -> %s %s" % (method, path[:40], st, code), st == want and code == wcode, body[:200])
    r.check("... then a normal request is answered", normal_ok(d.port)[0])

    # Malformed HTTP is answered by MHD itself (an HTML 4xx, not our JSON):
    # only the status class and the daemon's health are checked.
    for name, raw in (("garbage request line", b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n"),
                      ("no HTTP version", b"GET /healthz\r\n\r\n"),
                      ("negative Content-Length", b"POST /v1/solve HTTP/1.1\r\nHost: x\r\n"
                                                  b"Content-Type: application/json\r\nContent-Length: -5\r\n\r\n"),
                      ("Content-Length not a number", b"POST /v1/solve HTTP/1.1\r\nHost: x\r\n"
                                                      b"Content-Type: application/json\r\nContent-Length: 1x\r\n\r\n"),
                      ("Content-Length 2^64", b"POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: "
                                              b"application/json\r\nContent-Length: 18446744073709551616\r\n\r\n"),
                      ("a 100 kB header", b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 100000 +
                       b"\r\n\r\n"),
                      ("bad chunk size", b"POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: application/json"
                                         b"\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n")):
        s = hlib.connect(d.port)
        hlib.send_all_watching(s, raw, time.time() + 10)
        resp = hlib.read_response(s, time.time() + 10 * hlib.SLOW)
        s.close()
        st = resp.status if resp else None
        r.check("%s -> %s (a 4xx or a close; no 2xx/5xx)" % (name, st), st is None or 400 <= st < 500)
    r.check("... then a normal request is answered", normal_ok(d.port)[0])

    for name, daemon in (("input", d), ("limits", lim)):
        rc = daemon.stop()
        r.check("%s daemon: SIGTERM, exit status %s" % (name, rc), rc == 0, daemon.log_text()[-2000:])
    return r.finish()


def chunked(port, total, chunk=64 * 1024):
    """POST a chunked body of `total` bytes (stopping if the server answers or
    closes early); the response, or (None, {}, b"") if none came."""
    s = hlib.connect(port)
    deadline = time.time() + 60 * hlib.SLOW
    head = hlib.build_request("POST", "/v1/solve", None, headers={"Content-Type": "application/json",
                                                                  "Transfer-Encoding": "chunked"})
    s.sendall(head)
    piece = b"%x\r\n" % chunk + b"x" * chunk + b"\r\n"
    sent = 0
    while sent < total:
        if not hlib.send_all_watching(s, piece, deadline):
            break
        sent += chunk
    else:
        hlib.send_all_watching(s, b"0\r\n\r\n", deadline)
    resp = hlib.read_response(s, deadline)
    s.close()
    if resp is None:
        return None, {}, b""
    return resp.status, resp.headers, resp.body


if __name__ == "__main__":
    sys.exit(main())
