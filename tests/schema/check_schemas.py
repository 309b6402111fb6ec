#!/usr/bin/env python3
"""Checks of schemas/: the schemas are valid JSON Schema 2020-12, their $refs
and examples hold, schemas/openapi.json is sound, every known valid request
(shared fixtures, examples/*.json) is accepted, a catalogue of broken requests
and responses is rejected, and (with --responses DIR) every *.json response
the daemon produced fits response.schema.json.

    python3 tests/schema/check_schemas.py [--responses DIR] [-v]

Last line: "N passed, N failed[, N skipped]"; exit status 1 on any failure.
"""

import argparse
import copy
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import schemalib as sl  # noqa: E402
from jsonschema import Draft202012Validator  # noqa: E402
from jsonschema.exceptions import SchemaError  # noqa: E402


class Runner:
    def __init__(self, verbose=False):
        self.passed = 0
        self.failed = 0
        self.skipped = 0
        self.verbose = verbose

    def ok(self, name):
        self.passed += 1
        if self.verbose:
            print("ok    %s" % name)

    def fail(self, name, why):
        self.failed += 1
        print("FAIL  %s\n      %s" % (name, str(why).replace("\n", "\n      ")))

    def skip(self, name, why):
        self.skipped += 1
        print("skip  %s (%s)" % (name, why))

    def check(self, name, cond, why=""):
        if cond:
            self.ok(name)
        else:
            self.fail(name, why)
        return cond

    def summary(self):
        line = "%d passed, %d failed" % (self.passed, self.failed)
        if self.skipped:
            line += ", %d skipped" % self.skipped
        print(line)
        return 1 if self.failed else 0


# ---------------------------------------------------------------- walking schemas

# Keywords whose value is a schema, a list of schemas, or a map of schemas.
_SCHEMA_ONE = {"items", "not", "if", "then", "else", "contains", "additionalProperties",
               "unevaluatedProperties", "unevaluatedItems", "propertyNames", "contentSchema"}
_SCHEMA_LIST = {"allOf", "anyOf", "oneOf", "prefixItems"}
_SCHEMA_MAP = {"properties", "patternProperties", "$defs", "dependentSchemas"}


def subschemas(schema, path=()):
    """Yield (json path, schema object) of every schema inside `schema`."""
    if not isinstance(schema, dict):
        return
    yield path, schema
    for k, v in schema.items():
        if k in _SCHEMA_ONE and isinstance(v, dict):
            yield from subschemas(v, path + (k,))
        elif k in _SCHEMA_LIST and isinstance(v, list):
            for i, s in enumerate(v):
                yield from subschemas(s, path + (k, i))
        elif k in _SCHEMA_MAP and isinstance(v, dict):
            for name, s in v.items():
                yield from subschemas(s, path + (k, name))


def all_refs(node, path=()):
    """Every "$ref" string anywhere in a JSON document, with its path."""
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "$ref" and isinstance(v, str):
                yield path, v
            else:
                yield from all_refs(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from all_refs(v, path + (i,))


def effective_description(schemas, file_name, schema):
    """A schema's own description, else that of the schema its $ref names."""
    seen = 0
    while isinstance(schema, dict) and seen < 10:
        if "description" in schema:
            return schema["description"]
        ref = schema.get("$ref")
        if not ref:
            return None
        schema = schemas.resolve(schemas.absolute(ref, schemas.uri[file_name]))
        seen += 1
    return None


def refs_to(schemas, file_name, schema, targets):
    """Does this schema (through $refs) stand for one of the target $defs?"""
    seen = 0
    while isinstance(schema, dict) and seen < 10:
        ref = schema.get("$ref")
        if not ref:
            return False
        if any(ref.endswith("/$defs/" + t) for t in targets):
            return True
        schema = schemas.resolve(schemas.absolute(ref, schemas.uri[file_name]))
        seen += 1
    return False


CONSTRAINT_KEYWORDS = {"if", "then", "else", "not", "anyOf", "allOf", "oneOf"}


def is_container(schemas, file_name, schema):
    """An object, or an array of objects: a field that groups others and so
    has no unit of its own."""
    seen = 0
    while isinstance(schema, dict) and "$ref" in schema and "type" not in schema and seen < 10:
        schema = schemas.resolve(schemas.absolute(schema["$ref"], schemas.uri[file_name]))
        seen += 1
    if not isinstance(schema, dict):
        return False
    if schema.get("type") == "object":
        return True
    if schema.get("type") == "array":
        return is_container(schemas, file_name, schema.get("items", {}))
    return False


UNIT = re.compile(r"\((?:[^()]*\b)?(kg|m|m/s|m/s²|rad|rad/s|rad/s²|N|N·m|kg·m²|kg·m²/s⁴|"
                  r"dimensionless|no unit|count|count, no unit)\b[^()]*\)|no physical quantities|"
                  r"\(no unit\)|\(dimensionless")
VECTORISH = ("vector3", "matrix3", "inertia", "direction_list", "orientation")


# ---------------------------------------------------------------- schema checks

def check_meta(r, schemas):
    for name in sl.SCHEMA_FILES:
        raw = schemas.raw[name]
        r.check("%s declares JSON Schema 2020-12" % name,
                raw.get("$schema") == "https://json-schema.org/draft/2020-12/schema",
                "$schema is %r" % raw.get("$schema"))
        try:
            Draft202012Validator.check_schema(raw)
            r.ok("%s is a valid JSON Schema (check_schema)" % name)
        except SchemaError as e:
            r.fail("%s is a valid JSON Schema (check_schema)" % name, e.message)


def check_refs(r, schemas, openapi):
    for name in sl.SCHEMA_FILES:
        bad = []
        refs = list(all_refs(schemas.raw[name]))
        for path, ref in refs:
            try:
                schemas.resolve(schemas.absolute(ref, schemas.uri[name]))
            except (KeyError, ValueError, IndexError) as e:
                bad.append("%s -> %s: %s" % (sl.pointer(path), ref, e))
        r.check("%s: all %d $refs resolve" % (name, len(refs)), not bad, "\n".join(bad))
    if openapi is None:
        return
    bad = []
    refs = list(all_refs(openapi))
    base = (schemas.directory / sl.OPENAPI_FILE).as_uri()
    for path, ref in refs:
        try:
            if ref.startswith("#"):
                sl.get_ptr(openapi, ref[1:])
            else:
                schemas.resolve(schemas.absolute(ref, base))
        except (KeyError, ValueError, IndexError) as e:
            bad.append("%s -> %s: %s" % (sl.pointer(path), ref, e))
    r.check("openapi.json: all %d $refs resolve" % len(refs), not bad, "\n".join(bad))


def check_descriptions(r, schemas):
    """Every field is described; in the request, the description names a unit
    (or says there is none) and, for vectors and matrices, the axes."""
    for name in (sl.REQUEST, sl.RESPONSE, sl.BATCH_REQUEST):
        missing, no_unit, no_frame = [], [], []
        n = 0
        for path, sch in subschemas(schemas.raw[name]):
            if CONSTRAINT_KEYWORDS.intersection(str(p) for p in path):
                continue  # properties inside if/then/anyOf/... constrain fields, they define none
            for prop, psch in (sch.get("properties") or {}).items():
                n += 1
                where = sl.pointer(path + ("properties", prop))
                desc = effective_description(schemas, name, psch)
                if not desc:
                    missing.append(where)
                    continue
                if name != sl.REQUEST:
                    continue
                if not is_container(schemas, name, psch) and not UNIT.search(desc):
                    no_unit.append("%s: %s" % (where, desc[:90]))
                if refs_to(schemas, name, psch, VECTORISH) and "axes" not in desc:
                    no_frame.append("%s: %s" % (where, desc[:90]))
        r.check("%s: all %d fields have a description" % (name, n), not missing, "\n".join(missing))
        if name == sl.REQUEST:
            r.check("%s: every field's description states its unit" % name, not no_unit, "\n".join(no_unit))
            r.check("%s: every vector/matrix field's description states its frame" % name,
                    not no_frame, "\n".join(no_frame))


def check_embedded_examples(r, schemas):
    """`examples` and `default` inside the schemas fit the schema they sit in."""
    for name in sl.SCHEMA_FILES:
        for path, sch in subschemas(schemas.raw[name]):
            ref = name + "#" + sl.pointer(path)
            for key in ("examples", "default"):
                if key not in sch:
                    continue
                values = sch[key] if key == "examples" else [sch[key]]
                for i, value in enumerate(values):
                    errs = schemas.errors(ref, value)
                    r.check("%s %s[%d] fits its schema" % (ref, key, i) if key == "examples"
                            else "%s default fits its schema" % ref,
                            not errs, "\n".join(sl.describe(e) for e in errs[:5]))


def check_openapi(r, schemas, openapi):
    if openapi is None:
        r.fail("openapi.json loads", "missing or not JSON")
        return
    r.check("openapi.json declares OpenAPI 3.1", str(openapi.get("openapi", "")).startswith("3.1."),
            "openapi is %r" % openapi.get("openapi"))
    try:
        from openapi_spec_validator import validate as oas_validate
    except ImportError:
        oas_validate = None
    if oas_validate is None:
        r.skip("openapi.json passes openapi-spec-validator", "openapi_spec_validator not installed")
    else:
        try:
            try:
                oas_validate(openapi, base_uri=(schemas.directory / sl.OPENAPI_FILE).as_uri())
            except TypeError:
                oas_validate(openapi)
            r.ok("openapi.json passes openapi-spec-validator")
        except Exception as e:  # the validator's own exception types vary by version
            r.fail("openapi.json passes openapi-spec-validator", str(e)[:600])

    want = {"/v1/solve": "post", "/v1/solve/batch": "post", "/v1/schema/request": "get",
            "/v1/schema/response": "get", "/openapi.json": "get", "/healthz": "get",
            "/metrics": "get", "/": "get"}
    paths = openapi.get("paths", {})
    for p, method in want.items():
        r.check("openapi.json describes %s %s" % (method.upper(), p), method in paths.get(p, {}),
                "missing")

    def deref(obj):
        while isinstance(obj, dict) and "$ref" in obj and obj["$ref"].startswith("#"):
            obj = sl.get_ptr(openapi, obj["$ref"][1:])
        return obj

    statuses = set()
    for p, item in paths.items():
        for method, op in item.items():
            if not isinstance(op, dict) or "responses" not in op:
                continue
            statuses.update(op["responses"].keys())
    for code in ("200", "400", "404", "405", "413", "415", "422", "503"):
        r.check("openapi.json documents HTTP %s" % code, code in statuses, "no operation lists it")
    for p in ("/v1/solve", "/v1/solve/batch"):
        op = paths.get(p, {}).get("post", {})
        codes = set(op.get("responses", {}))
        need = {"200", "400", "413", "415", "422", "503"}
        r.check("openapi.json: POST %s lists %s" % (p, ", ".join(sorted(need))), need <= codes,
                "missing %s" % sorted(need - codes))
    # refs to the schema files, by relative path
    body = paths.get("/v1/solve", {}).get("post", {}).get("requestBody", {})
    r.check("openapi.json: POST /v1/solve body is $ref request.schema.json",
            deref(body).get("content", {}).get("application/json", {}).get("schema", {}).get("$ref")
            == "request.schema.json", "not a relative $ref to request.schema.json")
    # every media-type example fits its schema
    base = (schemas.directory / sl.OPENAPI_FILE).as_uri()
    n_examples = 0
    for path, node in walk_media_types(openapi):
        node = deref(node)
        schema = node.get("schema")
        if schema is None:
            continue
        examples = []
        if "example" in node:
            examples.append(("example", node["example"]))
        for k, e in (node.get("examples") or {}).items():
            e = deref(e)
            if "value" in e:
                examples.append((k, e["value"]))
        for k, value in examples:
            n_examples += 1
            label = "openapi.json %s example %r fits its schema" % (path, k)
            if "$ref" in schema and not schema["$ref"].startswith("#") and len(schema) == 1:
                errs = schemas.errors(schemas.absolute(schema["$ref"], base), value)
                msgs = [sl.describe(e) for e in errs[:5]]
            else:
                msgs = [sl.describe(e) for e in Draft202012Validator(schema).iter_errors(value)][:5]
            r.check(label, not msgs, "\n".join(msgs))
    r.check("openapi.json has examples", n_examples >= 10, "only %d" % n_examples)


def walk_media_types(node, path=""):
    if isinstance(node, dict):
        if "content" in node and isinstance(node["content"], dict):
            for mt, m in node["content"].items():
                yield path + "/content/" + mt.replace("/", "~1"), m
        for k, v in node.items():
            if k != "content":
                yield from walk_media_types(v, path + "/" + str(k).replace("~", "~0").replace("/", "~1"))


# ---------------------------------------------------------------- documents

def check_valid_requests(r, schemas):
    fixtures = sorted(sl.fixtures_dir().glob("*.request.json"))
    r.check("shared fixtures found in %s" % sl.fixtures_dir(), len(fixtures) > 0, "none")
    for path in fixtures:
        check_request_file(r, schemas, path, "fixtures/" + path.name)
    if sl.EXAMPLES.is_dir():
        for path in sorted(sl.EXAMPLES.glob("*.json")):
            check_request_file(r, schemas, path, "examples/" + path.name)


def check_request_file(r, schemas, path, label):
    try:
        doc = sl.load_strict(path)
    except (ValueError, OSError) as e:
        r.fail("%s is strict JSON" % label, e)
        return
    ref = sl.REQUEST
    if isinstance(doc, dict) and "cases" in doc and "carrier" not in doc:
        ref = sl.BATCH_REQUEST
    errs = schemas.errors(ref, doc)
    r.check("%s is a valid request%s" % (label, " batch" if ref == sl.BATCH_REQUEST else ""),
            not errs, "\n".join(sl.describe(e) for e in errs[:8]))


def check_expected(r):
    """The trimmed answers in the fixtures keep the response's types and
    enums (fields left out are fine: `required` is dropped for this check)."""
    relaxed = sl.Schemas(transform=sl.drop_required)
    for path in sorted(sl.fixtures_dir().glob("*.expected.json")):
        label = "fixtures/%s fits the solution schema (trimmed)" % path.name
        try:
            doc = sl.load_strict(path)
        except ValueError as e:
            r.fail(label, e)
            continue
        errs = relaxed.errors(sl.SOLUTION, doc)
        r.check(label, not errs, "\n".join(sl.describe(e) for e in errs[:8]))


def fixture(name):
    return sl.load_strict(sl.fixtures_dir() / (name + ".request.json"))


def apply(doc, edits):
    for e in edits:
        if e[0] == "set":
            doc = sl.set_ptr(doc, e[1], e[2])
        elif e[0] == "del":
            doc = sl.del_ptr(doc, e[1])
        else:
            raise ValueError(e)
    return doc


S, D = "set", "del"
L0 = "/loads/0"
J0 = "/loads/0/joint"

# (what, fixture, edits). The first edit's pointer is where the error must be
# reported (at it, above it or below it). Fixtures: rail-slip (prismatic with
# friction, active), one-custom (custom, quaternion), five-mixed (quaternion on
# load 0 revolute; load 1 cylindrical with free_acceleration, matrix
# orientation), release-two-of-four (options.release), one-revolute,
# one-cylindrical, one-planar, default-spin (gravity).
INVALID_REQUESTS = [
    ("document is an array", "rail-slip", [(S, "", [])]),
    ("document is a string", "rail-slip", [(S, "", "carrier")]),
    ("carrier missing", "rail-slip", [(D, "/carrier")]),
    ("carrier a string", "rail-slip", [(S, "/carrier", "aircraft")]),
    ("loads missing", "rail-slip", [(D, "/loads")]),
    ("zero loads", "rail-slip", [(S, "/loads", [])]),
    ("loads is an object", "rail-slip", [(S, "/loads", {})]),
    ("a load is null", "rail-slip", [(S, "/loads/0", None)]),
    ("unknown field gravty", "rail-slip", [(S, "/gravty", [0, 0, -9.81])]),
    ("unknown field in carrier", "rail-slip", [(S, "/carrier/colour", "grey")]),
    ("unknown field in load", "rail-slip", [(S, L0 + "/velocity", [0, 0, 0])]),
    ("misspelt angular_velocity", "rail-slip", [(S, L0 + "/angular_velocty", [0, 0, 0])]),
    ("unknown field in joint", "rail-slip", [(S, J0 + "/damping", 0.1)]),
    ("unknown field in pole", "rail-slip", [(S, J0 + "/pole/world", [0, 0, 0])]),
    ("unknown field in active", "rail-slip", [(S, L0 + "/active/torque", [0, 0, 0])]),
    ("unknown field in free_acceleration", "five-mixed", [(S, "/loads/1/free_acceleration/rotational", [0, 0, 0])]),
    ("unknown field in friction", "rail-slip", [(S, J0 + "/friction/static", 0.2)]),
    ("unknown field in options", "release-two-of-four", [(S, "/options/verbose", True)]),
    ("unknown field in options.friction", "rail-slip", [(S, "/options", {"friction": {"tol": 1e-6}})]),
    ("unknown field in constrained", "one-custom", [(S, J0 + "/constrained/both", [])]),
    ("unknown field beside quaternion", "five-mixed", [(S, L0 + "/orientation/scalar_last", False)]),
    ("$schema field in the request", "rail-slip", [(S, "/$schema", "request.schema.json")]),
    ("mass 0", "rail-slip", [(S, "/carrier/mass", 0)]),
    ("mass 0.0 on a load", "rail-slip", [(S, L0 + "/mass", 0.0)]),
    ("mass negative", "rail-slip", [(S, L0 + "/mass", -900.0)]),
    ("mass a string", "rail-slip", [(S, L0 + "/mass", "900")]),
    ("mass a boolean", "rail-slip", [(S, L0 + "/mass", True)]),
    ("mass null", "rail-slip", [(S, "/carrier/mass", None)]),
    ("mass infinite (1e999 in the text)", "rail-slip", [(S, "/carrier/mass", float("inf"))]),
    ("carrier mass missing", "rail-slip", [(D, "/carrier/mass")]),
    ("load mass missing", "rail-slip", [(D, L0 + "/mass")]),
    ("inertia missing", "rail-slip", [(D, L0 + "/inertia")]),
    ("inertia of 2 numbers", "rail-slip", [(S, L0 + "/inertia", [40.0, 600.0])]),
    ("inertia of 4 numbers", "rail-slip", [(S, L0 + "/inertia", [40.0, 600.0, 600.0, 1.0])]),
    ("inertia of 6 numbers (no packed form)", "rail-slip", [(S, L0 + "/inertia", [40.0, 600.0, 600.0, 0, 0, 0])]),
    ("inertia 3x2", "rail-slip", [(S, L0 + "/inertia", [[1, 0], [0, 1], [0, 0]])]),
    ("inertia 2x3", "rail-slip", [(S, L0 + "/inertia", [[1, 0, 0], [0, 1, 0]])]),
    ("inertia 4x3", "rail-slip", [(S, L0 + "/inertia", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]])]),
    ("inertia entry a string", "five-mixed", [(S, "/carrier/inertia/1/2", "0")]),
    ("inertia entry null", "five-mixed", [(S, L0 + "/inertia/0/0", None)]),
    ("inertia entry a boolean", "rail-slip", [(S, L0 + "/inertia/0", True)]),
    ("inertia mixes a row and numbers", "rail-slip", [(S, L0 + "/inertia", [[40.0, 0, 0], 600.0, 600.0])]),
    ("inertia an object", "rail-slip", [(S, L0 + "/inertia", {"xx": 40.0})]),
    ("angular_velocity of 2", "rail-slip", [(S, "/carrier/angular_velocity", [0.0, 0.05])]),
    ("angular_velocity a string", "rail-slip", [(S, L0 + "/angular_velocity", "0 0.05 0")]),
    ("angular_velocity a number", "rail-slip", [(S, L0 + "/angular_velocity", 0.05)]),
    ("gravity of 4", "default-spin", [(S, "/gravity", [-9.81, 0, 0, 0])]),
    ("gravity an object", "default-spin", [(S, "/gravity", {"x": -9.81})]),
    ("gravity a number", "default-spin", [(S, "/gravity", 9.81)]),
    ("gravity -infinite (-1e999 in the text)", "default-spin", [(S, "/gravity/0", float("-inf"))]),
    ("load name empty", "rail-slip", [(S, L0 + "/name", "")]),
    ("carrier name empty", "rail-slip", [(S, "/carrier/name", "")]),
    ("load name a number", "rail-slip", [(S, L0 + "/name", 7)]),
    ("load name null", "rail-slip", [(S, L0 + "/name", None)]),
    ("load name missing", "rail-slip", [(D, L0 + "/name")]),
    ("both active and free_acceleration (load)", "rail-slip", [(S, L0 + "/free_acceleration", {})]),
    ("both active and free_acceleration (carrier)", "rail-slip",
     [(S, "/carrier/free_acceleration", {"linear": [0, 0, 0]})]),
    ("active.force of 2", "rail-slip", [(S, L0 + "/active/force", [1.0, 2.0])]),
    ("active an array", "rail-slip", [(S, L0 + "/active", [[1, 2, 3], [0, 0, 0]])]),
    ("active.moment null", "rail-slip", [(S, "/carrier/active/moment", None)]),
    ("free_acceleration.linear a string", "five-mixed", [(S, "/loads/1/free_acceleration/linear", "1 2 3")]),
    ("free_acceleration an array", "five-mixed", [(S, "/loads/1/free_acceleration", [[0, 0, 0], [0, 0, 0]])]),
    ("free_acceleration named like active", "five-mixed", [(S, "/loads/1/free_acceleration", {"force": [0, 0, 0]})]),
    ("orientation 2x3", "five-mixed", [(S, "/loads/1/orientation", [[1, 0, 0], [0, 1, 0]])]),
    ("orientation of 9 numbers", "five-mixed", [(S, "/loads/1/orientation", [1, 0, 0, 0, 1, 0, 0, 0, 1])]),
    ("orientation a string", "five-mixed", [(S, "/loads/1/orientation", "identity")]),
    ("orientation as {matrix: ...}", "five-mixed",
     [(S, "/loads/1/orientation", {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})]),
    ("quaternion of 3", "five-mixed", [(S, L0 + "/orientation/quaternion", [0.0, 0.0, 1.0])]),
    ("quaternion of 5", "five-mixed", [(S, L0 + "/orientation/quaternion", [1.0, 0, 0, 0, 0])]),
    ("quaternion object empty", "five-mixed", [(S, L0 + "/orientation", {})]),
    ("quaternion entry a string", "five-mixed", [(S, L0 + "/orientation/quaternion/0", "1")]),
    ("quaternion as an object", "five-mixed", [(S, L0 + "/orientation/quaternion", {"w": 1, "x": 0, "y": 0, "z": 0})]),
    ("joint missing", "rail-slip", [(D, J0)]),
    ("joint a string", "rail-slip", [(S, J0, "prismatic")]),
    ("joint type missing", "rail-slip", [(D, J0 + "/type")]),
    ("joint type unknown (ball)", "rail-slip", [(S, J0 + "/type", "ball")]),
    ("joint type capitalised", "one-revolute", [(S, J0 + "/type", "Revolute")]),
    ("joint type a number", "rail-slip", [(S, J0 + "/type", 3)]),
    ("joint type empty", "rail-slip", [(S, J0 + "/type", "")]),
    ("pole missing", "rail-slip", [(D, J0 + "/pole")]),
    ("pole.load missing", "rail-slip", [(D, J0 + "/pole/load")]),
    ("pole.carrier missing", "rail-slip", [(D, J0 + "/pole/carrier")]),
    ("pole.carrier of 2", "rail-slip", [(S, J0 + "/pole/carrier", [1.0, 0.0])]),
    ("pole.carrier infinite", "rail-slip", [(S, J0 + "/pole/carrier/2", float("inf"))]),
    ("pole an array", "rail-slip", [(S, J0 + "/pole", [[0, 0, 0.3], [1, 0, -1.2]])]),
    ("revolute without axis", "one-revolute", [(D, J0 + "/axis")]),
    ("prismatic without axis", "rail-slip", [(D, J0 + "/axis")]),
    ("cylindrical without axis", "one-cylindrical", [(D, J0 + "/axis")]),
    ("planar without axis", "one-planar", [(D, J0 + "/axis")]),
    ("spherical turned revolute without axis", "default-spin", [(S, J0 + "/type", "revolute")]),
    ("axis of 2", "rail-slip", [(S, J0 + "/axis", [1.0, 0.0])]),
    ("axis null", "rail-slip", [(S, J0 + "/axis", None)]),
    ("axis a string", "rail-slip", [(S, J0 + "/axis", "x")]),
    ("custom without constrained", "one-custom", [(D, J0 + "/constrained")]),
    ("constrained on a prismatic joint", "rail-slip",
     [(S, J0 + "/constrained", {"translation": [[0, 0, 1]]})]),
    ("custom turned fixed keeps constrained", "one-custom", [(S, J0 + "/type", "fixed")]),
    ("constrained with no direction", "one-custom", [(S, J0 + "/constrained", {"translation": [], "rotation": []})]),
    ("constrained empty object", "one-custom", [(S, J0 + "/constrained", {})]),
    ("constrained an array of directions", "one-custom", [(S, J0 + "/constrained", [[1, 0, 0]])]),
    ("constrained.translation of 4 directions", "one-custom",
     [(S, J0 + "/constrained/translation", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]])]),
    ("constrained.rotation direction of 2", "one-custom", [(S, J0 + "/constrained/rotation/0", [1.0, 0.0])]),
    ("constrained.translation a vector, not a list", "one-custom", [(S, J0 + "/constrained/translation", [1.0, 0.0, 0.0])]),
    ("constrained.rotation null", "one-custom", [(S, J0 + "/constrained/rotation", None)]),
    ("relative_velocity of 2", "rail-slip", [(S, J0 + "/relative_velocity", [-1.5, 0.0])]),
    ("relative_velocity a number", "rail-slip", [(S, J0 + "/relative_velocity", -1.5)]),
    ("friction coefficient negative", "rail-slip", [(S, J0 + "/friction/coefficient", -0.15)]),
    ("friction radius negative", "rail-slip", [(S, J0 + "/friction/radius", -0.1)]),
    ("friction coefficient missing", "rail-slip", [(S, J0 + "/friction", {"radius": 0.1})]),
    ("friction coefficient a string", "rail-slip", [(S, J0 + "/friction/coefficient", "0.15")]),
    ("friction coefficient infinite", "rail-slip", [(S, J0 + "/friction/coefficient", float("inf"))]),
    ("friction radius a string", "rail-slip", [(S, J0 + "/friction/radius", "0")]),
    ("friction a number", "rail-slip", [(S, J0 + "/friction", 0.15)]),
    ("options an array", "rail-slip", [(S, "/options", [])]),
    ("options.friction a number", "rail-slip", [(S, "/options", {"friction": 1e-10})]),
    ("tolerance 0", "rail-slip", [(S, "/options", {"friction": {"tolerance": 0}})]),
    ("tolerance negative", "rail-slip", [(S, "/options", {"friction": {"tolerance": -1e-10}})]),
    ("tolerance a string", "rail-slip", [(S, "/options", {"friction": {"tolerance": "1e-10"}})]),
    ("tolerance infinite", "rail-slip", [(S, "/options", {"friction": {"tolerance": float("inf")}})]),
    ("max_iterations 0", "rail-slip", [(S, "/options", {"friction": {"max_iterations": 0}})]),
    ("max_iterations 10001", "rail-slip", [(S, "/options", {"friction": {"max_iterations": 10001}})]),
    ("max_iterations negative", "rail-slip", [(S, "/options", {"friction": {"max_iterations": -5}})]),
    ("max_iterations 1.5", "rail-slip", [(S, "/options", {"friction": {"max_iterations": 1.5}})]),
    ("max_iterations a string", "rail-slip", [(S, "/options", {"friction": {"max_iterations": "100"}})]),
    ("max_iterations a boolean", "rail-slip", [(S, "/options", {"friction": {"max_iterations": True}})]),
    ("method unknown", "rail-slip", [(S, "/options", {"friction": {"method": "anderson"}})]),
    ("method with a dash", "rail-slip", [(S, "/options", {"friction": {"method": "fixed-point"}})]),
    ("solver unknown", "rail-slip", [(S, "/options", {"solver": "lapack"})]),
    ("solver capitalised", "rail-slip", [(S, "/options", {"solver": "Dense"})]),
    ("release empty list", "release-two-of-four", [(S, "/options/release", [])]),
    ("release duplicate names", "release-two-of-four", [(S, "/options/release", ["load-1", "load-1"])]),
    ("release a string other than all", "release-two-of-four", [(S, "/options/release", "none")]),
    ("release ALL", "release-two-of-four", [(S, "/options/release", "ALL")]),
    ("release an empty name", "release-two-of-four", [(S, "/options/release", [""])]),
    ("release a number in the list", "release-two-of-four", [(S, "/options/release", ["load-1", 3])]),
    ("release true", "release-two-of-four", [(S, "/options/release", True)]),
    ("release null", "release-two-of-four", [(S, "/options/release", None)]),
    ("release a bare name", "release-two-of-four", [(S, "/options/release", "load-1")]),
    ("include_matrix a string", "rail-slip", [(S, "/options", {"include_matrix": "yes"})]),
    ("include_matrix 1", "rail-slip", [(S, "/options", {"include_matrix": 1})]),
    ("threads 0", "rail-slip", [(S, "/options", {"threads": 0})]),
    ("threads 65", "rail-slip", [(S, "/options", {"threads": 65})]),
    ("threads 2.5", "rail-slip", [(S, "/options", {"threads": 2.5})]),
    ("threads a word other than auto", "rail-slip", [(S, "/options", {"threads": "all"})]),
    ("threads as a string", "rail-slip", [(S, "/options", {"threads": "2"})]),
]

# Requests the schema must accept (physics aside): the optional and
# alternative forms of request-format.md.
VALID_REQUESTS = [
    ("carrier without name", "rail-slip", [(D, "/carrier/name")]),
    ("carrier with neither active nor free_acceleration", "rail-slip", [(D, "/carrier/active")]),
    ("carrier by free_acceleration", "rail-slip",
     [(D, "/carrier/active"), (S, "/carrier/free_acceleration", {"linear": [1.0, 0, 0]})]),
    ("load without angular_velocity", "rail-slip", [(D, L0 + "/angular_velocity")]),
    ("active with force only", "rail-slip", [(D, L0 + "/active/moment")]),
    ("active empty", "rail-slip", [(S, L0 + "/active", {})]),
    ("free_acceleration empty", "five-mixed", [(S, "/loads/1/free_acceleration", {})]),
    ("inertia as a full matrix", "rail-slip",
     [(S, L0 + "/inertia", [[40.0, 0, 0], [0, 600.0, 0], [0, 0, 600.0]])]),
    ("inertia as integers", "rail-slip", [(S, L0 + "/inertia", [40, 600, 600])]),
    ("orientation left out", "five-mixed", [(D, "/loads/1/orientation"), (D, "/loads/1/angular_velocity")]),
    ("orientation by identity quaternion", "five-mixed",
     [(S, "/loads/1/orientation", {"quaternion": [1, 0, 0, 0]}), (D, "/loads/1/angular_velocity")]),
    ("gravity left out", "default-spin", [(D, "/gravity")]),
    ("friction without radius", "rail-slip", [(D, J0 + "/friction/radius")]),
    ("friction coefficient 0", "rail-slip", [(S, J0 + "/friction/coefficient", 0)]),
    ("relative_velocity left out", "rail-slip", [(D, J0 + "/relative_velocity")]),
    ("custom with translation only", "one-custom", [(D, J0 + "/constrained/rotation")]),
    ("custom with rotation only", "one-custom", [(D, J0 + "/constrained/translation")]),
    ("custom with 3 + 3 directions", "one-custom",
     [(S, J0 + "/constrained", {"translation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}),
      (D, J0 + "/relative_velocity"), (D, L0 + "/angular_velocity")]),
    ("custom with an empty rotation list", "one-custom", [(S, J0 + "/constrained/rotation", [])]),
    ("prismatic turned fixed keeps its axis", "rail-slip",
     [(S, J0 + "/type", "fixed"), (D, J0 + "/relative_velocity")]),
    ("an axis on a spherical joint", "default-spin", [(S, J0 + "/axis", [1.0, 0.0, 0.0])]),
    ("options empty", "rail-slip", [(S, "/options", {})]),
    ("every option", "rail-slip",
     [(S, "/options", {"friction": {"tolerance": 1e-6, "max_iterations": 10000, "method": "fixed_point"},
                       "solver": "structured", "release": "all", "include_matrix": True, "threads": 2})]),
    ("max_iterations 1", "rail-slip", [(S, "/options", {"friction": {"max_iterations": 1}})]),
    ("max_iterations 100.0 (an integer in JSON Schema)", "rail-slip",
     [(S, "/options", {"friction": {"max_iterations": 100.0}})]),
    ("tolerance tiny", "rail-slip", [(S, "/options", {"friction": {"tolerance": 5e-324}})]),
    ("solver dense", "rail-slip", [(S, "/options", {"solver": "dense"})]),
    ("release all", "release-two-of-four", [(S, "/options/release", "all")]),
    ("release one name", "release-two-of-four", [(S, "/options/release", ["load-0"])]),
    ("include_matrix false", "rail-slip", [(S, "/options", {"include_matrix": False})]),
    ("threads 1", "rail-slip", [(S, "/options", {"threads": 1})]),
    ("threads 64", "rail-slip", [(S, "/options", {"threads": 64})]),
    ("threads 2.0 (an integer in JSON Schema)", "rail-slip", [(S, "/options", {"threads": 2.0})]),
    ("threads auto", "rail-slip", [(S, "/options", {"threads": "auto"})]),
    ("a second load", "rail-slip", [(S, "/loads/-", {"name": "store-2", "mass": 10, "inertia": [1, 1, 1],
                                                     "joint": {"type": "fixed", "pole": {"load": [0, 0, 0], "carrier": [2, 0, 0]}}})]),
]


def check_request_catalogue(r, schemas):
    cache = {}
    for what, base, edits in INVALID_REQUESTS:
        label = "rejects: %s (%s)" % (what, base)
        doc = cache.get(base) or cache.setdefault(base, fixture(base))
        try:
            mutant = apply(doc, edits)
        except (KeyError, IndexError, TypeError) as e:
            r.fail(label, "catalogue entry does not apply: %r" % e)
            continue
        errs = schemas.errors(sl.REQUEST, mutant)
        if not errs:
            r.fail(label, "accepted")
            continue
        where = sl.parse_pointer(edits[0][1])
        astray = [e for e in errs if not sl.related(list(e.absolute_path), where)]
        r.check(label, not astray,
                "rejected, but for something else:\n" + "\n".join(sl.describe(e) for e in astray[:5]))
    for what, base, edits in VALID_REQUESTS:
        label = "accepts: %s (%s)" % (what, base)
        doc = cache.get(base) or cache.setdefault(base, fixture(base))
        mutant = apply(doc, edits)
        errs = schemas.errors(sl.REQUEST, mutant)
        r.check(label, not errs, "\n".join(sl.describe(e) for e in errs[:5]))
    # raw text the strict reader must refuse before any schema (not JSON)
    for what, text in [("NaN", '{"carrier": {"mass": NaN}}'), ("Infinity", '{"gravity": [0, 0, Infinity]}'),
                       ("duplicate key", '{"carrier": {"mass": 1, "mass": 2}}')]:
        try:
            sl.loads_strict(text)
            r.fail("refuses non-JSON: %s" % what, "parsed")
        except ValueError:
            r.ok("refuses non-JSON: %s" % what)


def check_batch_request(r, schemas):
    docs = [d for _, d in sl.request_documents()]
    errs = schemas.errors(sl.BATCH_REQUEST, {"cases": docs})
    r.check("batch of every fixture and example is valid", not errs,
            "\n".join(sl.describe(e) for e in errs[:5]))
    r.check("empty batch is valid", schemas.is_valid(sl.BATCH_REQUEST, {"cases": []}))
    for what, doc in [("batch without cases", {}), ("batch cases an object", {"cases": {}}),
                      ("batch with unknown field", {"cases": [], "parallel": True}),
                      ("batch as a bare list", docs[:1]),
                      ("batch with a broken case", {"cases": [docs[0], {"carrier": {}}]})]:
        r.check("batch rejects: %s" % what, not schemas.is_valid(sl.BATCH_REQUEST, doc), "accepted")


# ---------------------------------------------------------------- responses

def check_response_catalogue(r, schemas):
    sol = copy.deepcopy(schemas.raw[sl.RESPONSE]["examples"][0])
    err = {"status": "error", "error": {"code": "invalid_request", "message": "unknown field 'gravty'",
                                        "pointer": "/gravty", "line": None, "column": None}}
    j0 = "/joints/0"
    h1 = "/friction/history/1"
    invalid = [
        ("status OK", sol, [(S, "/status", "OK")]),
        ("status missing", sol, [(D, "/status")]),
        ("joints missing", sol, [(D, "/joints")]),
        ("accelerations missing", sol, [(D, "/accelerations")]),
        ("least_constraint missing", sol, [(D, "/least_constraint")]),
        ("friction missing", sol, [(D, "/friction")]),
        ("warnings missing", sol, [(D, "/warnings")]),
        ("diagnostics missing", sol, [(D, "/diagnostics")]),
        ("joint force_load_axes missing", sol, [(D, j0 + "/force_load_axes")]),
        ("joint force of 2", sol, [(S, j0 + "/force", [1.0, 2.0])]),
        ("joint force infinite", sol, [(S, j0 + "/force/0", float("inf"))]),
        ("joint type unknown", sol, [(S, j0 + "/type", "ball")]),
        ("joint friction state unknown", sol, [(S, j0 + "/friction/state", "sliding")]),
        ("joint friction turn missing", sol, [(D, j0 + "/friction/turn")]),
        ("basis of 4 directions", sol, [(S, j0 + "/basis/translation", [[1, 0, 0]] * 4)]),
        ("multiplier a string", sol, [(S, j0 + "/multipliers/rotation/0", "0")]),
        ("load accelerations without name", sol, [(D, "/accelerations/loads/0/name")]),
        ("by_body value a string", sol, [(S, "/least_constraint/by_body/store", "1")]),
        ("friction method unknown", sol, [(S, "/friction/method", "anderson")]),
        ("friction converged a string", sol, [(S, "/friction/converged", "true")]),
        ("iterations 2.5", sol, [(S, "/friction/iterations", 2.5)]),
        ("relative_change null after iteration 0", sol, [(S, h1 + "/relative_change", None)]),
        ("relative_change a number at iteration 0", sol, [(S, "/friction/history/0/relative_change", 0.0)]),
        ("relative_change negative", sol, [(S, h1 + "/relative_change", -1.0)]),
        ("history joint friction_force missing", sol, [(D, h1 + "/joints/0/friction_force")]),
        ("warning code unknown", sol, [(S, "/warnings", [{"code": "slow", "message": "..."}])]),
        ("warning without message", sol, [(S, "/warnings", [{"code": "ill_conditioned"}])]),
        ("diagnostics solver auto", sol, [(S, "/diagnostics/solver", "auto")]),
        ("constraint_rows 5.5", sol, [(S, "/diagnostics/constraint_rows", 5.5)]),
        ("residual negative", sol, [(S, "/diagnostics/residual", -1e-16)]),
        ("separation without delta_s", sol, [(S, "/separation", {"released": ["store"]})]),
        ("matrix without b", sol, [(S, "/matrix", {"A": [[1.0]]})]),
        ("error without pointer", err, [(D, "/error/pointer")]),
        ("error without line", err, [(D, "/error/line")]),
        ("error line a string", err, [(S, "/error/line", "1")]),
        ("error code unknown", err, [(S, "/error/code", "bad_request")]),
        ("error status ok", err, [(S, "/status", "ok")]),
        ("error without error", err, [(D, "/error")]),
    ]
    for what, base, edits in invalid:
        mutant = apply(base, edits)
        errs = schemas.errors(sl.RESPONSE, mutant)
        r.check("response rejects: %s" % what, bool(errs), "accepted")
    valid = [
        ("the example solution", sol, []),
        ("a solution with a field the daemon added", sol, [(S, "/timing", {"solve_ns": 1200})]),
        ("a solution with a warning and pointer", sol,
         [(S, "/warnings", [{"code": "friction_not_converged", "message": "100 iterations",
                             "pointer": "/options/friction"}])]),
        ("a solution with separation", sol,
         [(S, "/separation", {"released": ["store"], "accelerations_after": sol["accelerations"],
                              "joints_after": [], "friction_after": {"converged": True, "iterations": 0},
                              "delta_s": 1.0, "energy_before": -2.0, "energy_after": 3.0,
                              "min_delta_z_before": 1.0, "min_delta_z_after": 0.0,
                              "relative_pole_accelerations": [{"load": "store", "linear": [1, 0, 0],
                                                                "angular": [0, 0, 0]}]})]),
        ("a solution with matrix", sol, [(S, "/matrix", {"A": [[2.0, 0.0], [0.0, 2.0]], "b": [1.0, 0.0]})]),
        ("an error", err, []),
        ("a malformed_json error with line and column", err,
         [(S, "/error/code", "malformed_json"), (S, "/error/line", 3), (S, "/error/column", 14),
          (S, "/error/pointer", "")]),
    ]
    for what, base, edits in valid:
        mutant = apply(base, edits)
        errs = schemas.errors(sl.RESPONSE, mutant)
        r.check("response accepts: %s" % what, not errs, "\n".join(sl.describe(e) for e in errs[:5]))
    batch_ok = {"results": [dict(sol, index=0), dict(err, index=1)]}
    r.check("batch response accepts a solution and an error", schemas.is_valid(sl.BATCH_RESPONSE, batch_ok),
            "\n".join(sl.describe(e) for e in schemas.errors(sl.BATCH_RESPONSE, batch_ok)[:5]))
    r.check("batch response accepts no results", schemas.is_valid(sl.BATCH_RESPONSE, {"results": []}))
    for what, doc in [("item without index", {"results": [sol]}),
                      ("index negative", {"results": [dict(err, index=-1)]}),
                      ("index a string", {"results": [dict(err, index="0")]}),
                      ("item neither solution nor error", {"results": [{"status": "pending", "index": 0}]}),
                      ("results missing", {"cases": []})]:
        r.check("batch response rejects: %s" % what, not schemas.is_valid(sl.BATCH_RESPONSE, doc), "accepted")


def check_response_dir(r, schemas, directory):
    directory = pathlib.Path(directory)
    if not directory.is_dir():
        r.fail("--responses %s" % directory, "not a directory")
        return
    files = sorted(directory.glob("*.json"))
    if not files:
        print("note: no *.json responses in %s" % directory)
    for path in files:
        label = "response %s fits response.schema.json" % path.name
        try:
            doc = sl.load_strict(path)
        except ValueError as e:
            r.fail(label, "not strict JSON: %s" % e)
            continue
        ref = sl.BATCH_RESPONSE if isinstance(doc, dict) and "results" in doc and "status" not in doc \
            else sl.RESPONSE
        errs = schemas.errors(ref, doc)
        if errs and ref == sl.RESPONSE and isinstance(doc, dict):
            # name the branch it was meant for, for a readable message
            branch = sl.ERROR if doc.get("status") == "error" else sl.SOLUTION
            errs = schemas.errors(branch, doc) or errs
        r.check(label, not errs, "\n".join(sl.describe(e) for e in errs[:8]))


# ---------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--responses", metavar="DIR", action="append", default=[],
                    help="validate every *.json response in DIR against response.schema.json (repeatable)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every passing check too")
    args = ap.parse_args(argv)

    r = Runner(args.verbose)
    print("jsonschema %s, schemas in %s, fixtures in %s" % (sl.JSONSCHEMA_VERSION, sl.SCHEMAS, sl.fixtures_dir()))
    try:
        schemas = sl.Schemas()
    except (OSError, ValueError) as e:
        r.fail("schema files load as strict JSON", e)
        return r.summary()
    try:
        openapi = sl.load_strict(sl.SCHEMAS / sl.OPENAPI_FILE)
    except (OSError, ValueError) as e:
        r.fail("openapi.json loads as strict JSON", e)
        openapi = None

    sections = [
        ("meta", lambda: check_meta(r, schemas)),
        ("refs", lambda: check_refs(r, schemas, openapi)),
        ("descriptions", lambda: check_descriptions(r, schemas)),
        ("embedded examples", lambda: check_embedded_examples(r, schemas)),
        ("openapi", lambda: check_openapi(r, schemas, openapi)),
        ("valid requests", lambda: check_valid_requests(r, schemas)),
        ("expected answers", lambda: check_expected(r)),
        ("request catalogue", lambda: check_request_catalogue(r, schemas)),
        ("batch request", lambda: check_batch_request(r, schemas)),
        ("response catalogue", lambda: check_response_catalogue(r, schemas)),
    ]
    for directory in args.responses:
        sections.append(("responses " + directory, lambda d=directory: check_response_dir(r, schemas, d)))
    for name, fn in sections:
        before = (r.passed, r.failed, r.skipped)
        try:
            fn()
        except Exception as e:  # a crash in one section is a failure, not the end
            import traceback
            r.fail("section %s ran" % name, traceback.format_exc(limit=3))
        print("[%s] %d passed, %d failed" % (name, r.passed - before[0], r.failed - before[1]))
    return r.summary()


if __name__ == "__main__":
    sys.exit(main())
