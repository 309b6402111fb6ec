#!/usr/bin/env python3
"""Helpers of tests/deploy/run.sh (make deploy-test); standard library only.

  dockerignore ROOT IGNOREFILE   delete from ROOT (a fresh clone) what the
                                 patterns exclude from the build context; fail
                                 unless build outputs are among them
  replay DOCKERFILE SRC          run the build stage's RUN lines in SRC with
                                 ARG PREFIX=--prefix (apt-get lines skipped
                                 unless --apt); --chroot ROOT: a stage as
                                 docker build would, inside ROOT
  copies DOCKERFILE PREFIX       every `COPY --from=build` source of the
                                 runtime stage exists under the replayed PREFIX
  libs DOCKERFILE BINARY         the runtime stage's apt-get install line names
                                 the package of every library BINARY links
  stage-env DOCKERFILE STAGE     the stage's ENV, one NAME=VALUE a line
  stage-get DOCKERFILE STAGE INS the stage's last INS (USER, ENTRYPOINT, ...)
  healthcheck DOCKERFILE         the runtime stage's HEALTHCHECK command (shell)
  render-nginx CONF OUT ...      the shipped nginx.conf with its "deploy-test:"
                                 lines rewritten for loopback
  consistency COMPOSE NGINX DOCKERFILE DAEMON
                                 the four agree on names, ports, body limit
  body-limit NGINXCONF           client_max_body_size in bytes
  pad IN OUT SIZE                IN padded with spaces to SIZE bytes
  batch OUT IN...                a batch request of the INs
  free-port                      a free loopback TCP port
  load ...                       solves through nginx, every answer checked
  accesslog ACCESSLOG ...        per replica, retried, recovery time: from
                                 nginx's access log
  metric URL SERIES              a series' value on /metrics (0 if absent)
"""
import argparse
import http.client
import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request

# ---------------------------------------------------------------- Dockerfile


def dockerfile_instructions(path):
    """(instruction, arguments, line number) for each instruction, with line
    continuations joined and comments dropped, as Docker reads them."""
    out = []
    pending, start = None, 0
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            stripped = line.strip()
            if pending is None:
                if not stripped or stripped.startswith("#"):
                    continue
                pending, start = "", n
            elif stripped.startswith("#"):     # comment inside a continuation
                continue
            if line.rstrip().endswith("\\"):
                pending += line.rstrip()[:-1]
                continue
            pending += line
            word, _, rest = pending.strip().partition(" ")
            out.append((word.upper(), rest.strip(), start))
            pending = None
    if pending is not None:
        raise SystemExit(f"{path}: continuation at the end of the file (line {start})")
    return out


def stages(path):
    """{stage name: [(instruction, arguments, line)]} plus the global ARGs
    (those before the first FROM), as {name: default}."""
    global_args, result, current = {}, {}, None
    for ins, rest, n in dockerfile_instructions(path):
        if ins == "FROM":
            m = re.match(r"(\S+)(?:\s+AS\s+(\S+))?\s*$", re.sub(r"--\S+\s+", "", rest), re.I)
            if not m:
                raise SystemExit(f"{path}:{n}: cannot read FROM {rest}")
            current = (m.group(2) or f"stage{len(result)}").lower()
            result[current] = [("FROM", m.group(1), n)]
        elif current is None:
            if ins == "ARG":
                k, _, v = rest.partition("=")
                global_args[k.strip()] = v.strip()
        else:
            result[current].append((ins, rest, n))
    return global_args, result


def stage(path, name):
    global_args, all_stages = stages(path)
    if name not in all_stages:
        raise SystemExit(f"{path}: no stage named {name} (stages: {', '.join(all_stages)})")
    return global_args, all_stages[name]


def unquote(v):
    v = v.strip()
    if len(v) >= 2 and v[0] == v[-1] and v[0] in "\"'":
        return v[1:-1]
    return v


def stage_args(global_args, instructions, overrides):
    """The ARG values visible in a stage: its own defaults, else the global
    ones it imports, overridden like `docker build --build-arg`."""
    env = {}
    for ins, rest, _ in instructions:
        if ins == "ARG":
            k, eq, v = rest.partition("=")
            k = k.strip()
            env[k] = unquote(v) if eq else unquote(global_args.get(k, ""))
    for k, v in overrides.items():
        if k in env:
            env[k] = v
    return env


def parse_env(rest):
    """ENV k=v k2="v 2" (or the old ENV k v) as a dict."""
    if "=" not in rest.split(None, 1)[0]:
        k, _, v = rest.partition(" ")
        return {k: v.strip()}
    return dict(tok.split("=", 1) for tok in shlex.split(rest))


def expand(s, env):
    """Dockerfile variable substitution: $VAR, ${VAR}, ${VAR:-default}."""
    def sub(m):
        name = m.group(1) or m.group(3)
        if m.group(2) is not None:
            return env.get(name) or m.group(2)
        return env.get(name, "")
    return re.sub(r"\$\{(\w+)(?::-([^}]*))?\}|\$(\w+)", sub, s)


def run_command(rest):
    """A RUN's command as argv: exec form as is, shell form under sh -c."""
    rest = re.sub(r"^(--\S+\s+)+", "", rest)     # --mount=..., --network=...
    if rest.startswith("["):
        return json.loads(rest)
    return ["/bin/sh", "-c", rest]


# ---------------------------------------------------------------- .dockerignore


def ignore_patterns(path):
    pats = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            neg = line.startswith("!")
            p = os.path.normpath(line.lstrip("!").strip().lstrip("/"))
            pats.append((neg, p, pattern_regex(p)))
    return pats


def pattern_regex(p):
    """Docker's matching (Go filepath.Match plus **): * and ? stop at /."""
    out, i = "", 0
    while i < len(p):
        c = p[i]
        if p.startswith("**", i):
            i += 2
            if p.startswith("/", i):
                i += 1
                out += "(?:.*/)?"
            else:
                out += ".*"
            continue
        if c == "*":
            out += "[^/]*"
        elif c == "?":
            out += "[^/]"
        elif c == "[":
            j = p.find("]", i)
            if j < 0:
                out += re.escape(c)
            else:
                out += "[" + p[i + 1:j].replace("\\", "\\\\") + "]"
                i = j
        else:
            out += re.escape(c)
        i += 1
    return re.compile(out + r"\Z")


def ignored(rel, pats):
    """Whether rel (a path relative to the context root) is left out. A
    pattern that matches a parent directory leaves out everything in it."""
    parts = rel.split("/")
    result = False
    for neg, _, rx in pats:
        for k in range(1, len(parts) + 1):
            if rx.match("/".join(parts[:k])):
                result = not neg
                break
    return result


def cmd_dockerignore(a):
    pats = ignore_patterns(a.ignorefile)
    must = ["build/gaussrxd", "build/lib/model.o", "build-san/gaussrxd", "build-fuzz/x",
            "lib/model.o", "node_modules/x/index.js", "tests/out/x", ".git/HEAD"]
    kept = [m for m in must if not ignored(m, pats)]
    removed = 0
    for dirpath, dirnames, filenames in os.walk(a.root, topdown=True):
        reldir = os.path.relpath(dirpath, a.root)
        for name in list(dirnames) + filenames:
            rel = os.path.normpath(os.path.join(reldir, name))
            if ignored(rel, pats):
                full = os.path.join(a.root, rel)
                if os.path.isdir(full) and not os.path.islink(full):
                    subprocess.run(["rm", "-rf", full], check=True)
                    dirnames.remove(name)
                else:
                    os.unlink(full)
                removed += 1
    print(f"       {removed} paths of the clone left out of the context by {a.ignorefile}")
    if kept:
        print(f"       not excluded by .dockerignore: {', '.join(kept)}")
        return 1
    return 0


# ---------------------------------------------------------------- replay


DOCKER_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def copy_into(src, dest):
    """COPY's rule: a directory's contents go into dest; a file becomes dest
    (or goes into it when dest ends with /)."""
    if os.path.isdir(src):
        os.makedirs(dest, exist_ok=True)
        subprocess.run(["cp", "-a", os.path.join(src, "."), dest], check=True)
    else:
        if dest.endswith("/"):
            dest = os.path.join(dest, os.path.basename(src))
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        subprocess.run(["cp", "-a", src, dest], check=True)


def cmd_replay(a):
    """Run a stage's instructions. On the host (default): RUN lines in SRC,
    the build context, with ARG PREFIX=--prefix; WORKDIR and COPY . . are the
    clone itself; apt-get lines are skipped unless --apt. With --chroot ROOT
    (a debootstrapped bookworm): everything as docker build would, inside
    ROOT: WORKDIR, COPY from SRC, COPY --from=STAGE from --from-root, and
    every RUN line, apt-get included."""
    global_args, ins = stage(a.dockerfile, a.stage)
    args = stage_args(global_args, ins, {"PREFIX": a.prefix} if a.prefix else {})
    if a.stage == "build" and "PREFIX" not in args:
        print(f"       the {a.stage} stage declares no ARG PREFIX")
        return 1
    # A build starts from a clean environment: none of the calling make's
    # flags or variables (MAKEFLAGS would carry `make deploy-test X=Y` on).
    if a.chroot:
        env = {"PATH": DOCKER_PATH, "HOME": "/root", "LANG": "C.UTF-8"}
    else:
        env = {"PATH": os.environ.get("PATH", DOCKER_PATH),
               "HOME": os.environ.get("HOME", "/root"), "LANG": "C.UTF-8"}
    env.update(args)
    log = open(a.log, "a", encoding="utf-8")
    ran, workdir = 0, "/"
    for kind, rest, n in ins:
        if kind == "ENV":
            env.update({k: expand(v, env) for k, v in parse_env(rest).items()})
        elif kind == "WORKDIR":
            if a.chroot:
                workdir = os.path.join(workdir, expand(rest, env))
                os.makedirs(a.chroot + workdir, exist_ok=True)
                print(f"       line {n}: WORKDIR {workdir}")
            else:
                print(f"       line {n}: WORKDIR {rest} -> the clone")
        elif kind == "COPY":
            words = [expand(w, env) for w in shlex.split(rest)]
            opts = [w for w in words if w.startswith("--")]
            paths = [w for w in words if not w.startswith("--")]
            from_stage = next((o.split("=", 1)[1] for o in opts if o.startswith("--from=")), None)
            if not a.chroot:
                if not from_stage:
                    print(f"       line {n}: COPY {rest} -> the clone, .dockerignore applied")
                continue
            if from_stage and not a.from_root:
                print(f"       line {n}: COPY --from={from_stage} needs --from-root")
                return 1
            dest = paths[-1] if os.path.isabs(paths[-1]) else os.path.join(workdir, paths[-1])
            if paths[-1].endswith("/") and not dest.endswith("/"):
                dest += "/"
            for src in paths[:-1]:
                where = a.from_root + src if from_stage else os.path.join(a.src, src)
                copy_into(where, a.chroot + dest)
            print(f"       line {n}: COPY {rest}")
        elif kind == "USER":
            print(f"       line {n}: USER {rest} (for what runs after the build)")
        elif kind == "RUN":
            argv = run_command(rest)
            text = argv[-1] if argv[:2] == ["/bin/sh", "-c"] else " ".join(argv)
            if re.match(r"\s*apt-get\b", text) and not (a.apt or a.chroot):
                print(f"       line {n}: skipped (apt-get; --apt runs it): {text[:70]}")
                continue
            print(f"       line {n}: RUN {text}")
            log.write(f"\n### line {n}: {text}\n")
            log.flush()
            if a.chroot:
                argv = ["chroot", a.chroot, "/usr/bin/env", "-i"] + \
                    [f"{k}={v}" for k, v in env.items()] + \
                    ["/bin/sh", "-c", f"cd {shlex.quote(workdir)} && exec \"$@\"", "sh"] + argv
                run_env, cwd = {"PATH": DOCKER_PATH}, "/"
            else:
                run_env, cwd = env, a.src
            t0 = time.monotonic()
            rc = subprocess.call(argv, cwd=cwd, env=run_env, stdout=log, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL)
            print(f"         exit {rc} in {time.monotonic() - t0:.1f} s")
            if rc:
                log.close()
                with open(a.log, encoding="utf-8", errors="replace") as f:
                    tail = f.readlines()[-25:]
                print("       its output ends:\n" + "".join("         " + t for t in tail), end="")
                return 1
            ran += 1
    if not ran:
        print("       no RUN line ran")
        return 1
    return 0


def cmd_copies(a):
    global_args, ins = stage(a.dockerfile, a.stage)
    args = stage_args(global_args, ins, {"PREFIX": a.prefix})
    missing, seen = [], 0
    for kind, rest, n in ins:
        if kind == "COPY" and re.match(r"--from=build\b", rest):
            words = shlex.split(rest)
            srcs = [w for w in words[:-1] if not w.startswith("--")]
            for s in srcs:
                p = expand(s, args)
                seen += 1
                ok = os.path.exists(p)
                print(f"       line {n}: {s} -> {p}: {'present' if ok else 'MISSING'}")
                if not ok:
                    missing.append(p)
    if not seen:
        print(f"       the {a.stage} stage copies nothing from the build stage")
        return 1
    return 1 if missing else 0


def apt_install_packages(instructions):
    pkgs = []
    for kind, rest, _ in instructions:
        if kind != "RUN":
            continue
        for part in re.split(r"&&|;|\|\|", rest):
            words = part.split()
            if "apt-get" in words and "install" in words:
                pkgs += [w for w in words[words.index("install") + 1:] if not w.startswith("-")]
    return pkgs


def cmd_libs(a):
    _, ins = stage(a.dockerfile, a.stage)
    pkgs = set(apt_install_packages(ins))
    if not pkgs:
        print(f"       the {a.stage} stage installs no package")
        return 1
    print(f"       runtime packages: {' '.join(sorted(pkgs))}")
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]",
                        subprocess.run(["readelf", "-d", a.binary], capture_output=True,
                                       text=True, check=True).stdout)
    ldd = subprocess.run(["ldd", a.binary], capture_output=True, text=True).stdout
    where = dict(re.findall(r"^\s*(\S+) => (\S+)", ldd, re.M))
    bad = 0
    for lib in needed:
        path = where.get(lib)
        if lib.startswith("ld-linux"):
            print(f"       {lib}: the dynamic loader (libc6)")
            continue
        if not path or path == "not":
            print(f"       {lib}: NOT FOUND by ldd")
            bad += 1
            continue
        real = os.path.realpath(path)
        owner = None
        for candidate in (path, real, real.replace("/usr/lib/", "/lib/", 1),
                          real.replace("/lib/", "/usr/lib/", 1)):
            r = subprocess.run(["dpkg-query", "-S", candidate], capture_output=True, text=True)
            if r.returncode == 0:
                owner = r.stdout.split(":")[0].strip()
                break
        # libc6 is in every Debian image (the base of debian:bookworm-slim).
        ok = owner in pkgs or owner == "libc6"
        print(f"       {lib} -> {real}: {owner or 'no package'}"
              f"{'' if ok else ' (NOT in the runtime stage)'}")
        bad += not ok
    return 1 if bad else 0


def cmd_stage_env(a):
    global_args, ins = stage(a.dockerfile, a.stage)
    env = stage_args(global_args, ins, {})
    for kind, rest, _ in ins:
        if kind == "ENV":
            for k, v in parse_env(rest).items():
                env[k] = expand(v, env)
                print(f"{k}={env[k]}")
    return 0


def cmd_stage_get(a):
    """The last INSTRUCTION of a stage (USER, ENTRYPOINT, ...); exec form as
    shell words."""
    _, ins = stage(a.dockerfile, a.stage)
    vals = [rest for kind, rest, _ in ins if kind == a.instruction.upper()]
    if not vals:
        raise SystemExit(f"{a.dockerfile}: the {a.stage} stage has no {a.instruction}")
    v = vals[-1]
    print(" ".join(shlex.quote(w) for w in json.loads(v)) if v.startswith("[") else v)
    return 0


def cmd_healthcheck(a):
    _, ins = stage(a.dockerfile, a.stage)
    for kind, rest, _ in ins:
        if kind == "HEALTHCHECK":
            m = re.search(r"(?:^|\s)CMD\s+(.*)$", rest)
            if not m:
                raise SystemExit("HEALTHCHECK without CMD")
            cmd = m.group(1).strip()
            print(" ".join(shlex.quote(w) for w in json.loads(cmd)) if cmd.startswith("[") else cmd)
            return 0
    raise SystemExit(f"{a.dockerfile}: the {a.stage} stage has no HEALTHCHECK")


# ---------------------------------------------------------------- nginx.conf


def cmd_render_nginx(a):
    """Rewrite only the lines marked "# deploy-test: KIND"; every other line
    is the shipped file's, byte for byte."""
    upstreams = a.upstream.split(",")
    seen = {"listen": 0, "upstream": 0, "access_log": 0, "temp": 0}
    out = []
    with open(a.conf, encoding="utf-8") as f:
        for line in f:
            m = re.search(r"#\s*deploy-test:\s*(\w+)", line)
            if not m:
                out.append(line)
                continue
            kind = m.group(1)
            if kind not in seen:
                raise SystemExit(f"{a.conf}: unknown deploy-test marker {kind!r}")
            seen[kind] += 1
            indent = line[:len(line) - len(line.lstrip())]
            words = line.split("#", 1)[0].split()
            if kind == "listen":
                out.append(f"{indent}listen {a.listen};  # deploy-test: listen\n")
            elif kind == "access_log":
                out.append(f"{indent}access_log {a.dir}/access.log {words[2].rstrip(';')};"
                           "  # deploy-test: access_log\n")
            elif kind == "temp":
                name = os.path.basename(words[1].rstrip(";"))
                out.append(f"{indent}{words[0]} {a.dir}/temp/{name};  # deploy-test: temp\n")
            elif kind == "upstream":
                params = " ".join(words[2:])       # server HOST:PORT params...;
                for u in upstreams:
                    out.append(f"{indent}server {u} {params}  # deploy-test: upstream\n")
    missing = [k for k, v in seen.items() if not v]
    if missing:
        print(f"{a.conf}: no line marked deploy-test: {', '.join(missing)}", file=sys.stderr)
        return 1
    os.makedirs(os.path.join(a.dir, "temp"), exist_ok=True)
    with open(a.out, "w", encoding="utf-8") as f:
        f.writelines(out)
    return 0


def size_bytes(v):
    m = re.fullmatch(r"(\d+)\s*([kmg]?)(?:i?b)?", str(v).strip(), re.I)
    if not m:
        raise ValueError(f"not a size: {v}")
    return int(m.group(1)) * 1024 ** " kmg".index((m.group(2) or " ").lower())


def cmd_consistency(a):
    """compose.yaml, nginx.conf, the Dockerfile and the daemon agree: the build
    targets exist, nginx's upstream is the replicas' service on the port they
    listen on, the published port is nginx's, body limits and idle timeouts
    match."""
    try:
        import yaml
    except ImportError:
        print("       python3 has no yaml module (Debian: python3-yaml): compose.yaml not read")
        return 1
    with open(a.compose, encoding="utf-8") as f:
        compose = yaml.safe_load(f)
    _, all_stages = stages(a.dockerfile)
    conf = open(a.nginx, encoding="utf-8").read()
    helptext = subprocess.run([a.daemon, "--help"], capture_output=True, text=True).stdout
    bad = []

    def need(cond, what):
        print(f"       {'ok' if cond else 'MISMATCH'}: {what}")
        if not cond:
            bad.append(what)

    services = compose.get("services", {})
    runtime_env = {}
    for kind, rest, _ in all_stages.get("runtime", []):
        if kind == "ENV":
            runtime_env.update(parse_env(rest))
    replicas = [n for n, sv in services.items() if (sv.get("build") or {}).get("target") == "runtime"]
    lbs = [n for n, sv in services.items() if (sv.get("build") or {}).get("target") == "lb"]
    for n, sv in services.items():
        t = (sv.get("build") or {}).get("target")
        need(t in all_stages, f"compose service {n} builds Dockerfile stage {t!r}")
    need(len(replicas) == 1 and len(lbs) == 1, "one replica service and one nginx service")
    if bad:
        return 1
    rep, lb = services[replicas[0]], services[lbs[0]]
    env = {**runtime_env, **{k: str(v) for k, v in (rep.get("environment") or {}).items()}}
    port = env.get("GAUSSRX_PORT", "8080")

    m = re.search(r"^\s*server\s+([^\s:;]+):(\d+)[^\n]*deploy-test: upstream", conf, re.M)
    need(bool(m) and m.group(1) == replicas[0],
         f"nginx upstream host {m.group(1) if m else '?'} = compose service {replicas[0]}")
    need(bool(m) and m.group(2) == port, f"nginx upstream port {m.group(2) if m else '?'} = GAUSSRX_PORT {port}")
    hc = next((r for k, r, _ in all_stages["runtime"] if k == "HEALTHCHECK"), "")
    hm = re.search(r"127\.0\.0\.1:(?:\$\{GAUSSRX_PORT:-(\d+)\}|(\d+))", hc)
    need(bool(hm) and (hm.group(1) or hm.group(2)) == runtime_env.get("GAUSSRX_PORT", "8080"),
         "HEALTHCHECK port = the image's GAUSSRX_PORT")
    lm = re.search(r"^\s*listen\s+(?:[^\s;]*:)?(\d+)[^\n]*deploy-test: listen", conf, re.M)
    published = [str(p).rsplit(":", 1)[-1] for p in lb.get("ports", [])]
    need(bool(lm) and lm.group(1) in published,
         f"compose publishes nginx's listen port {lm.group(1) if lm else '?'} ({', '.join(published)})")

    bm = re.search(r"^\s*client_max_body_size\s+(\S+);", conf, re.M)
    dm = re.search(r"--max-body .*\(default (\d+)\)", helptext)
    nginx_max = size_bytes(bm.group(1)) if bm else None
    daemon_max = size_bytes(env["GAUSSRX_MAX_BODY"]) if "GAUSSRX_MAX_BODY" in env else \
        (int(dm.group(1)) if dm else None)
    need(nginx_max is not None and nginx_max == daemon_max,
         f"client_max_body_size {bm.group(1) if bm else '?'} = the replicas' --max-body ({daemon_max} bytes)")
    if "GAUSSRX_MAX_BODY" in env and dm:
        need(size_bytes(env["GAUSSRX_MAX_BODY"]) == int(dm.group(1)),
             f"compose GAUSSRX_MAX_BODY {env['GAUSSRX_MAX_BODY']} = gaussrxd's default {dm.group(1)}")
    km = re.search(r"upstream[^{]*\{[^}]*keepalive_timeout\s+(\d+)s?;", conf, re.S)
    tm = re.search(r"--timeout .*\(default (\d+)\)", helptext)
    daemon_idle = int(env.get("GAUSSRX_TIMEOUT") or (tm.group(1) if tm else 0))
    need(bool(km) and (daemon_idle == 0 or int(km.group(1)) < daemon_idle),
         f"nginx closes idle upstream connections ({km.group(1) if km else '?'} s) before gaussrxd does ({daemon_idle} s)")
    grace = str(rep.get("stop_grace_period", "10s"))
    gm = re.fullmatch(r"(\d+)s?", grace)
    shutdown = int(env.get("GAUSSRX_SHUTDOWN_TIMEOUT") or 30)
    need(bool(gm) and shutdown < int(gm.group(1)),
         f"GAUSSRX_SHUTDOWN_TIMEOUT {shutdown} s < the replicas' stop_grace_period {grace}")
    image_shutdown = int(runtime_env.get("GAUSSRX_SHUTDOWN_TIMEOUT") or 30)
    need(image_shutdown < 10, f"the image's GAUSSRX_SHUTDOWN_TIMEOUT {image_shutdown} s < docker stop's default 10 s")
    for d in ("proxy_http_version 1.1;", 'proxy_set_header Connection "";', "non_idempotent"):
        need(d in conf, f"nginx.conf has {d}")
    return 1 if bad else 0


def cmd_body_limit(a):
    m = re.search(r"^\s*client_max_body_size\s+(\S+);", open(a.conf, encoding="utf-8").read(), re.M)
    if not m:
        raise SystemExit(f"{a.conf}: no client_max_body_size")
    print(size_bytes(m.group(1)))
    return 0


def cmd_pad(a):
    """OUT: the request IN followed by spaces (still one JSON document), SIZE bytes."""
    body = open(a.input, "rb").read()
    with open(a.out, "wb") as f:
        f.write(body)
        left = a.size - len(body)
        chunk = b" " * (1 << 20)
        while left > 0:
            f.write(chunk[:min(left, len(chunk))])
            left -= min(left, len(chunk))
    return 0


def cmd_batch(a):
    """OUT: {"cases": [every IN]}."""
    cases = [json.load(open(p, encoding="utf-8")) for p in a.inputs]
    with open(a.out, "w", encoding="utf-8") as f:
        json.dump({"cases": cases}, f)
    return 0


def cmd_free_port(_):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        print(s.getsockname()[1])
    return 0


# ---------------------------------------------------------------- HTTP


def split_url(url):
    m = re.match(r"http://([^/:]+):(\d+)(/.*)?$", url)
    if not m:
        raise SystemExit(f"not an http://host:port URL: {url}")
    host = m.group(1)
    if not (host == "localhost" or host.startswith("127.")):
        raise SystemExit(f"{url}: this test talks to loopback addresses only")
    return host, int(m.group(2)), m.group(3) or "/"


def post(conn, path, body):
    conn.request("POST", path, body=body, headers={"Content-Type": "application/json"})
    r = conn.getresponse()
    return r.status, r.read()


def metric(url, series):
    with urllib.request.urlopen(url, timeout=5) as r:
        text = r.read().decode()
    v = 0.0
    for line in text.splitlines():
        if line.startswith(series + " "):
            v = float(line.split()[-1])
    return v


def cmd_metric(a):
    split_url(a.url)
    print(int(metric(a.url, a.series)))
    return 0


SOLVED = 'gaussrx_http_requests_total{endpoint="/v1/solve",status="200"}'


def cmd_load(a):
    """Send solves through nginx from a.concurrency connections and check each
    answer: 200 and the body a direct request to a replica got."""
    bodies = [open(p, "rb").read() for p in a.examples]
    host, port, _ = split_url(a.url)
    dhost, dport, _ = split_url(a.direct)
    ref = []
    conn = http.client.HTTPConnection(dhost, dport, timeout=30)
    for p, b in zip(a.examples, bodies):
        status, body = post(conn, "/v1/solve", b)
        if status != 200:
            print(f"       direct request for {p}: HTTP {status}")
            return 1
        ref.append(body)
    conn.close()

    lock = threading.Lock()
    state = {"next": 0, "done": 0, "stop": False, "kill_t": None, "seen_t": None}
    records = []          # (index, start, end, ok, why)
    deadline = time.time() + a.max_seconds

    def watch():                      # --until-metric: the revived replica's counter
        while not state["stop"] and time.time() < deadline:
            try:
                if metric(a.until_metric, SOLVED) > 0:
                    state["seen_t"] = time.time()
                    state["stop"] = True
                    return
            except OSError:
                pass
            time.sleep(0.05)

    def worker():
        c = http.client.HTTPConnection(host, port, timeout=60)
        while True:
            with lock:
                if state["stop"] or state["next"] >= a.requests or time.time() > deadline:
                    break
                i = state["next"]
                state["next"] += 1
            k = i % len(bodies)
            t0 = time.time()
            try:
                status, body = post(c, "/v1/solve", bodies[k])
                ok = status == 200 and body == ref[k]
                why = ""
                if status != 200:
                    why = f"{a.examples[k]}: HTTP {status}"
                elif not ok:
                    at = next((j for j, (x, y) in enumerate(zip(body, ref[k])) if x != y),
                              min(len(body), len(ref[k])))
                    why = (f"{a.examples[k]}: body differs from the direct answer at byte {at}: "
                           f"...{body[max(0, at - 30):at + 30].decode(errors='replace')}... vs "
                           f"...{ref[k][max(0, at - 30):at + 30].decode(errors='replace')}...")
            except (OSError, http.client.HTTPException) as e:
                ok, why = False, f"{a.examples[k]}: {type(e).__name__}: {e}"
                c.close()
                c = http.client.HTTPConnection(host, port, timeout=60)
            t1 = time.time()
            with lock:
                records.append((i, t0, t1, ok, why))
                state["done"] += 1
                if a.kill_pid and state["kill_t"] is None and state["done"] >= a.kill_after:
                    os.kill(a.kill_pid, getattr(signal, "SIG" + a.kill_signal))
                    state["kill_t"] = time.time()
        c.close()

    threads = [threading.Thread(target=worker) for _ in range(a.concurrency)]
    if a.until_metric:
        split_url(a.until_metric)
        threads.append(threading.Thread(target=watch))
    t_start = time.time()
    for t in threads:
        t.start()
    if a.ready_file:
        open(a.ready_file, "w").close()
    for t in threads:
        t.join()
    t_end = time.time()

    failed = [r for r in records if not r[3]]
    lat = sorted(r[2] - r[1] for r in records)
    report = {
        "sent": len(records), "failed": len(failed), "seconds": t_end - t_start,
        "p50_ms": 1e3 * lat[len(lat) // 2] if lat else None,
        "max_ms": 1e3 * lat[-1] if lat else None,
        "kill_t": state["kill_t"], "seen_t": state["seen_t"],
        "failures": [r[4] for r in failed[:5]],
    }
    if state["kill_t"]:
        after = [r for r in records if r[2] >= state["kill_t"]]
        report["after_kill"] = len(after)
        report["max_ms_after_kill"] = 1e3 * max((r[2] - r[1] for r in after), default=0)
    if a.since and state["seen_t"]:
        report["rejoin_s"] = state["seen_t"] - a.since
    if a.report:
        with open(a.report, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=1)
    print(f"       {report['sent']} sent, {report['failed']} failed in {report['seconds']:.2f} s"
          f" (p50 {report['p50_ms'] or 0:.2f} ms, max {report['max_ms'] or 0:.1f} ms)")
    for why in report["failures"]:
        print(f"       failure: {why}")
    if failed or not records:
        return 1
    if a.kill_pid and not state["kill_t"]:
        print("       the run ended before the kill")
        return 1
    if a.until_metric and not state["seen_t"]:
        print(f"       {a.until_metric} served no solve within {a.max_seconds} s")
        return 1
    return 0


def cmd_accesslog(a):
    """From nginx's access log (format "upstream" of nginx.conf), the lines
    that ended at or after --since: how many solves each replica answered
    ("served ADDR N", the last address of $upstream_addr), how many nginx
    sent to more than one replica ("retried N"), and when the burst of
    retries after a kill ended ("recover_s S": the last retry before the
    first gap of more than a second between retries)."""
    served, retried = {}, []
    with open(a.log, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.search(r'"POST /v1/solve[^"]*" (\d+) .*up="([^"]*)".*msec=([\d.]+)', line)
            if not m or float(m.group(3)) < a.since:
                continue
            ups = [u for u in re.split(r",\s*|\s+:\s+", m.group(2).strip()) if u]
            served[ups[-1]] = served.get(ups[-1], 0) + 1
            if len(ups) > 1:
                retried.append(float(m.group(3)))
    retried.sort()
    burst = retried[:1]
    for t in retried[1:]:
        if t - burst[-1] > 1.0:
            break
        burst.append(t)
    for addr, n in sorted(served.items()):
        print(f"served {addr} {n}")
    print(f"retried {len(retried)}")
    print(f"burst {len(burst)}")
    print(f"recover_s {(burst[-1] - a.since) if burst else 0.0:.3f}")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)

    s = sub.add_parser("dockerignore")
    s.add_argument("root")
    s.add_argument("ignorefile")
    s.set_defaults(fn=cmd_dockerignore)

    s = sub.add_parser("replay")
    s.add_argument("dockerfile")
    s.add_argument("src", help="the build context")
    s.add_argument("--prefix", default="", help="ARG PREFIX (default: the Dockerfile's)")
    s.add_argument("--stage", default="build")
    s.add_argument("--log", required=True)
    s.add_argument("--apt", action="store_true", help="run the apt-get lines too")
    s.add_argument("--chroot", default="", help="run the stage inside this root")
    s.add_argument("--from-root", default="", help="the root of the stage COPY --from reads")
    s.set_defaults(fn=cmd_replay)

    s = sub.add_parser("copies")
    s.add_argument("dockerfile")
    s.add_argument("prefix")
    s.add_argument("--stage", default="runtime")
    s.set_defaults(fn=cmd_copies)

    s = sub.add_parser("libs")
    s.add_argument("dockerfile")
    s.add_argument("binary")
    s.add_argument("--stage", default="runtime")
    s.set_defaults(fn=cmd_libs)

    s = sub.add_parser("stage-env")
    s.add_argument("dockerfile")
    s.add_argument("stage")
    s.set_defaults(fn=cmd_stage_env)

    s = sub.add_parser("stage-get")
    s.add_argument("dockerfile")
    s.add_argument("stage")
    s.add_argument("instruction")
    s.set_defaults(fn=cmd_stage_get)

    s = sub.add_parser("healthcheck")
    s.add_argument("dockerfile")
    s.add_argument("--stage", default="runtime")
    s.set_defaults(fn=cmd_healthcheck)

    s = sub.add_parser("render-nginx")
    s.add_argument("conf")
    s.add_argument("out")
    s.add_argument("--listen", required=True)
    s.add_argument("--upstream", required=True, help="host:port,host:port,...")
    s.add_argument("--dir", required=True, help="for the access log and temp paths")
    s.set_defaults(fn=cmd_render_nginx)

    s = sub.add_parser("consistency")
    s.add_argument("compose")
    s.add_argument("nginx")
    s.add_argument("dockerfile")
    s.add_argument("daemon")
    s.set_defaults(fn=cmd_consistency)

    s = sub.add_parser("body-limit")
    s.add_argument("conf")
    s.set_defaults(fn=cmd_body_limit)

    s = sub.add_parser("pad")
    s.add_argument("input")
    s.add_argument("out")
    s.add_argument("size", type=int)
    s.set_defaults(fn=cmd_pad)

    s = sub.add_parser("batch")
    s.add_argument("out")
    s.add_argument("inputs", nargs="+")
    s.set_defaults(fn=cmd_batch)

    s = sub.add_parser("free-port")
    s.set_defaults(fn=cmd_free_port)

    s = sub.add_parser("metric")
    s.add_argument("url")
    s.add_argument("series")
    s.set_defaults(fn=cmd_metric)

    s = sub.add_parser("load")
    s.add_argument("--url", required=True, help="nginx, http://127.0.0.1:PORT")
    s.add_argument("--direct", required=True, help="a replica, for the reference answers")
    s.add_argument("--requests", type=int, required=True)
    s.add_argument("--concurrency", type=int, default=8)
    s.add_argument("--max-seconds", type=float, default=60)
    s.add_argument("--kill-pid", type=int, default=0)
    s.add_argument("--kill-after", type=int, default=0)
    s.add_argument("--kill-signal", default="KILL", help="KILL, TERM, ...")
    s.add_argument("--until-metric", default="", help="stop once this /metrics shows a solve")
    s.add_argument("--since", type=float, default=0, help="epoch seconds, for rejoin_s")
    s.add_argument("--report", default="")
    s.add_argument("--ready-file", default="", help="created once the requests have started")
    s.add_argument("examples", nargs="+")
    s.set_defaults(fn=cmd_load)

    s = sub.add_parser("accesslog")
    s.add_argument("log")
    s.add_argument("--since", type=float, required=True)
    s.set_defaults(fn=cmd_accesslog)

    a = p.parse_args()
    sys.exit(a.fn(a))


if __name__ == "__main__":
    main()
