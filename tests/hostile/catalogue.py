"""The bad-input catalogue: request bodies that must be refused, each with the
status and error code the daemon owes (request-format.md, response-format.md).

Used by tests/hostile/t_input.py (sent to gaussrxd) and by tests/fuzz/seeds.py
(the small ones become fuzz seeds). Every body is bytes.

    import catalogue
    for case in catalogue.cases(): case.name, case.body, case.status, case.code

A case's `pointer`, when not None, is the JSON pointer the error must carry.
"""

import copy
import json


class Case:
    def __init__(self, name, body, status, code, pointer=None, content_type="application/json",
                 daemon="default", big=False):
        self.name = name
        self.body = body if isinstance(body, bytes) else body.encode()
        self.status = status
        self.code = code
        self.pointer = pointer
        self.content_type = content_type
        self.daemon = daemon        # "default" or "limits" (--max-body 1m --max-loads 4)
        self.big = big              # too big to be a fuzz seed


def base():
    """A small valid request: a carrier and two loads (spherical, revolute)."""
    return {
        "carrier": {"name": "core", "mass": 1000.0, "inertia": [[400.0, 0, 0], [0, 500.0, 0], [0, 0, 600.0]],
                    "angular_velocity": [0.01, 0.02, 0.03],
                    "active": {"force": [10.0, -20.0, 5000.0], "moment": [1.0, 2.0, 3.0]}},
        "loads": [
            {"name": "ball", "mass": 50.0, "inertia": [2.0, 3.0, 4.0],
             "joint": {"type": "spherical", "pole": {"load": [0, 0, -0.5], "carrier": [1.0, 0, 0.5]}},
             "active": {"force": [0, 5.0, 0]}},
            {"name": "hinge", "mass": 80.0, "inertia": [[5.0, 0.1, 0], [0.1, 6.0, 0], [0, 0, 7.0]],
             "orientation": [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],
             "joint": {"type": "revolute", "axis": [0, 0, 1],
                       "pole": {"load": [0.2, 0, 0], "carrier": [-1.0, 0.5, 0]}}},
        ],
        "gravity": [0, 0, -9.81],
    }


def dumps(doc):
    return json.dumps(doc, separators=(",", ":"))


def edited(fn):
    d = copy.deepcopy(base())
    fn(d)
    return dumps(d)


def _set(path, value):
    def fn(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return fn


def _ptr(path):
    return "".join("/" + str(k) for k in path)


# Positions whose type is checked, with a value of each wrong type.
TYPED_FIELDS = [
    ("carrier",), ("carrier", "name"), ("carrier", "mass"), ("carrier", "inertia"),
    ("carrier", "angular_velocity"), ("carrier", "active"), ("carrier", "active", "force"),
    ("loads",), ("loads", 0), ("loads", 0, "name"), ("loads", 0, "mass"), ("loads", 0, "inertia"),
    ("loads", 0, "joint"), ("loads", 0, "joint", "type"), ("loads", 0, "joint", "pole"),
    ("loads", 0, "joint", "pole", "load"), ("loads", 1, "joint", "axis"), ("loads", 1, "orientation"),
    ("gravity",),
]
WRONG = {
    "string": "1", "number": 1.5, "bool": True, "null": None, "object": {"x": 1}, "array": [1, 2],
}
# What each field is, to skip the wrong values that are in fact the right type.
FIELD_TYPE = {
    ("carrier",): "object", ("carrier", "name"): "string", ("carrier", "mass"): "number",
    ("carrier", "inertia"): "array", ("carrier", "angular_velocity"): "array",
    ("carrier", "active"): "object", ("carrier", "active", "force"): "array", ("loads",): "array",
    ("loads", 0): "object", ("loads", 0, "name"): "string", ("loads", 0, "mass"): "number",
    ("loads", 0, "inertia"): "array", ("loads", 0, "joint"): "object",
    ("loads", 0, "joint", "type"): "string", ("loads", 0, "joint", "pole"): "object",
    ("loads", 0, "joint", "pole", "load"): "array", ("loads", 1, "joint", "axis"): "array",
    ("loads", 1, "orientation"): "array", ("gravity",): "array",
}


def cases():
    out = []
    add = out.append
    good = dumps(base())

    # --- not JSON (400 malformed_json)
    add(Case("malformed/trailing-comma", '{"carrier": {"mass": 1,}}', 400, "malformed_json"))
    add(Case("malformed/double-comma", '{"carrier": {"mass": 1, "inertia": [1, 1, 1],,}', 400, "malformed_json"))
    add(Case("malformed/single-quotes", "{'carrier': {}}", 400, "malformed_json"))
    add(Case("malformed/bare-word", "carrier", 400, "malformed_json"))
    add(Case("malformed/unclosed-string", '{"carrier": "abc', 400, "malformed_json"))
    add(Case("malformed/two-documents", good + good, 400, "malformed_json"))
    add(Case("malformed/comment", '{"carrier": {} /* x */}', 400, "malformed_json"))
    add(Case("malformed/nul-bytes", b"\0\0\0", 400, "malformed_json"))
    add(Case("malformed/binary", bytes(range(256)) * 4, 400, "malformed_json"))
    add(Case("empty-body", b"", 400, "malformed_json"))
    add(Case("whitespace-body", b" \r\n\t ", 400, "malformed_json"))
    for n in (1, len(good) // 3, len(good) // 2, len(good) - 1):
        add(Case("truncated/%d-of-%d" % (n, len(good)), good[:n], 400, "malformed_json"))

    # --- numbers JSON cannot carry, written as numbers
    for name, text in (("nan", "NaN"), ("infinity", "Infinity"), ("minus-infinity", "-Infinity"),
                       ("nan-lower", "nan"), ("inf-lower", "inf")):
        add(Case("number/" + name, good.replace('"mass":1000.0', '"mass":' + text), 400, "malformed_json"))
    # 1e400 overflows a double: jansson refuses it while parsing (RFC 8259 §6
    # lets a parser limit the range), so it is malformed_json with its position.
    for name, text in (("1e400", "1e400"), ("minus-1e400", "-1e400"), ("1e999999", "1e999999")):
        add(Case("number/" + name, good.replace('"mass":1000.0', '"mass":' + text), 400, "malformed_json"))
    add(Case("number/in-gravity-1e400", good.replace('"gravity":[0,0,-9.81]', '"gravity":[0,0,1e400]'),
             400, "malformed_json"))
    # A long integer is a finite number like any other (read as a double).
    add(Case("number/huge-integer", good.replace('"mass":1000.0', '"mass":123456789012345678901234567890'),
             200, None))

    # --- wrong types everywhere (422 invalid_request at the field)
    for path in TYPED_FIELDS:
        for tname, value in WRONG.items():
            if tname == FIELD_TYPE[path]:
                continue
            if tname == "array" and FIELD_TYPE[path] == "array":
                continue
            add(Case("type/%s=%s" % (_ptr(path)[1:].replace("/", "."), tname), edited(_set(path, value)),
                     422, "invalid_request", pointer=_ptr(path)))
    for doc, name in (("[]", "array"), ("42", "number"), ("null", "null"), ('"str"', "string"), ("true", "bool")):
        add(Case("type/document=" + name, doc, 422, "invalid_request", pointer=""))
    add(Case("type/vector-of-2", edited(_set(("gravity",), [0, 0])), 422, "invalid_request", pointer="/gravity"))
    add(Case("type/vector-of-4", edited(_set(("gravity",), [0, 0, 0, 0])), 422, "invalid_request", pointer="/gravity"))
    add(Case("type/vector-element-string", edited(_set(("gravity",), [0, "0", 0])), 422, "invalid_request",
             pointer="/gravity/1"))
    add(Case("type/inertia-ragged", edited(_set(("carrier", "inertia"), [[1, 0, 0], [0, 1], [0, 0, 1]])),
             422, "invalid_request", pointer="/carrier/inertia/1"))
    add(Case("type/options-solver", edited(_set(("options",), {"solver": "fast"})), 422, "invalid_request",
             pointer="/options/solver"))
    add(Case("type/options-tolerance-string", edited(_set(("options",), {"friction": {"tolerance": "1e-3"}})),
             422, "invalid_request", pointer="/options/friction/tolerance"))
    add(Case("type/unknown-field", edited(_set(("gravty",), [0, 0, -9.81])), 422, "invalid_request",
             pointer="/gravty"))
    add(Case("type/joint-type-unknown", edited(_set(("loads", 0, "joint", "type"), "weld")), 422,
             "invalid_request", pointer="/loads/0/joint/type"))
    add(Case("type/missing-mass", edited(lambda d: d["loads"][0].pop("mass")), 422, "invalid_request",
             pointer="/loads/0/mass"))
    add(Case("type/missing-axis", edited(lambda d: d["loads"][1]["joint"].pop("axis")), 422, "invalid_request"))

    # --- physics (422 invalid_physics at the field)
    for who, path in (("carrier", ("carrier", "mass")), ("load", ("loads", 0, "mass"))):
        for name, v in (("negative", -5.0), ("zero", 0.0), ("minus-zero", -0.0), ("tiny-negative", -1e-300)):
            add(Case("mass/%s-%s" % (who, name), edited(_set(path, v)), 422, "invalid_physics", pointer=_ptr(path)))
    add(Case("inertia/asymmetric", edited(_set(("carrier", "inertia"), [[400, 1, 0], [0, 500, 0], [0, 0, 600]])),
             422, "invalid_physics", pointer="/carrier/inertia"))
    add(Case("inertia/indefinite", edited(_set(("carrier", "inertia"), [[1, 2, 0], [2, 1, 0], [0, 0, 1]])),
             422, "invalid_physics", pointer="/carrier/inertia"))
    add(Case("inertia/negative-diagonal", edited(_set(("loads", 0, "inertia"), [1, 1, -1])), 422,
             "invalid_physics", pointer="/loads/0/inertia"))
    add(Case("inertia/zero", edited(_set(("loads", 0, "inertia"), [0, 0, 0])), 422, "invalid_physics",
             pointer="/loads/0/inertia"))
    add(Case("inertia/semidefinite", edited(_set(("loads", 1, "inertia"), [[1, 1, 0], [1, 1, 0], [0, 0, 1]])),
             422, "invalid_physics", pointer="/loads/1/inertia"))
    add(Case("orientation/det-minus-1", edited(_set(("loads", 1, "orientation"), [[1, 0, 0], [0, 1, 0], [0, 0, -1]])),
             422, "invalid_physics", pointer="/loads/1/orientation"))
    add(Case("orientation/reflection", edited(_set(("loads", 1, "orientation"), [[0, 1, 0], [1, 0, 0], [0, 0, 1]])),
             422, "invalid_physics", pointer="/loads/1/orientation"))
    add(Case("orientation/not-orthonormal", edited(_set(("loads", 1, "orientation"), [[2, 0, 0], [0, 1, 0], [0, 0, 1]])),
             422, "invalid_physics", pointer="/loads/1/orientation"))
    add(Case("orientation/skewed", edited(_set(("loads", 1, "orientation"), [[1, 0.01, 0], [0, 1, 0], [0, 0, 1]])),
             422, "invalid_physics", pointer="/loads/1/orientation"))
    add(Case("orientation/zero", edited(_set(("loads", 1, "orientation"), [[0, 0, 0], [0, 0, 0], [0, 0, 0]])),
             422, "invalid_physics", pointer="/loads/1/orientation"))
    add(Case("orientation/quaternion-norm-2", edited(_set(("loads", 1, "orientation"), {"quaternion": [2, 0, 0, 0]})),
             422, "invalid_physics", pointer="/loads/1/orientation/quaternion"))
    add(Case("orientation/quaternion-zero", edited(_set(("loads", 1, "orientation"), {"quaternion": [0, 0, 0, 0]})),
             422, "invalid_physics", pointer="/loads/1/orientation/quaternion"))
    add(Case("axis/zero", edited(_set(("loads", 1, "joint", "axis"), [0, 0, 0])), 422, "invalid_physics",
             pointer="/loads/1/joint/axis"))
    add(Case("axis/denormal", edited(_set(("loads", 1, "joint", "axis"), [5e-324, 0, 0])), 422, "invalid_physics",
             pointer="/loads/1/joint/axis"))
    add(Case("names/duplicate-loads", edited(_set(("loads", 1, "name"), "ball")), 422, "invalid_physics",
             pointer="/loads/1/name"))
    add(Case("names/load-named-as-carrier", edited(_set(("loads", 0, "name"), "core")), 422, "invalid_physics",
             pointer="/loads/0/name"))
    add(Case("names/empty", edited(_set(("loads", 0, "name"), "")), 422, "invalid_request",
             pointer="/loads/0/name"))
    add(Case("loads/zero", edited(_set(("loads",), [])), 422, "invalid_request", pointer="/loads"))
    add(Case("loads/missing", edited(lambda d: d.pop("loads")), 422, "invalid_request", pointer="/loads"))

    # --- more loads than --max-loads 4 (the "limits" daemon): 413
    many = copy.deepcopy(base())
    for i in range(3):
        ld = copy.deepcopy(many["loads"][0])
        ld["name"] = "extra-%d" % i
        many["loads"].append(ld)
    add(Case("limits/5-loads-over-4", dumps(many), 413, "too_large", daemon="limits"))
    many["loads"] = many["loads"][:4]
    add(Case("limits/4-loads-at-4", dumps(many), 200, None, daemon="limits"))

    # --- depth, size, encoding
    add(Case("depth/arrays-100000", b"[" * 100000 + b"]" * 100000, 400, "malformed_json", big=True))
    add(Case("depth/objects-100000", b'{"a":' * 100000 + b"1" + b"}" * 100000, 400, "malformed_json", big=True))
    add(Case("depth/unclosed-100000", b"[" * 100000, 400, "malformed_json", big=True))
    add(Case("depth/in-a-field-100000", good[:-1] + ',"options":' + "[" * 100000 + "]" * 100000 + "}",
             400, "malformed_json", big=True))
    # Within jansson's depth limit (2048) an array is read, and is not an object.
    add(Case("depth/arrays-2000", b"[" * 2000 + b"]" * 2000, 422, "invalid_request", pointer=""))
    ten_mb = "x" * (10 << 20)
    add(Case("size/10mb-string-as-mass", edited(_set(("carrier", "mass"), ten_mb)), 422, "invalid_request",
             pointer="/carrier/mass", big=True))
    add(Case("size/10mb-unknown-key", edited(_set((ten_mb,), 1)), 422, "invalid_request", big=True))
    add(Case("size/10mb-string-over-max-body", edited(_set(("carrier", "mass"), ten_mb)), 413, "too_large",
             daemon="limits", big=True))
    for name, raw in (("ff-fe", b"\xff\xfe"), ("lone-continuation", b"\x80"), ("overlong-slash", b"\xc0\xaf"),
                      ("surrogate", b"\xed\xa0\x80"), ("truncated-3byte", b"\xe2\x82"),
                      ("over-max-codepoint", b"\xf4\x90\x80\x80")):
        body = good.encode().replace(b'"ball"', b'"ba' + raw + b'll"')
        add(Case("utf8/name-" + name, body, 400, "malformed_json"))
    add(Case("utf8/in-a-key", good.encode().replace(b'"gravity"', b'"grav\xffity"'), 400, "malformed_json"))
    add(Case("utf8/escaped-lone-surrogate", good.replace('"ball"', '"ba\\ud800ll"'), 400, "malformed_json"))
    # jansson refuses \u0000 in strings (no JSON_ALLOW_NUL): a name with a NUL is not read.
    add(Case("utf8/escaped-nul-in-name", good.replace('"ball"', '"ba\\u0000ll"'), 400, "malformed_json"))

    # --- media type (415)
    for ct in ("text/plain", "application/x-www-form-urlencoded", "application/jsonx", "json", "",
               "multipart/form-data; boundary=x", "application/json-patch+json"):
        add(Case("content-type/" + (ct.split(";")[0] or "empty"), good, 415, "unsupported_media_type",
                 content_type=ct))
    add(Case("content-type/absent", good, 415, "unsupported_media_type", content_type=None))
    return out


def batch_cases():
    """Batch documents: malformed ones are 400 as a whole, the rest 200 with items."""
    good = base()
    return [
        Case("batch/not-an-object", "[1,2]", 422, "invalid_request"),
        Case("batch/cases-not-array", '{"cases": {}}', 422, "invalid_request"),
        Case("batch/malformed", '{"cases": [', 400, "malformed_json"),
        Case("batch/mixed", json.dumps({"cases": [good, {"carrier": 1}, 42, good]}), 200, None),
        Case("batch/empty", '{"cases": []}', 200, None),
    ]
