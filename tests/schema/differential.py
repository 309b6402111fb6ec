#!/usr/bin/env python3
"""Differential test: request.schema.json against the daemon.

Valid requests (the shared fixtures and examples/*.json) are mutated in many
seeded ways — wrong types, missing fields, unknown fields, out-of-range
numbers, wrong enum values, arrays of the wrong length, text that is not
JSON — and each mutant goes both to the schema and to the daemon:

  schema valid   + 200                                   agree
  schema valid   + 422 invalid_physics / ill_conditioned agree (beyond the schema)
  schema valid   + any other 4xx                         DISAGREE
  schema invalid + any 4xx                               agree
  schema invalid + 200                                   DISAGREE
  any 5xx, no answer, or an answer that breaks
  response.schema.json / the code↔status table           DISAGREE

The same mutants are sent again as batches to POST /v1/solve/batch, where
each item must say what the single request said (solution, or the same error
code).

    differential.py --url http://127.0.0.1:PORT [--seed N] [--per-base N]
    differential.py --start build/gaussrxd        (runs it with --port 0, stops it after)

urllib only. Last line: "N passed, N failed"; exit status 1 on any failure.
"""

import argparse
import collections
import copy
import json
import math
import pathlib
import queue
import random
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import schemalib as sl  # noqa: E402

HTTP_OF_CODE = {"malformed_json": 400, "invalid_request": 422, "invalid_physics": 422,
                "ill_conditioned": 422, "too_large": 413, "unsupported_media_type": 415,
                "not_found": 404, "method_not_allowed": 405, "overloaded": 503, "internal": 500}
BEYOND_SCHEMA = {"invalid_physics", "ill_conditioned"}


# ---------------------------------------------------------------- mutants

class Mutant:
    __slots__ = ("id", "base", "what", "doc", "text", "schema_ok", "schema_why",
                 "status", "code", "message", "body", "batch_item")

    def __init__(self, base, what, doc=None, text=None):
        self.id = 0
        self.base, self.what, self.doc = base, what, doc
        self.text = text if text is not None else json.dumps(doc, allow_nan=False)
        self.schema_ok, self.schema_why = None, ""
        self.status = self.code = self.message = self.body = None
        self.batch_item = None


def nodes(doc, path=()):
    """(path, value) of every node below the root."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield path + (k,), v
            yield from nodes(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield path + (i,), v
            yield from nodes(v, path + (i,))


def pattern(path):
    """A path with array indices folded (/loads/*/joint/axis/*)."""
    return "/" + "/".join("*" if isinstance(p, int) else p for p in path)


def by_pattern(items):
    groups = collections.OrderedDict()
    for path, value in items:
        groups.setdefault(pattern(path), []).append((path, value))
    return groups


def enum_values(schema):
    """Every string the request schema names in an enum or const."""
    out = set()
    if isinstance(schema, dict):
        for k, v in schema.items():
            if k == "enum" and isinstance(v, list):
                out.update(x for x in v if isinstance(x, str))
            elif k == "const" and isinstance(v, str):
                out.add(v)
            elif k not in ("examples", "default", "description"):
                out |= enum_values(v)
    elif isinstance(schema, list):
        for v in schema:
            out |= enum_values(v)
    return out


def json_type(v):
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, (int, float)):
        return "number"
    if isinstance(v, str):
        return "string"
    if isinstance(v, list):
        return "array"
    return "object"


SAMPLES = {"null": None, "boolean": True, "number": 1.5, "string": "x", "array": [], "object": {}}
NUMBERS = [0, 0.0, -0.0, -1, -1.0, -1e-300, 1e-320, 0.5, 1, 1.5, 2.5, 100.0, 10000, 10001,
           1e300, -1e300, 1e6, -1e6, 3]
TYPO_KEYS = ["gravty", "x-extra", "comment", "Mass", "inertia_tensor", "axes", "velocity",
             "quaternions", "released", "$schema", "id", "", " "]


def typo(key, rng):
    if len(key) > 2 and rng.random() < 0.6:
        i = rng.randrange(len(key))
        return key[:i] + key[i + 1:]          # drop a letter: gravity -> gravty
    return rng.choice([key.upper(), key + "s", key.replace("_", "-") if "_" in key else key + "_"])


def mutate(base_name, doc, rng, enums):
    """One random mutant of doc, or None if this draw made nothing."""
    all_nodes = list(nodes(doc))
    kind = rng.choice(["type", "type", "delete", "delete", "extra", "rename", "number", "number",
                       "enum", "array", "array", "string", "option"])
    if kind == "type":
        groups = by_pattern(all_nodes)
        path, value = rng.choice(groups[rng.choice(list(groups))])
        t = json_type(value)
        new_t = rng.choice([x for x in SAMPLES if x != t])
        new = copy.deepcopy(SAMPLES[new_t])
        if new_t == "string" and isinstance(value, (int, float)) and not isinstance(value, bool):
            new = repr(value)                   # "1.5" for 1.5
        if new_t == "array" and rng.random() < 0.5:
            new = [value]
        return Mutant(base_name, "%s: %s -> %s %s" % (sl.pointer(path), t, new_t, short(new)),
                      sl.set_ptr(doc, sl.pointer(path), new))
    if kind == "delete":
        cands = [(p, v) for p, v in all_nodes if isinstance(p[-1], str)]
        groups = by_pattern(cands)
        path, _ = rng.choice(groups[rng.choice(list(groups))])
        return Mutant(base_name, "%s: deleted" % sl.pointer(path), sl.del_ptr(doc, sl.pointer(path)))
    if kind in ("extra", "rename"):
        objects = [((), doc)] + [(p, v) for p, v in all_nodes if isinstance(v, dict)]
        groups = by_pattern(objects)
        path, obj = rng.choice(groups[rng.choice(list(groups))])
        if kind == "rename" and obj:
            key = rng.choice(list(obj))
            new_key = typo(key, rng)
            if new_key in obj:
                return None
            new_obj = collections.OrderedDict((new_key if k == key else k, v) for k, v in obj.items())
            return Mutant(base_name, "%s: key %r renamed %r" % (sl.pointer(path) or "/", key, new_key),
                          sl.set_ptr(doc, sl.pointer(path), new_obj))
        key = rng.choice(TYPO_KEYS)
        if key in obj:
            return None
        value = rng.choice([0, "x", None, [0, 0, 0], {}, True])
        return Mutant(base_name, "%s: unknown field %r added" % (sl.pointer(path) or "/", key),
                      sl.set_ptr(doc, sl.pointer(path + (key,)), value))
    if kind == "number":
        nums = [(p, v) for p, v in all_nodes if json_type(v) == "number"]
        if not nums:
            return None
        groups = by_pattern(nums)
        path, value = rng.choice(groups[rng.choice(list(groups))])
        new = rng.choice(NUMBERS)
        if new == value:
            return None
        return Mutant(base_name, "%s: %s -> %r" % (sl.pointer(path), short(value), new),
                      sl.set_ptr(doc, sl.pointer(path), new))
    if kind == "enum":
        strs = [(p, v) for p, v in all_nodes if isinstance(v, str) and v in enums]
        if not strs:
            return None
        path, value = rng.choice(strs)
        new = rng.choice([value.upper(), value.capitalize(), value + " ", value[:-1], "",
                          value.replace("_", "-"), "none", "ball"] + sorted(enums))
        if new == value:
            return None
        return Mutant(base_name, "%s: %r -> %r" % (sl.pointer(path), value, new),
                      sl.set_ptr(doc, sl.pointer(path), new))
    if kind == "array":
        arrays = [(p, v) for p, v in all_nodes if isinstance(v, list)]
        groups = by_pattern(arrays)
        path, arr = rng.choice(groups[rng.choice(list(groups))])
        how = rng.choice(["drop", "dup", "empty"]) if arr else "add"
        if how == "drop":
            new = arr[:-1]
        elif how == "dup":
            new = arr + [copy.deepcopy(arr[-1])]
        elif how == "empty":
            new = []
        else:
            new = [0.0]
        return Mutant(base_name, "%s: array of %d -> %d (%s)" % (sl.pointer(path), len(arr), len(new), how),
                      sl.set_ptr(doc, sl.pointer(path), new))
    if kind == "string":
        strs = [(p, v) for p, v in all_nodes if isinstance(v, str)]
        if not strs:
            return None
        path, value = rng.choice(strs)
        new = rng.choice(["", " ", value + "-2", "ü", value * 2])
        return Mutant(base_name, "%s: %r -> %r" % (sl.pointer(path), value, new),
                      sl.set_ptr(doc, sl.pointer(path), new))
    if kind == "option":
        names = [ld.get("name") for ld in doc.get("loads", []) if isinstance(ld, dict)]
        choice = rng.choice([
            {"friction": {"tolerance": rng.choice([0, -1e-10, 1e-12, 1.0, "1e-10"])}},
            {"friction": {"max_iterations": rng.choice([0, 1, 10000, 10001, -1, 2.5, 100.0, "100", True])}},
            {"friction": {"method": rng.choice(["fixed_point", "accelerated", "anderson", "Accelerated", None])}},
            {"solver": rng.choice(["auto", "dense", "structured", "sparse", "", 1])},
            {"release": rng.choice(["all", "none", [], names[:1], names[:1] * 2, names, [""], ["no-such-load"],
                                    "ALL", True])},
            {"include_matrix": rng.choice([True, False, 0, "true", None])},
            {"threads": rng.choice([1, 2, 64, 0, 65, 2.0, 2.5, "auto", "2", "all", None, True])},
            {"friction": {"tolerance": 1e-8, "max_iterations": 50, "method": "fixed_point"},
             "solver": rng.choice(["dense", "structured"]), "include_matrix": True},
        ])
        opts = copy.deepcopy(doc.get("options", {}))
        if not isinstance(opts, dict):
            return None
        for k, v in choice.items():
            if isinstance(v, dict) and isinstance(opts.get(k), dict):
                opts[k] = dict(opts[k], **v)
            else:
                opts[k] = v
        return Mutant(base_name, "/options: %s" % short(choice, 120), sl.set_ptr(doc, "/options", opts))
    return None


def raw_mutants(base_name, doc):
    """Texts that are not JSON, or numbers JSON can write but a double cannot hold."""
    text = json.dumps(doc)
    out = []
    m = re.search(r'"mass": ([0-9.eE+-]+)', text)
    if m:
        for bad in ("NaN", "Infinity", "-Infinity", "1e999", "0x10", "+5", ".5", "5."):
            out.append(Mutant(base_name, "/carrier/mass written as %s" % bad,
                              text=text[:m.start(1)] + bad + text[m.end(1):]))
    out.append(Mutant(base_name, "trailing comma after the document's last member",
                      text=text[:-1] + ",}"))
    out.append(Mutant(base_name, "truncated text", text=text[: len(text) // 2]))
    out.append(Mutant(base_name, "duplicate key \"carrier\"",
                      text='{"carrier": %s, %s' % (json.dumps(doc.get("carrier")), text[1:])))
    out.append(Mutant(base_name, "empty body", text=""))
    out.append(Mutant(base_name, "the document inside an array", text="[" + text + "]"))
    return out


def catalogue_mutants():
    """The hand-written cases of check_schemas.py (broken and valid requests)
    as mutants too: the daemon must see them the way the schema does."""
    import check_schemas as cs
    out, cache = [], {}
    for what, base, edits in cs.INVALID_REQUESTS + cs.VALID_REQUESTS:
        try:
            doc = cache.get(base) or cache.setdefault(base, cs.fixture(base))
            mutant = cs.apply(doc, edits)
        except (OSError, ValueError, KeyError, IndexError, TypeError):
            continue
        if sl.has_nonfinite(mutant):
            text = json.dumps(mutant).replace("-Infinity", "-1e999").replace("Infinity", "1e999")
            out.append(Mutant("fixtures/%s.request.json" % base, "catalogue: " + what, text=text))
        else:
            out.append(Mutant("fixtures/%s.request.json" % base, "catalogue: " + what, mutant))
    return out


def short(v, n=60):
    s = json.dumps(v, allow_nan=True)
    return s if len(s) <= n else s[:n - 3] + "..."


def build_mutants(bases, seed, per_base, enums):
    rng = random.Random(seed)
    seen = set()
    out = []
    for name, doc in bases:
        made, tries = 0, 0
        while made < per_base and tries < per_base * 20:
            tries += 1
            m = mutate(name, doc, rng, enums)
            if m is None:
                continue
            key = m.text
            if key in seen:
                continue
            seen.add(key)
            out.append(m)
            made += 1
    if bases:
        out.extend(raw_mutants(*bases[0]))
    out.extend(catalogue_mutants())
    for i, m in enumerate(out):
        m.id = i
    return out


# ---------------------------------------------------------------- schema side

def schema_verdict(schemas, m):
    try:
        doc = sl.loads_strict(m.text)
    except ValueError as e:
        return False, "not JSON (%s)" % e
    errs = schemas.errors(sl.REQUEST, doc)
    if errs:
        return False, sl.describe(errs[0])
    return True, ""


# ---------------------------------------------------------------- daemon side

def post(url, body, timeout):
    req = urllib.request.Request(url, data=body, method="POST",
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            return resp.status, resp.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def ask_daemon(base_url, m, timeout):
    try:
        status, body = post(base_url + "/v1/solve", m.text.encode("utf-8"), timeout)
    except (urllib.error.URLError, OSError) as e:
        m.status, m.message = None, "no answer: %s" % e
        return
    m.status = status
    try:
        m.body = sl.loads_strict(body)
    except ValueError as e:
        m.body = None
        m.message = "answer is not strict JSON: %s" % e
        return
    if isinstance(m.body, dict) and m.body.get("status") == "error":
        err = m.body.get("error") or {}
        m.code, m.message = err.get("code"), err.get("message")


def wait_ready(base_url, seconds):
    deadline = time.time() + seconds
    last = None
    while time.time() < deadline:
        try:
            with urllib.request.urlopen(base_url + "/healthz", timeout=2) as r:
                if r.status == 200:
                    return True
        except urllib.error.HTTPError as e:
            last = e
            return True          # it answers; /healthz may not exist yet
        except (urllib.error.URLError, OSError) as e:
            last = e
        time.sleep(0.2)
    print("daemon at %s does not answer: %s" % (base_url, last))
    return False


PORT_PATTERNS = [
    re.compile(r"https?://[^\s/:]+:(\d{1,5})"),
    re.compile(r"\bport[\s=:\"]+(\d{1,5})\b", re.I),
    re.compile(r"(?:127\.0\.0\.1|localhost|0\.0\.0\.0|\[::1?\]):(\d{1,5})\b"),
]


class Daemon:
    """build/gaussrxd --port 0, its port read from what it logs."""

    def __init__(self, path, extra_args=(), timeout=20):
        self.lines = queue.Queue()
        self.log = []
        self.proc = subprocess.Popen([str(path), "--port", "0"] + list(extra_args),
                                     stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, errors="replace")
        threading.Thread(target=self._drain, daemon=True).start()
        self.port = None
        deadline = time.time() + timeout
        while time.time() < deadline and self.port is None:
            try:
                line = self.lines.get(timeout=0.2)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            for pat in PORT_PATTERNS:
                mm = pat.search(line)
                if mm and 0 < int(mm.group(1)) < 65536:
                    self.port = int(mm.group(1))
                    break
        if self.port is None:
            self.stop()
            raise RuntimeError("%s logged no port within %ds; it said:\n%s"
                               % (path, timeout, "".join(self.log[-20:])))

    def _drain(self):
        for line in self.proc.stdout:
            self.log.append(line)
            self.lines.put(line)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)


# ---------------------------------------------------------------- judging

def judge(m, schemas):
    """None if schema and daemon agree, else why not."""
    if m.status is None:
        return m.message
    if m.body is None:
        return "HTTP %d, %s" % (m.status, m.message)
    shape_errs = schemas.errors(sl.RESPONSE, m.body)
    if shape_errs:
        return "HTTP %d answer breaks response.schema.json: %s" % (m.status, sl.describe(shape_errs[0]))
    if m.status == 200:
        if m.body.get("status") != "ok":
            return "HTTP 200 with status %r" % m.body.get("status")
        if not m.schema_ok:
            return "daemon accepts what the schema rejects (%s)" % m.schema_why
        return None
    if m.body.get("status") != "error":
        return "HTTP %d with status %r" % (m.status, m.body.get("status"))
    if HTTP_OF_CODE.get(m.code) != m.status:
        return "error code %r comes with HTTP %d (the contract says %s)" % (m.code, m.status,
                                                                           HTTP_OF_CODE.get(m.code))
    if m.status >= 500:
        return "daemon fault: HTTP %d %s: %s" % (m.status, m.code, m.message)
    if m.schema_ok and m.code not in BEYOND_SCHEMA:
        return "daemon rejects (%s %s: %s) what the schema accepts" % (m.status, m.code, m.message)
    return None


def run_batches(base_url, mutants, chunk, timeout):
    """Send the JSON-parsable mutants as batches; each item's verdict goes
    to m.batch_item. Returns the failures of the batch documents themselves."""
    problems = []
    docs = []
    for m in mutants:
        try:
            doc = sl.loads_strict(m.text)
        except ValueError:
            continue
        if sl.has_nonfinite(doc):
            continue
        docs.append((m, doc))
    for start in range(0, len(docs), chunk):
        part = docs[start:start + chunk]
        body = json.dumps({"cases": [d for _, d in part]}, allow_nan=False).encode("utf-8")
        try:
            status, raw = post(base_url + "/v1/solve/batch", body, timeout)
        except (urllib.error.URLError, OSError) as e:
            problems.append("batch %d..%d: no answer: %s" % (start, start + len(part) - 1, e))
            continue
        try:
            answer = sl.loads_strict(raw)
        except ValueError as e:
            problems.append("batch %d..%d: HTTP %d, not strict JSON: %s" % (start, start + len(part) - 1, status, e))
            continue
        if status != 200 or not isinstance(answer, dict) or not isinstance(answer.get("results"), list) \
                or len(answer["results"]) != len(part):
            problems.append("batch %d..%d: HTTP %d, %s" % (start, start + len(part) - 1, status, short(answer, 200)))
            continue
        for i, ((m, _), item) in enumerate(zip(part, answer["results"])):
            m.batch_item = item if isinstance(item, dict) else {"status": repr(item)}
            if m.batch_item.get("index") != i:
                m.batch_item["_index_problem"] = "index %r, expected %d" % (m.batch_item.get("index"), i)
    return problems


def judge_batch(m, schemas):
    item = m.batch_item
    if item is None:
        return None
    if "_index_problem" in item:
        return "batch item " + item["_index_problem"]
    errs = schemas.errors(sl.BATCH_RESPONSE, {"results": [dict(item, index=0)]})
    if errs:
        return "batch item breaks response.schema.json: %s" % sl.describe(errs[0])
    single = "ok" if m.status == 200 else m.code
    got = "ok" if item.get("status") == "ok" else (item.get("error") or {}).get("code")
    if single != got:
        return "batch item says %r where the single request said %r" % (got, single)
    if got != "ok" and isinstance(m.body, dict):
        p_single = (m.body.get("error") or {}).get("pointer")
        p_batch = (item.get("error") or {}).get("pointer")
        if p_single != p_batch:
            return "batch item points at %r where the single request pointed at %r" % (p_batch, p_single)
    return None


# ---------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--url", help="base URL of a running daemon, e.g. http://127.0.0.1:8080")
    g.add_argument("--start", metavar="GAUSSRXD", help="start this daemon with --port 0 and stop it after")
    ap.add_argument("--seed", type=int, default=20040785, help="seed of the mutations (default %(default)s)")
    ap.add_argument("--per-base", type=int, default=30, help="mutants per valid request (default %(default)s)")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds per HTTP request")
    ap.add_argument("--batch", type=int, default=40, help="cases per batch request; 0: no batch pass")
    ap.add_argument("--only", type=int, action="append", help="run only the mutant with this id (repeatable)")
    ap.add_argument("--dump", metavar="DIR", help="write every daemon answer to DIR/NNNN.json "
                                                  "(for check_schemas.py --responses)")
    ap.add_argument("--list", action="store_true", help="print the mutants and the schema's verdicts; no daemon")
    ap.add_argument("--show", type=int, default=60, help="disagreements to print in full (default %(default)s)")
    args = ap.parse_args(argv)

    schemas = sl.Schemas()
    enums = enum_values(schemas.raw[sl.REQUEST])
    bases = sl.request_documents()
    if not bases:
        print("no valid requests found (fixtures in %s, examples/*.json)" % sl.fixtures_dir())
        print("0 passed, 1 failed")
        return 1
    bad_bases = [name for name, doc in bases if not schemas.is_valid(sl.REQUEST, doc)]
    if bad_bases:
        print("these starting requests break the schema themselves (run check_schemas.py): %s" % bad_bases)
    bases = [(n, d) for n, d in bases if n not in bad_bases]
    mutants = build_mutants(bases, args.seed, args.per_base, enums)
    if args.only:
        mutants = [m for m in mutants if m.id in set(args.only)]
    for m in mutants:
        m.schema_ok, m.schema_why = schema_verdict(schemas, m)
    n_valid = sum(1 for m in mutants if m.schema_ok)
    print("%d mutants of %d requests (seed %d): the schema accepts %d, rejects %d"
          % (len(mutants), len(bases), args.seed, n_valid, len(mutants) - n_valid))
    if args.list:
        for m in mutants:
            print("#%d %s %s: %s%s" % (m.id, "valid  " if m.schema_ok else "invalid", m.base, m.what,
                                       "" if m.schema_ok else "  [%s]" % m.schema_why))
        return 0

    daemon = None
    try:
        if args.start:
            try:
                daemon = Daemon(args.start)
            except (OSError, RuntimeError) as e:
                print("cannot start %s: %s" % (args.start, e))
                print("0 passed, 1 failed")
                return 1
            base_url = "http://127.0.0.1:%d" % daemon.port
            print("started %s on port %d" % (args.start, daemon.port))
        else:
            base_url = args.url.rstrip("/")
        if not wait_ready(base_url, 15):
            print("0 passed, 1 failed")
            return 1
        t0 = time.time()
        for m in mutants:
            ask_daemon(base_url, m, args.timeout)
        batch_problems = run_batches(base_url, mutants, args.batch, args.timeout) if args.batch > 0 else []
        elapsed = time.time() - t0
    finally:
        if daemon is not None:
            daemon.stop()

    if args.dump:
        out = pathlib.Path(args.dump)
        out.mkdir(parents=True, exist_ok=True)
        for m in mutants:
            if m.body is not None:
                (out / ("%04d.json" % m.id)).write_text(json.dumps(m.body, indent=1))

    passed = failed = 0
    shown = 0
    tally = collections.Counter()
    for m in mutants:
        why = judge(m, schemas) or judge_batch(m, schemas)
        verdict = "ok" if m.status == 200 else "%s %s" % (m.status, m.code)
        tally[("valid" if m.schema_ok else "invalid", verdict)] += 1
        if why is None:
            passed += 1
            continue
        failed += 1
        if shown < args.show:
            shown += 1
            print("DISAGREE #%d %s  %s" % (m.id, m.base, m.what))
            print("    schema: %s%s" % ("valid" if m.schema_ok else "invalid", "" if m.schema_ok else " — " + m.schema_why))
            print("    daemon: %s" % why)
    for p in batch_problems:
        failed += 1
        print("DISAGREE %s" % p)
    if shown < failed - len(batch_problems):
        print("... %d more disagreements (use --show)" % (failed - len(batch_problems) - shown))

    print("verdicts (schema, daemon): " + ", ".join("%s/%s %d" % (k[0], k[1], n) for k, n in sorted(tally.items())))
    print("%d requests in %.1f s; replay one with --seed %d --only ID" % (len(mutants), elapsed, args.seed))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
