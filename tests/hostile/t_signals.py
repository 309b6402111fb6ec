#!/usr/bin/env python3
"""Faults: SIGTERM during load (the requests in flight complete, new
connections are refused, exit status 0) and SIGKILL then a restart on the
same port (SO_REUSEADDR: it starts cleanly and serves).

    BUILD=build python3 tests/hostile/t_signals.py     last line "N passed, N failed"

"""

import errno
import json
import os
import signal
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import catalogue  # noqa: E402
import hlib  # noqa: E402
from hlib import solve  # noqa: E402

GOOD = catalogue.dumps(catalogue.base()).encode()
LOAD_THREADS = 8


def probe_connect(port):
    """'refused', 'answered STATUS', or 'accepted, then closed unanswered'."""
    try:
        s = socket.create_connection(("127.0.0.1", port), timeout=5)
    except ConnectionRefusedError:
        return "refused"
    except OSError as e:
        return "connect error %s" % errno.errorcode.get(e.errno, e.errno)
    try:
        s.sendall(hlib.build_request("GET", "/healthz", close=True))
        resp = hlib.read_response(s, time.time() + 30 * hlib.SLOW)
    except OSError:
        resp = None
    finally:
        s.close()
    return "answered %d" % resp.status if resp else "accepted, then closed unanswered"


def sigterm_during_load(r):
    r.section("SIGTERM during load")
    fixtures = [json.loads(hlib.read(p)) for p in hlib.fixture_paths()] or [catalogue.base()]
    batch = json.dumps({"cases": fixtures * 150}).encode()
    d = hlib.Daemon("sigterm", ["--shutdown-timeout", "30", "--timeout", "30"]).start()
    st, _, ref_single = solve(d.port, GOOD)
    t0 = time.time()
    st_b, _, ref_batch = solve(d.port, batch, path="/v1/solve/batch", timeout=120)
    batch_time = time.time() - t0
    if not r.check("reference answers (batch of %d cases: %.2f s)" % (len(fixtures) * 150, batch_time),
                   st == 200 and st_b == 200, d.log_text()[-1500:]):
        d.stop()
        return

    signalled = threading.Event()
    signal_at = [None]
    stop = threading.Event()
    results = {"batch": [], "upload": None, "load": []}
    lock = threading.Lock()

    def big_batch():
        got = solve(d.port, batch, path="/v1/solve/batch", timeout=120)
        with lock:
            results["batch"].append((got[0], got[2] == ref_batch))

    def slow_upload():
        # Headers and half the body before the signal, the rest after it.
        try:
            s = hlib.connect(d.port, timeout=60)
            s.sendall(hlib.build_request("POST", "/v1/solve", GOOD) + GOOD[:len(GOOD) // 2])
        except OSError:
            results["upload"] = (None, False)
            return
        signalled.wait(30)
        time.sleep(0.3)
        try:
            s.sendall(GOOD[len(GOOD) // 2:])
            resp = hlib.read_response(s, time.time() + 60 * hlib.SLOW)
        except OSError:
            resp = None
        s.close()
        results["upload"] = (resp.status, resp.body == ref_single) if resp else (None, False)

    def load():
        # Results as (outcome, when the connection was made or refused).
        while not stop.is_set():
            t_conn = time.time()
            try:
                s = hlib.connect(d.port, timeout=5)
                t_conn = time.time()
            except ConnectionRefusedError:
                with lock:
                    results["load"].append(("refused", t_conn))
                time.sleep(0.02)
                continue
            except OSError:
                with lock:
                    results["load"].append(("connect error", t_conn))
                continue
            try:
                s.sendall(hlib.build_request("POST", "/v1/solve", GOOD, close=True) + GOOD)
                resp = hlib.read_response(s, time.time() + 30 * hlib.SLOW)
            except OSError:
                resp = None
            s.close()
            with lock:
                if resp is None:
                    results["load"].append(("unanswered", t_conn))
                elif resp.status == 200 and resp.body == ref_single:
                    results["load"].append(("ok", t_conn))
                else:
                    results["load"].append(("wrong %s" % resp.status, t_conn))

    threads = [threading.Thread(target=big_batch) for _ in range(2)]
    threads.append(threading.Thread(target=slow_upload))
    loaders = [threading.Thread(target=load) for _ in range(LOAD_THREADS)]
    for t in loaders:
        t.start()
    time.sleep(1.5)
    for t in threads:
        t.start()
    time.sleep(0.4 + 0.2 * batch_time)
    in_flight_before = d.metric("gaussrx_open_connections")
    t_sig = time.time()
    signal_at[0] = t_sig
    d.proc.send_signal(signal.SIGTERM)
    signalled.set()
    time.sleep(0.2)
    probe = probe_connect(d.port)
    for t in threads:
        t.join(120)
    stop.set()
    for t in loaders:
        t.join(60)
    try:
        rc = d.proc.wait(60 * hlib.SLOW)
    except Exception:       # noqa: BLE001
        rc = "hung"
    exit_after = time.time() - t_sig
    d.stop()

    r.note("SIGTERM with %s connections open: exit status %s after %.2f s; a new connection then: %s" %
           (in_flight_before, rc, exit_after, probe))
    r.check("the two batches in flight complete with 200 and the same bytes (%s)" % results["batch"],
            len(results["batch"]) == 2 and all(s == 200 and same for s, same in results["batch"]))
    r.check("the request whose body was half sent completes with 200 and the same bytes (%s)" %
            (results["upload"],), results["upload"] == (200, True))
    # A connection made well before the signal carried a request in flight
    # when it came. One made in the last second before it may still have been
    # in the listen backlog, not yet accepted by the daemon (its HTTP threads
    # parse the big batches meanwhile): reported, not judged.
    MARGIN = 1.0
    load_res = results["load"]
    before = [k for k, t in load_res if t < t_sig - MARGIN]
    around = [k for k, t in load_res if t_sig - MARGIN <= t < t_sig]
    # Within 0.2 s after it the daemon may not have woken to the signal yet.
    after = [k for k, t in load_res if t >= t_sig + 0.2]

    def tally(ks):
        return {k: ks.count(k) for k in sorted(set(ks))}

    r.note("load clients (new connection per request): %d s before the signal %s; in the last %.0f s before it "
           "%s; from 0.2 s after it %s" % (MARGIN, tally(before), MARGIN, tally(around), tally(after)))
    r.check("every load request made %.0f s or more before the signal answered 200 with the same bytes (%s)" %
            (MARGIN, tally(before)), before and all(k == "ok" for k in before))
    r.check("no wrong answers, before or after the signal",
            not any(k.startswith("wrong") for k in before + around + after), tally(before + around + after))
    # The quiesced listening socket is shut (fixed in fd3fa48: before it the
    # kernel went on completing handshakes into the backlog, reset at exit).
    r.check("after the signal, new connections are refused (probe: %s)" % probe, probe == "refused",
            "the kernel accepted the connection, and it was answered or closed unanswered")
    r.check("after the signal, no load client is accepted (%s)" % tally(after),
            all(k == "refused" for k in after), tally(after))
    r.check("exit status 0 (%s), within --shutdown-timeout (%.1f s)" % (rc, exit_after),
            rc == 0 and exit_after < 30 * hlib.SLOW)


def sigkill_restart(r):
    r.section("SIGKILL and restart on the same port")
    d = hlib.Daemon("kill-0", []).start()
    port = d.port
    for k in range(3):
        # Connections the server closes leave TIME_WAIT on its port; some left open.
        for _ in range(30):
            solve(port, GOOD)
        held = [hlib.connect(port) for _ in range(5)]
        for s in held[:2]:
            s.sendall(hlib.build_request("POST", "/v1/solve", GOOD) + GOOD[:10])
        rc = d.stop(signal.SIGKILL)
        r.check("round %d: SIGKILL, exit status %s" % (k + 1, rc), rc == -signal.SIGKILL)
        for s in held:
            s.close()
        t0 = time.time()
        d = hlib.Daemon("kill-%d" % (k + 1), [], port=port)
        try:
            d.start()
            started = d.port == port
        except RuntimeError as e:
            started = False
            r.fail("round %d: restart on port %d" % (k + 1, port), str(e)[-800:])
            return
        st, _, body = solve(port, GOOD)
        r.check("round %d: restarted on port %d in %.2f s and serves (%s)" % (k + 1, port, time.time() - t0, st),
                started and st == 200)
    rc = d.stop(signal.SIGINT)
    r.check("SIGINT: exit status %s" % rc, rc == 0)


def main():
    r = hlib.Runner("t_signals")
    sigterm_during_load(r)
    sigkill_restart(r)
    return r.finish()


if __name__ == "__main__":
    sys.exit(main())
