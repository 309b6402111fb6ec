"""Helpers for the hostile-input, load and fault tests of gaussrxd (python3
stdlib only): a daemon started on port 0 whose port is read from its log, a
raw-socket HTTP client that can misbehave, and a pass/fail counter whose last
line is "N passed, N failed".

Environment: BUILD (default build), GAUSSRXD (the binary; default
$BUILD/gaussrxd), GAUSSRXD_WRAP (a command to run it under, e.g. valgrind),
GAUSSRX_SHARED (default ../shared beside the repository), KEEP_OUT=1 (keep
the scratch directory with the daemons' logs).
"""

import atexit
import json
import os
import re
import resource
import select
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)


def _top():
    try:
        return subprocess.run(["git", "-C", ROOT, "rev-parse", "--show-toplevel"], capture_output=True,
                              text=True, check=True).stdout.strip() or ROOT
    except (OSError, subprocess.CalledProcessError):
        return ROOT


BUILD = os.environ.get("BUILD", "build")
GAUSSRXD = os.environ.get("GAUSSRXD") or os.path.join(BUILD if os.path.isabs(BUILD) else os.path.join(ROOT, BUILD),
                                                      "gaussrxd")
WRAP = shlex.split(os.environ.get("GAUSSRXD_WRAP", ""))
SHARED = os.environ.get("GAUSSRX_SHARED") or os.path.join(_top(), "..", "shared")
FIXTURES = os.path.join(SHARED, "fixtures")
EXAMPLES = os.path.join(ROOT, "examples")
# Under a wrapper (valgrind) everything is slower: timings get this much slack.
SLOW = 10.0 if WRAP else 1.0

OUT = tempfile.mkdtemp(prefix="gaussrx-hostile.")


def fixture_paths():
    if not os.path.isdir(FIXTURES):
        return []
    return sorted(os.path.join(FIXTURES, f) for f in os.listdir(FIXTURES) if f.endswith(".request.json"))


def example_paths():
    return sorted(os.path.join(EXAMPLES, f) for f in os.listdir(EXAMPLES) if f.endswith(".json"))


def read(path):
    with open(path, "rb") as f:
        return f.read()


def raise_own_nofile():
    """The test process itself needs many sockets."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft < hard:
        resource.setrlimit(resource.RLIMIT_NOFILE, (hard, hard))
    return resource.getrlimit(resource.RLIMIT_NOFILE)


# ---------------------------------------------------------------- results

class Runner:
    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failed = 0
        self.notes = []

    def ok(self, what):
        self.passed += 1
        print("  ok   %s" % what, flush=True)

    def fail(self, what, why=""):
        self.failed += 1
        print("  FAIL %s" % what, flush=True)
        if why:
            print("       %s" % str(why).replace("\n", "\n       "), flush=True)

    def check(self, what, cond, why=""):
        (self.ok if cond else self.fail)(what, *([] if cond else [why]))
        return bool(cond)

    def note(self, text):
        """A figure for the closing report (printed at once and again at the end)."""
        self.notes.append(text)
        print("  --   %s" % text, flush=True)

    def section(self, title):
        print("== %s" % title, flush=True)

    def finish(self):
        if self.notes:
            print("figures (%s):" % self.name)
            for n in self.notes:
                print("  %s" % n)
        keep = os.environ.get("KEEP_OUT") == "1" or self.failed
        if keep:
            print("logs kept in %s" % OUT)
        else:
            shutil.rmtree(OUT, ignore_errors=True)
        print("%d passed, %d failed" % (self.passed, self.failed), flush=True)
        return 1 if self.failed else 0


class Known:
    """Checks of a bug already reported: a failure is listed as XFAIL, not
    counted (unless HOSTILE_STRICT=1); a pass is a pass."""

    def __init__(self, r):
        self.r = r
        self.items = []

    def check(self, what, cond, why, bug):
        if cond or os.environ.get("HOSTILE_STRICT") == "1":
            return self.r.check(what, cond, why)
        self.items.append("%s: %s" % (what, bug))
        print("  XFAIL %s\n       %s\n       known bug: %s" % (what, why, bug), flush=True)
        return False

    def report(self):
        if self.items:
            print("known failures (not counted; HOSTILE_STRICT=1 counts them):")
            for k in self.items:
                print("  XFAIL %s" % k)


# ---------------------------------------------------------------- daemon

_DAEMONS = []


def _cleanup():
    for d in _DAEMONS:
        d.kill()


atexit.register(_cleanup)
signal.signal(signal.SIGTERM, lambda *a: sys.exit(143))


class Daemon:
    """gaussrxd --port 0 ARGS (or the port given), its log in OUT/NAME.log."""

    def __init__(self, name, args=(), port=0, nofile=None, wrap=True, env=None, drop_request_lines=False):
        self.name = name
        # drop_request_lines: the per-request log lines are counted by status
        # (self.request_lines) instead of written to the log file (a soak).
        self.drop_request_lines = drop_request_lines
        self.request_lines = {}
        self._reader = None
        self.log_path = os.path.join(OUT, "%s.log" % name)
        self.args = list(args)
        self.port = None
        self.nofile = nofile
        self.proc = None
        cmd = (WRAP if wrap else []) + [GAUSSRXD, "--port", str(port)] + self.args
        self.cmd = cmd
        self.env = dict(os.environ, **(env or {}))
        self.returncode = None

    def _preexec(self):
        if self.nofile:
            resource.setrlimit(resource.RLIMIT_NOFILE, self.nofile)

    def start(self, wait=60.0):
        self.log = open(self.log_path, "ab")
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE if self.drop_request_lines else self.log,
                                     env=self.env, preexec_fn=self._preexec if self.nofile else None)
        if self.drop_request_lines:
            self._reader = threading.Thread(target=self._filter, daemon=True)
            self._reader.start()
        _DAEMONS.append(self)
        deadline = time.time() + wait * (SLOW if WRAP else 1)
        while time.time() < deadline:
            ev = self.event("listening")
            if ev:
                self.port = ev["port"]
                return self
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        raise RuntimeError("gaussrxd %s did not start; log:\n%s" % (self.name, self.log_text()))

    def _filter(self):
        status = re.compile(rb'"status":(\d+)')
        for line in self.proc.stderr:
            if line.startswith(b'{"time"') and b'"method":' in line and b'"event":' not in line:
                m = status.search(line)
                k = int(m.group(1)) if m else -1
                self.request_lines[k] = self.request_lines.get(k, 0) + 1
            else:
                self.log.write(line)
                self.log.flush()

    def log_text(self):
        try:
            with open(self.log_path, "rb") as f:
                return f.read().decode("utf-8", "replace")
        except OSError:
            return ""

    def events(self):
        out = []
        for line in self.log_text().splitlines():
            line = line.strip()
            if line.startswith("{"):
                try:
                    out.append(json.loads(line))
                except ValueError:
                    pass
        return out

    def event(self, name):
        for e in self.events():
            if e.get("event") == name:
                return e
        return None

    @property
    def pid(self):
        return self.proc.pid

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def rss_kb(self):
        """VmRSS of the daemon (of the wrapper's process under a wrapper)."""
        with open("/proc/%d/status" % self.proc.pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
        return 0

    def stop(self, sig=signal.SIGTERM, timeout=60.0):
        """Signal and wait: the exit status (negative: killed by that signal)."""
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            self.returncode = self.proc.wait(timeout * SLOW)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.returncode = self.proc.wait()
            self.returncode = "hung (killed)"
        if self._reader is not None:
            self._reader.join(10)
        self.log.close()
        if self in _DAEMONS:
            _DAEMONS.remove(self)
        return self.returncode

    def kill(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def metric(self, series):
        st, _, body = request(self.port, "GET", "/metrics")
        if st != 200:
            return None
        for line in body.decode().splitlines():
            if line.startswith(series + " "):
                return float(line.split()[1])
        return 0.0


# ---------------------------------------------------------------- HTTP

class Response:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers
        self.body = body

    def json(self):
        return json.loads(self.body)

    def header(self, name):
        return self.headers.get(name.lower())


def build_request(method, path, body=None, content_type="application/json", headers=None, close=False,
                  length=None):
    lines = ["%s %s HTTP/1.1" % (method, path), "Host: 127.0.0.1"]
    if content_type is not None and body is not None:
        lines.append("Content-Type: %s" % content_type)
    if body is not None or length is not None:
        lines.append("Content-Length: %d" % (len(body) if length is None else length))
    for k, v in (headers or {}).items():
        lines.append("%s: %s" % (k, v))
    if close:
        lines.append("Connection: close")
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1")


def read_response(sock, deadline, head_only=False):
    """One response from sock (Content-Length or close-delimited); None when the
    connection ends (or the deadline passes) before a status line."""
    buf = b""
    while b"\r\n\r\n" not in buf:
        left = deadline - time.time()
        if left <= 0:
            return None
        sock.settimeout(left)
        try:
            d = sock.recv(65536)
        except (socket.timeout, ConnectionResetError, BrokenPipeError):
            return None
        if not d:
            return None
        buf += d
    head, rest = buf.split(b"\r\n\r\n", 1)
    lines = head.decode("latin-1").split("\r\n")
    m = re.match(r"HTTP/1\.[01] (\d{3})", lines[0])
    if not m:
        return Response(-1, {}, buf)
    headers = {}
    for line in lines[1:]:
        if ":" in line:
            k, v = line.split(":", 1)
            headers[k.strip().lower()] = v.strip()
    status = int(m.group(1))
    if head_only or status in (204, 304) or 100 <= status < 200:
        return Response(status, headers, b"")
    if "content-length" in headers:
        n = int(headers["content-length"])
        while len(rest) < n:
            left = deadline - time.time()
            if left <= 0:
                break
            sock.settimeout(left)
            try:
                d = sock.recv(max(65536, n - len(rest)))
            except (socket.timeout, ConnectionResetError):
                break
            if not d:
                break
            rest += d
        return Response(status, headers, rest[:n])
    while True:        # close-delimited (or chunked, which gaussrxd never sends)
        left = deadline - time.time()
        if left <= 0:
            break
        sock.settimeout(left)
        try:
            d = sock.recv(65536)
        except (socket.timeout, ConnectionResetError):
            break
        if not d:
            break
        rest += d
    return Response(status, headers, rest)


def connect(port, timeout=10.0):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def send_all_watching(sock, data, deadline):
    """Send data, but stop as soon as the server answers early (a 413 before
    the body is read): returns True if everything went out."""
    view = memoryview(data)
    sock.setblocking(False)
    try:
        while view:
            left = deadline - time.time()
            if left <= 0:
                return False
            # poll, not select: the descriptor may be past FD_SETSIZE
            p = select.poll()
            p.register(sock, select.POLLIN | select.POLLOUT)
            ev = dict(p.poll(left * 1000))
            mask = ev.get(sock.fileno(), 0)
            if mask & (select.POLLIN | select.POLLHUP | select.POLLERR):
                return False          # an early answer (or the close): read it
            if mask & select.POLLOUT:
                try:
                    n = sock.send(view[:1 << 20])
                except (BlockingIOError, InterruptedError):
                    continue
                except (BrokenPipeError, ConnectionResetError):
                    return False
                view = view[n:]
        return True
    finally:
        sock.setblocking(True)


def request(port, method, path, body=None, content_type="application/json", headers=None, timeout=60.0,
            sock=None, close=True):
    """One request on a new connection (or sock, kept open): (status, headers, body);
    status None when no answer came."""
    deadline = time.time() + timeout * SLOW
    own = sock is None
    try:
        if own:
            sock = connect(port, timeout * SLOW)
        data = build_request(method, path, body, content_type, headers, close=close and own)
        send_all_watching(sock, data + (body or b""), deadline)
        r = read_response(sock, deadline, head_only=(method == "HEAD"))
    except (ConnectionRefusedError, ConnectionResetError, BrokenPipeError, socket.timeout) as e:
        return None, {}, str(e).encode()
    finally:
        if own and sock is not None:
            sock.close()
    if r is None:
        return None, {}, b""
    return r.status, r.headers, r.body


def solve(port, body, path="/v1/solve", **kw):
    return request(port, "POST", path, body, **kw)


def wait_closed(sock, timeout):
    """Seconds until the peer closes sock, with the bytes it sent meanwhile;
    (None, bytes) if still open after timeout."""
    t0 = time.time()
    got = b""
    sock.setblocking(True)
    while True:
        left = t0 + timeout - time.time()
        if left <= 0:
            return None, got
        sock.settimeout(left)
        try:
            d = sock.recv(65536)
        except socket.timeout:
            return None, got
        except (ConnectionResetError, BrokenPipeError):
            return time.time() - t0, got
        if not d:
            return time.time() - t0, got
        got += d


def error_code(body):
    try:
        j = json.loads(body)
    except ValueError:
        return None, None
    e = j.get("error") if isinstance(j, dict) else None
    if not isinstance(e, dict):
        return None, None
    return e.get("code"), e.get("pointer")
