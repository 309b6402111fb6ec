"""Shared helpers for the schema tests: locating files, strict JSON, validators.

Works with python-jsonschema 4.10 (Debian's python3-jsonschema: RefResolver)
and with 4.18+ (the `referencing` registry); Draft202012Validator in both.
"""

import copy
import json
import math
import os
import pathlib

import jsonschema
from jsonschema import Draft202012Validator

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
SCHEMAS = REPO / "schemas"
EXAMPLES = REPO / "examples"

SCHEMA_FILES = ("request.schema.json", "response.schema.json", "batch-request.schema.json")
OPENAPI_FILE = "openapi.json"


def shared_dir():
    """shared/ lies beside the repository (CI clones the repo elsewhere with
    shared/ next to it); GAUSSRX_SHARED overrides."""
    env = os.environ.get("GAUSSRX_SHARED")
    if env:
        return pathlib.Path(env)
    return REPO.parent / "shared"


def fixtures_dir():
    return shared_dir() / "fixtures"


# ---------------------------------------------------------------- strict JSON

class StrictJSONError(ValueError):
    pass


def _reject_constant(name):
    raise StrictJSONError("not JSON: %s" % name)


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise StrictJSONError("duplicate key %r" % k)
        out[k] = v
    return out


def loads_strict(text):
    """json.loads that rejects NaN/Infinity (not JSON) and duplicate keys.
    Numbers that overflow a double come back as ±inf and are left to the
    schema (its finite-number bounds reject them)."""
    if isinstance(text, bytes):
        text = text.decode("utf-8")
    return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicates)


def load_strict(path):
    with open(path, "rb") as f:
        return loads_strict(f.read())


def has_nonfinite(obj):
    if isinstance(obj, float):
        return not math.isfinite(obj)
    if isinstance(obj, dict):
        return any(has_nonfinite(v) for v in obj.values())
    if isinstance(obj, list):
        return any(has_nonfinite(v) for v in obj)
    return False


# ---------------------------------------------------------------- validators

try:  # jsonschema >= 4.18
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012
    _HAVE_REFERENCING = True
except ImportError:  # Debian's 4.10
    _HAVE_REFERENCING = False


def _version():
    try:
        from importlib.metadata import version
        return version("jsonschema")
    except Exception:  # pragma: no cover
        return getattr(jsonschema, "__version__", "?")


JSONSCHEMA_VERSION = _version()


class Schemas:
    """The project's schema files, loaded with $id set to their file URI so
    that relative $refs ("request.schema.json", "response.schema.json#/$defs/x")
    resolve between them, exactly as they would beside each other on a server."""

    def __init__(self, directory=SCHEMAS, files=SCHEMA_FILES, transform=None):
        self.directory = pathlib.Path(directory).resolve()
        self.raw = {}      # file name -> document as written
        self.docs = {}     # file URI -> document with $id
        self.uri = {}      # file name -> file URI
        for name in files:
            path = self.directory / name
            doc = load_strict(path)
            self.raw[name] = doc
            uri = path.as_uri()
            self.uri[name] = uri
            with_id = copy.deepcopy(doc)
            if transform is not None:
                with_id = transform(with_id)
            with_id["$id"] = uri
            self.docs[uri] = with_id
        if _HAVE_REFERENCING:
            self._registry = Registry().with_resources(
                (uri, Resource.from_contents(doc, default_specification=DRAFT202012))
                for uri, doc in self.docs.items())
        self._cache = {}

    def validator(self, ref):
        """A validator for `ref`: a file name, optionally with a fragment
        ("response.schema.json#/$defs/solution"), or an absolute URI."""
        target = self.absolute(ref)
        v = self._cache.get(target)
        if v is None:
            schema = {"$ref": target}
            if _HAVE_REFERENCING:
                v = Draft202012Validator(schema, registry=self._registry)
            else:
                resolver = jsonschema.RefResolver(base_uri="", referrer=schema, store=self.docs)
                v = Draft202012Validator(schema, resolver=resolver)
            self._cache[target] = v
        return v

    def absolute(self, ref, base=None):
        from urllib.parse import urljoin
        if base is None:
            base = self.directory.as_uri() + "/"
        return urljoin(base, ref)

    def resolve(self, uri):
        """The subschema an absolute URI (with optional #/json/pointer) names;
        KeyError if it names nothing."""
        from urllib.parse import urldefrag, unquote
        url, frag = urldefrag(uri)
        if url not in self.docs:
            raise KeyError("no schema file %s" % url)
        node = self.docs[url]
        if frag:
            if not frag.startswith("/"):
                raise KeyError("fragment %r is not a JSON pointer" % frag)
            for part in frag[1:].split("/"):
                part = unquote(part).replace("~1", "/").replace("~0", "~")
                if isinstance(node, list):
                    node = node[int(part)]
                elif isinstance(node, dict) and part in node:
                    node = node[part]
                else:
                    raise KeyError("%s: no %r" % (uri, part))
        return node

    def errors(self, ref, instance):
        return sorted(self.validator(ref).iter_errors(instance), key=lambda e: list(e.absolute_path))

    def is_valid(self, ref, instance):
        return self.validator(ref).is_valid(instance)


REQUEST = "request.schema.json"
BATCH_REQUEST = "batch-request.schema.json"
RESPONSE = "response.schema.json"
SOLUTION = "response.schema.json#/$defs/solution"
ERROR = "response.schema.json#/$defs/error"
BATCH_RESPONSE = "response.schema.json#/$defs/batch_response"


def drop_required(schema):
    """A copy of a schema with every `required` removed (for trimmed documents)."""
    if isinstance(schema, dict):
        return {k: (v if k in ("not", "if") else drop_required(v))
                for k, v in schema.items() if k != "required"}
    if isinstance(schema, list):
        return [drop_required(v) for v in schema]
    return schema


def pointer(path):
    """RFC 6901 pointer of a path (sequence of keys/indices)."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in path)


def describe(err):
    return "%s: %s" % (pointer(err.absolute_path) or "/", err.message[:200])


def request_documents():
    """(label, document) of every valid request we know: the shared fixtures
    and examples/*.json (a file holding {"cases": [...]} gives each case)."""
    out = []
    for path in sorted(fixtures_dir().glob("*.request.json")):
        out.append(("fixtures/" + path.name, load_strict(path)))
    for path in sorted(EXAMPLES.glob("*.json")) if EXAMPLES.is_dir() else []:
        doc = load_strict(path)
        if isinstance(doc, dict) and "cases" in doc and "carrier" not in doc:
            for i, case in enumerate(doc["cases"]):
                out.append(("examples/%s#/cases/%d" % (path.name, i), case))
        else:
            out.append(("examples/" + path.name, doc))
    return out


# ---------------------------------------------------------------- JSON pointer edits

def parse_pointer(ptr):
    if ptr == "":
        return []
    if not ptr.startswith("/"):
        raise ValueError("bad pointer %r" % ptr)
    return [p.replace("~1", "/").replace("~0", "~") for p in ptr[1:].split("/")]


def _step(node, part):
    if isinstance(node, list):
        return node[int(part)]
    return node[part]


def get_ptr(doc, ptr):
    node = doc
    for part in parse_pointer(ptr):
        node = _step(node, part)
    return node


def set_ptr(doc, ptr, value):
    """A copy of doc with the value at ptr replaced (or added: the last part
    may be a new key, or "-" to append to an array)."""
    doc = copy.deepcopy(doc)
    parts = parse_pointer(ptr)
    if not parts:
        return copy.deepcopy(value)
    node = doc
    for part in parts[:-1]:
        node = _step(node, part)
    last = parts[-1]
    if isinstance(node, list):
        if last == "-":
            node.append(copy.deepcopy(value))
        else:
            node[int(last)] = copy.deepcopy(value)
    else:
        node[last] = copy.deepcopy(value)
    return doc


def del_ptr(doc, ptr):
    doc = copy.deepcopy(doc)
    parts = parse_pointer(ptr)
    node = doc
    for part in parts[:-1]:
        node = _step(node, part)
    if isinstance(node, list):
        del node[int(parts[-1])]
    else:
        del node[parts[-1]]
    return doc


def related(path_a, path_b):
    """True when one path is a prefix of the other."""
    a = [str(p) for p in path_a]
    b = [str(p) for p in path_b]
    n = min(len(a), len(b))
    return a[:n] == b[:n]
