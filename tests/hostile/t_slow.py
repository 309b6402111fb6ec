#!/usr/bin/env python3
"""Clients that never finish their request: a body shorter than its
Content-Length, a chunked body never ended, a request line cut short, a
connection that sends nothing, headers trickled one byte a second (slowloris),
and 2,000 idle connections held open. Each is closed after --timeout with no
answer owed, while other clients are served (200, the same bytes, promptly);
after each the daemon answers the next normal request.

    BUILD=build python3 tests/hostile/t_slow.py      last line "N passed, N failed"

HOSTILE_IDLE (default 2000) idle connections.
"""

import os
import resource
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import catalogue  # noqa: E402
import hlib  # noqa: E402
from hlib import solve  # noqa: E402

TIMEOUT = 3
IDLE = int(os.environ.get("HOSTILE_IDLE", "2000"))
GOOD = catalogue.dumps(catalogue.base()).encode()


def served_meanwhile(port, ref, seconds, every=0.25):
    """Normal requests on new connections for `seconds`: (all 200 with the
    reference bytes, count, worst latency)."""
    n, worst, good = 0, 0.0, True
    end = time.time() + seconds
    while time.time() < end:
        t0 = time.time()
        st, _, body = solve(port, GOOD, timeout=10)
        worst = max(worst, time.time() - t0)
        n += 1
        good &= st == 200 and body == ref
        time.sleep(every)
    return good, n, worst


def main():
    r = hlib.Runner("t_slow")
    hlib.raise_own_nofile()
    slack = 3.0 * hlib.SLOW

    r.section("incomplete requests, --timeout %d" % TIMEOUT)
    d = hlib.Daemon("slow", ["--timeout", str(TIMEOUT)]).start()
    st, _, ref = solve(d.port, GOOD)
    r.check("the base request is solved (200)", st == 200)

    def incomplete(name, data):
        s = hlib.connect(d.port)
        if data:
            s.sendall(data)
        t0 = time.time()
        ok, n, worst = served_meanwhile(d.port, ref, 1.0)
        r.check("%s: others served meanwhile (%d requests, worst %.3f s)" % (name, n, worst), ok and worst < 1.0)
        waited = time.time() - t0
        took, got = hlib.wait_closed(s, TIMEOUT + slack - waited)
        took = None if took is None else waited + took      # since the request was sent
        s.close()
        r.check("%s: closed after %s s (timeout %d), no answer (%d bytes)" %
                (name, "%.1f" % took if took else "never", TIMEOUT, len(got)),
                took is not None and took >= TIMEOUT - 0.5 and not got, got[:200])
        st2, _, body = solve(d.port, GOOD)
        r.check("%s: then a normal request is answered" % name, st2 == 200 and body == ref)

    head = hlib.build_request("POST", "/v1/solve", b"x" * 1000)
    incomplete("Content-Length 1000, 100 bytes sent", head + GOOD[:100])
    incomplete("Content-Length 1000, no body sent", head)
    chunked = hlib.build_request("POST", "/v1/solve", None, headers={"Content-Type": "application/json",
                                                                     "Transfer-Encoding": "chunked"})
    incomplete("chunked body never ended", chunked + b"10\r\n" + GOOD[:16] + b"\r\n")
    incomplete("request line cut short", b"POST /v1/so")
    incomplete("headers without their blank line", b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
    incomplete("a connection that sends nothing", b"")

    r.section("slowloris: 8 connections trickle headers, one byte a second")
    slow_head = (b"POST /v1/solve HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                 b"User-Agent: slowloris-test\r\nX-Pad: " + b"a" * 200 + b"\r\n\r\n")
    socks = [hlib.connect(d.port) for _ in range(8)]
    closed_at = [None] * len(socks)
    stop = threading.Event()
    duration = 4 * TIMEOUT

    def trickle(i, s):
        t0 = time.time()
        for k in range(len(slow_head)):
            if stop.is_set() or time.time() - t0 > duration:
                return
            try:
                s.send(slow_head[k:k + 1])
            except OSError:
                closed_at[i] = time.time() - t0
                return
            s.settimeout(1.0)
            try:
                if s.recv(4096) == b"":
                    closed_at[i] = time.time() - t0
                    return
            except socket.timeout:
                pass
            except OSError:
                closed_at[i] = time.time() - t0
                return

    threads = [threading.Thread(target=trickle, args=(i, s)) for i, s in enumerate(socks)]
    for t in threads:
        t.start()
    ok, n, worst = served_meanwhile(d.port, ref, duration - 1)
    stop.set()
    for t in threads:
        t.join()
    for s in socks:
        s.close()
    r.check("others served during the slowloris (%d requests, worst %.3f s)" % (n, worst), ok and worst < 1.0)
    shut = [c for c in closed_at if c is not None]
    # Headers must be in within --timeout (fixed in fd3fa48: before it,
    # --timeout was only MHD's inactivity timeout and a byte a second kept a
    # connection forever).
    r.check("slowloris connections closed after the timeout (%d of %d closed within %d s; at %s)" %
            (len(shut), len(socks), duration, ", ".join("%.1f" % c for c in shut) or "-"),
            len(shut) == len(socks) and max(shut) <= TIMEOUT + slack,
            "still open %d s after they began, at one header byte a second" % duration)
    st, _, body = solve(d.port, GOOD)
    r.check("after the slowloris, a normal request is answered", st == 200 and body == ref)
    rc = d.stop()
    r.check("SIGTERM: exit status %s" % rc, rc == 0)

    # More trickling clients than --max-connections: once the timeout has
    # passed they should be gone and the slots free for others.
    cap = 32
    r.section("slowloris past --max-connections %d: %d connections trickle headers" % (cap, cap + 16))
    d = hlib.Daemon("slowloris-cap", ["--timeout", str(TIMEOUT), "--max-connections", str(cap)]).start()
    st, _, ref = solve(d.port, GOOD)
    socks = [hlib.connect(d.port) for _ in range(cap + 16)]
    stop.clear()
    closed_at = [None] * len(socks)
    threads = [threading.Thread(target=trickle, args=(i, s)) for i, s in enumerate(socks)]
    for t in threads:
        t.start()
    seen = []
    t0 = time.time()
    while time.time() - t0 < duration:
        st, _, body = solve(d.port, GOOD, timeout=5)
        seen.append((time.time() - t0, st))
        time.sleep(0.5)
    stop.set()
    for t in threads:
        t.join()
    for s in socks:
        s.close()
    late = [st for t, st in seen if t > TIMEOUT + slack]
    r.note("slowloris with %d trickling connections and --max-connections %d: normal clients got %s "
           "(after %.0f s: %s)" % (cap + 16, cap, {k: [x[1] for x in seen].count(k) for k in set(x[1] for x in seen)},
                                   TIMEOUT + slack, {k: late.count(k) for k in set(late)}))
    r.check("once the timeout has passed, normal clients are served again (%d of %d late requests 200)" %
            (late.count(200), len(late)), late and all(x == 200 for x in late),
            "the trickling clients keep every --max-connections slot; the others get 503 overloaded")
    st, _, body = solve(d.port, GOOD)
    r.check("after they stop, a normal request is answered", st == 200 and body == ref)
    rc = d.stop()
    r.check("SIGTERM: exit status %s" % rc, rc == 0)

    r.section("%d idle connections held open, --max-connections 4096, --timeout 10" % IDLE)
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    want_hard = hard
    if hard < IDLE + 512:
        want_hard = IDLE + 4096
    # The daemon is started with a low soft limit and must raise it itself.
    nofile = (min(1024, want_hard), want_hard)
    d = hlib.Daemon("idle", ["--timeout", "10", "--max-connections", "4096"], nofile=nofile)
    try:
        d.start()
    except (RuntimeError, ValueError, OSError) as e:       # hard limit not raisable (not root)
        d = hlib.Daemon("idle", ["--timeout", "10", "--max-connections", "4096"],
                        nofile=(min(1024, hard), hard)).start()
        r.note("could not raise the hard limit to %d (%s)" % (want_hard, e))
    ev = d.event("nofile") or {}
    listening = d.event("listening") or {}
    r.note("RLIMIT_NOFILE given to the daemon soft %s hard %s; it raised its soft limit from %s to %s "
           "(hard %s); max_connections %s" % (nofile[0], nofile[1], ev.get("soft_was"), ev.get("soft"),
                                               ev.get("hard"), listening.get("max_connections")))
    r.check("the daemon raised its soft RLIMIT_NOFILE to the hard limit (%s -> %s)" %
            (ev.get("soft_was"), ev.get("soft")), ev.get("soft") == ev.get("hard") and ev.get("soft", 0) > IDLE)
    st, _, ref = solve(d.port, GOOD)
    held = []
    t0 = time.time()
    try:
        for _ in range(IDLE):
            held.append(hlib.connect(d.port, timeout=5))
    except OSError as e:
        r.fail("opening %d connections" % IDLE, "%d opened, then %s" % (len(held), e))
    opened_in = time.time() - t0
    time.sleep(0.3 * hlib.SLOW)
    open_now = d.metric("gaussrx_open_connections")
    r.check("%d idle connections open in %.1f s (the daemon counts %s)" % (len(held), opened_in, open_now),
            len(held) == IDLE and open_now is not None and open_now >= IDLE)
    ok, n, worst = served_meanwhile(d.port, ref, 3.0, every=0.05)
    r.check("others served while they are held (%d requests, all 200 and the same bytes; worst %.3f s)" %
            (n, worst), ok and worst < 1.0)
    r.note("%d idle connections: %d requests served meanwhile, worst latency %.3f s" % (IDLE, n, worst))
    shed = d.metric("gaussrx_connections_shed_total")
    r.check("none of them was shed with 503 (shed %s)" % shed, shed == 0)
    # All of them time out, with no answer.
    deadline = time.time() + 10 + 6 * hlib.SLOW
    answered = closed = 0
    for s in held:
        took, got = hlib.wait_closed(s, max(0.1, deadline - time.time()))
        closed += took is not None
        answered += bool(got)
        s.close()
    r.check("all idle connections closed by the timeout (%d of %d), none answered (%d)" %
            (closed, IDLE, answered), closed == IDLE and answered == 0)
    time.sleep(0.2)
    r.check("open connections back to about 0 (%s)" % d.metric("gaussrx_open_connections"),
            (d.metric("gaussrx_open_connections") or 0) <= 2)
    st, _, body = solve(d.port, GOOD)
    r.check("then a normal request is answered", st == 200 and body == ref)
    rc = d.stop()
    r.check("SIGTERM: exit status %s" % rc, rc == 0)

    # The default --max-connections (1024) with the same 2,000 idle clients:
    # a figure for the report, not a check (the limit is the operator's).
    d = hlib.Daemon("idle-default", ["--timeout", "10"], nofile=nofile).start()
    held = []
    t0 = time.time()
    try:
        for _ in range(IDLE):
            held.append(hlib.connect(d.port, timeout=1.0))
    except OSError:
        pass
    opened_in = time.time() - t0
    time.sleep(1.0 * hlib.SLOW)
    shed = d.metric("gaussrx_connections_shed_total")
    still = d.metric("gaussrx_open_connections")
    dropped = 0
    for s in held:
        took, _ = hlib.wait_closed(s, 0.001)
        dropped += took is not None
    t0 = time.time()
    st, hdr, body = solve(d.port, GOOD, timeout=30)
    r.note("default --max-connections (%s), %d idle connections: %d connected in %.1f s; the daemon keeps %s "
           "open, has closed %d at once, counts %s shed; a normal client then got %s %s after %.2f s" %
           ((d.event("listening") or {}).get("max_connections"), IDLE, len(held), opened_in, still, dropped, shed,
            st, hlib.error_code(body)[0] or "", time.time() - t0))
    for s in held:
        s.close()
    rc = d.stop()
    r.check("default limits: SIGTERM, exit status %s" % rc, rc == 0)

    return r.finish()


if __name__ == "__main__":
    sys.exit(main())
