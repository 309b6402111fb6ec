/* Every validation rule of the request format: the code and the JSON pointer
   of the offending field, through the JSON codec (gx_decode), each case a
   mutation of one valid document. */
#include "testlib.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char BASE[] =
    "{\"carrier\": {\"name\": \"core\", \"mass\": 1000, \"inertia\": [100, 200, 300],"
    "  \"angular_velocity\": [0, 0, 0.1], \"active\": {\"force\": [10, 0, 0]}},"
    " \"loads\": ["
    "  {\"name\": \"a\", \"mass\": 10, \"inertia\": [[1, 0, 0], [0, 2, 0], [0, 0, 3]],"
    "   \"joint\": {\"type\": \"spherical\", \"pole\": {\"load\": [0, 0, 1], \"carrier\": [1, 0, 0]}}},"
    "  {\"name\": \"b\", \"mass\": 20, \"inertia\": [2, 2, 2], \"orientation\": {\"quaternion\": [1, 0, 0, 0]},"
    "   \"joint\": {\"type\": \"prismatic\", \"axis\": [1, 0, 0], \"relative_velocity\": [0.5, 0, 0],"
    "              \"pole\": {\"load\": [0, 0, 0], \"carrier\": [0, 1, 0]}, \"friction\": {\"coefficient\": 0.1}}},"
    "  {\"name\": \"c\", \"mass\": 5, \"inertia\": [1, 1, 1],"
    "   \"joint\": {\"type\": \"custom\", \"constrained\": {\"translation\": [[1, 0, 0], [0, 1, 0]], \"rotation\": [[0, 0, 1]]},"
    "              \"pole\": {\"load\": [0, 0, 0], \"carrier\": [0, 0, 1]}}}"
    " ],"
    " \"gravity\": [0, 0, -9.81]}";

/* Set (or, with value NULL, delete) the member at an RFC 6901 pointer without escapes. */
static void set_at(json_t *root, const char *pointer, json_t *value)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", pointer);
    json_t *cur = root;
    char *save = NULL, *tok = strtok_r(buf + 1, "/", &save);
    while (tok) {
        char *next = strtok_r(NULL, "/", &save);
        if (!next) {
            if (json_is_array(cur)) {
                size_t i = strtoul(tok, NULL, 10);
                if (value) json_array_set_new(cur, i, value);
                else json_array_remove(cur, i);
            } else {
                if (value) json_object_set_new(cur, tok, value);
                else json_object_del(cur, tok);
            }
            return;
        }
        cur = json_is_array(cur) ? json_array_get(cur, strtoul(tok, NULL, 10)) : json_object_get(cur, tok);
        assert_non_null(cur);
        tok = next;
    }
}

typedef struct vcase {
    const char *name, *pointer, *value;   /* value: JSON text, or NULL to delete */
    gx_code code;
    const char *want_pointer;
} vcase;

static void run_case(const vcase *c)
{
    json_error_t je;
    json_t *root = json_loads(BASE, 0, &je);
    assert_non_null(root);
    if (c->pointer) set_at(root, c->pointer, c->value ? json_loads(c->value, JSON_DECODE_ANY, &je) : NULL);
    char *text = json_dumps(root, 0);
    gx_error err;
    gx_system *sys = gx_decode(text, strlen(text), NULL, &err);
    if (c->code == GX_OK) {
        if (!sys) fail_msg("%s: expected OK, got %s at '%s': %s", c->name, gx_code_name(err.code), err.pointer, err.message);
    } else {
        if (sys) fail_msg("%s: expected %s, got a valid system", c->name, gx_code_name(c->code));
        if (err.code != c->code || strcmp(err.pointer, c->want_pointer))
            fail_msg("%s: expected %s at '%s', got %s at '%s' (%s)", c->name, gx_code_name(c->code), c->want_pointer,
                     gx_code_name(err.code), err.pointer, err.message);
        assert_true(strlen(err.message) > 0);
    }
    gx_system_free(sys);
    free(text);
    json_decref(root);
}

static const vcase cases[] = {
    {"the base document is valid", NULL, NULL, GX_OK, ""},
    {"zero carrier mass", "/carrier/mass", "0", GX_INVALID_PHYSICS, "/carrier/mass"},
    {"negative load mass", "/loads/1/mass", "-3", GX_INVALID_PHYSICS, "/loads/1/mass"},
    {"mass as a string", "/loads/0/mass", "\"10\"", GX_INVALID_REQUEST, "/loads/0/mass"},
    {"missing mass", "/loads/2/mass", NULL, GX_INVALID_REQUEST, "/loads/2/mass"},
    {"missing inertia", "/carrier/inertia", NULL, GX_INVALID_REQUEST, "/carrier/inertia"},
    {"asymmetric inertia", "/loads/0/inertia", "[[1, 0.5, 0], [0, 2, 0], [0, 0, 3]]", GX_INVALID_PHYSICS,
     "/loads/0/inertia"},
    {"indefinite inertia", "/loads/0/inertia", "[[1, 2, 0], [2, 1, 0], [0, 0, 3]]", GX_INVALID_PHYSICS,
     "/loads/0/inertia"},
    {"zero principal moment", "/loads/2/inertia", "[1, 0, 1]", GX_INVALID_PHYSICS, "/loads/2/inertia"},
    {"nearly singular inertia (1e-13 of the largest)", "/loads/2/inertia", "[1, 1e-13, 1]", GX_INVALID_PHYSICS,
     "/loads/2/inertia"},
    {"symmetric to rounding is accepted", "/loads/0/inertia", "[[1, 1e-12, 0], [0, 2, 0], [0, 0, 3]]", GX_OK, ""},
    {"inertia of two numbers", "/loads/0/inertia", "[1, 2]", GX_INVALID_REQUEST, "/loads/0/inertia"},
    {"orientation with det -1", "/loads/0/orientation", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]", GX_INVALID_PHYSICS,
     "/loads/0/orientation"},
    {"orientation not orthonormal", "/loads/0/orientation", "[[1, 0.01, 0], [0, 1, 0], [0, 0, 1]]",
     GX_INVALID_PHYSICS, "/loads/0/orientation"},
    {"orientation within 1e-6 is accepted", "/loads/0/orientation", "[[1, 1e-7, 0], [-1e-7, 1, 0], [0, 0, 1]]", GX_OK,
     ""},
    {"quaternion not of unit norm", "/loads/1/orientation", "{\"quaternion\": [1, 0.01, 0, 0]}", GX_INVALID_PHYSICS,
     "/loads/1/orientation/quaternion"},
    {"quaternion of 3 numbers", "/loads/1/orientation", "{\"quaternion\": [1, 0, 0]}", GX_INVALID_REQUEST,
     "/loads/1/orientation/quaternion"},
    {"zero axis", "/loads/1/joint/axis", "[0, 0, 0]", GX_INVALID_PHYSICS, "/loads/1/joint/axis"},
    {"missing axis", "/loads/1/joint/axis", NULL, GX_INVALID_REQUEST, "/loads/1/joint"},
    {"unknown joint type", "/loads/0/joint/type", "\"ball\"", GX_INVALID_REQUEST, "/loads/0/joint/type"},
    {"missing pole", "/loads/0/joint/pole", NULL, GX_INVALID_REQUEST, "/loads/0/joint/pole"},
    {"unknown field in the document", "/gravty", "[0, 0, 1]", GX_INVALID_REQUEST, "/gravty"},
    {"unknown field in a body", "/loads/0/colour", "\"red\"", GX_INVALID_REQUEST, "/loads/0/colour"},
    {"unknown field in a joint", "/loads/0/joint/stiffness", "1", GX_INVALID_REQUEST, "/loads/0/joint/stiffness"},
    {"constrained on a named joint", "/loads/0/joint/constrained", "{\"translation\": [[1, 0, 0]]}", GX_INVALID_REQUEST,
     "/loads/0/joint/constrained"},
    {"dependent custom directions", "/loads/2/joint/constrained/translation", "[[1, 0, 0], [2, 0, 0]]",
     GX_INVALID_PHYSICS, "/loads/2/joint/constrained/translation"},
    {"three coplanar directions", "/loads/2/joint/constrained/translation", "[[1, 0, 0], [0, 1, 0], [1, 1, 0]]",
     GX_INVALID_PHYSICS, "/loads/2/joint/constrained/translation"},
    {"zero custom direction", "/loads/2/joint/constrained/rotation", "[[0, 0, 0]]", GX_INVALID_PHYSICS,
     "/loads/2/joint/constrained/rotation/0"},
    {"custom without directions", "/loads/2/joint/constrained", "{\"translation\": [], \"rotation\": []}",
     GX_INVALID_REQUEST, "/loads/2/joint/constrained"},
    {"custom without constrained", "/loads/2/joint/constrained", NULL, GX_INVALID_REQUEST,
     "/loads/2/joint/constrained"},
    {"duplicate load names", "/loads/2/name", "\"a\"", GX_INVALID_PHYSICS, "/loads/2/name"},
    {"a load named like the carrier", "/loads/1/name", "\"core\"", GX_INVALID_PHYSICS, "/loads/1/name"},
    {"a load named like the default carrier", "/carrier/name", NULL, GX_OK, ""},
    {"empty load name", "/loads/0/name", "\"\"", GX_INVALID_REQUEST, "/loads/0/name"},
    {"empty carrier name", "/carrier/name", "\"\"", GX_INVALID_REQUEST, "/carrier/name"},
    {"missing load name", "/loads/0/name", NULL, GX_INVALID_REQUEST, "/loads/0/name"},
    {"relative velocity along a held direction", "/loads/1/joint/relative_velocity", "[0.5, 0.01, 0]",
     GX_INVALID_PHYSICS, "/loads/1/joint/relative_velocity"},
    {"relative velocity of a ball joint", "/loads/0/joint/relative_velocity", "[0, 0, 1e-6]", GX_INVALID_PHYSICS,
     "/loads/0/joint/relative_velocity"},
    {"relative velocity within 1e-9 is accepted", "/loads/0/joint/relative_velocity", "[0, 0, 5e-10]", GX_OK, ""},
    {"relative turning of a prismatic load", "/loads/1/angular_velocity", "[0.2, 0, 0.1]", GX_INVALID_PHYSICS,
     "/loads/1/angular_velocity"},
    {"turning about the custom joint's free axes is allowed", "/loads/2/angular_velocity", "[0.3, -0.2, 0.1]", GX_OK,
     ""},
    {"turning about its held axis is not", "/loads/2/angular_velocity", "[0, 0, 0.4]", GX_INVALID_PHYSICS,
     "/loads/2/angular_velocity"},
    {"zero loads", "/loads", "[]", GX_INVALID_REQUEST, "/loads"},
    {"loads not an array", "/loads", "{}", GX_INVALID_REQUEST, "/loads"},
    {"free_acceleration alone is accepted", "/loads/0/free_acceleration", "{\"linear\": [0, 0, 1]}", GX_OK, ""},
    {"active and free_acceleration together", "/carrier/free_acceleration", "{\"linear\": [0, 0, 1]}",
     GX_INVALID_REQUEST, "/carrier/free_acceleration"},
    {"negative friction coefficient", "/loads/1/joint/friction/coefficient", "-0.1", GX_INVALID_PHYSICS,
     "/loads/1/joint/friction/coefficient"},
    {"negative friction radius", "/loads/1/joint/friction/radius", "-1", GX_INVALID_PHYSICS,
     "/loads/1/joint/friction/radius"},
    {"friction without coefficient", "/loads/1/joint/friction", "{\"radius\": 0.1}", GX_INVALID_REQUEST,
     "/loads/1/joint/friction/coefficient"},
    {"tolerance zero", "/options", "{\"friction\": {\"tolerance\": 0}}", GX_INVALID_REQUEST,
     "/options/friction/tolerance"},
    {"max_iterations 0", "/options", "{\"friction\": {\"max_iterations\": 0}}", GX_INVALID_REQUEST,
     "/options/friction/max_iterations"},
    {"max_iterations 10001", "/options", "{\"friction\": {\"max_iterations\": 10001}}", GX_INVALID_REQUEST,
     "/options/friction/max_iterations"},
    {"max_iterations 2.5", "/options", "{\"friction\": {\"max_iterations\": 2.5}}", GX_INVALID_REQUEST,
     "/options/friction/max_iterations"},
    {"max_iterations 100.0 is the integer 100", "/options", "{\"friction\": {\"max_iterations\": 100.0}}", GX_OK, ""},
    {"unknown friction method", "/options", "{\"friction\": {\"method\": \"newton\"}}", GX_INVALID_REQUEST,
     "/options/friction/method"},
    {"unknown solver", "/options", "{\"solver\": \"sparse\"}", GX_INVALID_REQUEST, "/options/solver"},
    {"empty release list", "/options", "{\"release\": []}", GX_INVALID_REQUEST, "/options/release"},
    {"repeated release name", "/options", "{\"release\": [\"a\", \"a\"]}", GX_INVALID_REQUEST, "/options/release/1"},
    {"unknown release name", "/options", "{\"release\": [\"a\", \"zz\"]}", GX_INVALID_PHYSICS, "/options/release/1"},
    {"the carrier cannot be released", "/options", "{\"release\": [\"core\"]}", GX_INVALID_PHYSICS,
     "/options/release/0"},
    {"release all", "/options", "{\"release\": \"all\"}", GX_OK, ""},
    {"release of some other word", "/options", "{\"release\": \"some\"}", GX_INVALID_REQUEST, "/options/release"},
    {"include_matrix not boolean", "/options", "{\"include_matrix\": 1}", GX_INVALID_REQUEST,
     "/options/include_matrix"},
    {"gravity of two numbers", "/gravity", "[0, 1]", GX_INVALID_REQUEST, "/gravity"},
    {"a number as a vector component string", "/carrier/angular_velocity", "[0, \"x\", 0]", GX_INVALID_REQUEST,
     "/carrier/angular_velocity/1"},
};

static void test_every_validation_rule_names_its_field(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) run_case(&cases[k]);
}

static void expect(const char *json, gx_code code, const char *pointer, int line)
{
    gx_error err;
    gx_system *sys = gx_decode(json, strlen(json), NULL, &err);
    if (sys || err.code != code || strcmp(err.pointer, pointer) || (line && err.line != line))
        fail_msg("'%.40s': expected %s at '%s' (line %d), got %s at '%s' line %d: %s", json, gx_code_name(code), pointer,
                 line, sys ? "ok" : gx_code_name(err.code), sys ? "" : err.pointer, sys ? 0 : err.line,
                 sys ? "" : err.message);
    gx_system_free(sys);
}

static void test_malformed_json_has_line_and_column(void **state)
{
    (void)state;
    expect("{\"carrier\":\n  {\"mass\": 1,,}}", GX_MALFORMED_JSON, "", 2);
    expect("{\"carrier\": NaN}", GX_MALFORMED_JSON, "", 1);
    expect("{\"carrier\": {\"mass\": 1e400}}", GX_MALFORMED_JSON, "", 1);
    expect("{\"a\": 1, \"a\": 2}", GX_MALFORMED_JSON, "", 1);
    expect("", GX_MALFORMED_JSON, "", 0);
    expect("\"just a string\"", GX_INVALID_REQUEST, "", 0);
    expect("[1, 2, 3]", GX_INVALID_REQUEST, "", 0);
}

static void test_more_loads_than_the_limit_is_too_large(void **state)
{
    (void)state;
    gx_limits lim = {.max_loads = 2};
    gx_error err;
    gx_system *sys = gx_decode(BASE, strlen(BASE), &lim, &err);
    assert_null(sys);
    assert_int_equal(err.code, GX_TOO_LARGE);
    assert_string_equal(err.pointer, "/loads");
    assert_int_equal(gx_code_http_status(err.code), 413);
}

static void test_the_c_api_rejects_non_finite_numbers(void **state)
{
    (void)state;
    gx_system_def def;
    gx_system_def_init(&def);
    gx_load_def load;
    gx_load_def_init(&load);
    def.carrier.mass = 10;
    for (int k = 0; k < 3; k++) def.carrier.inertia[k][k] = 1;
    load.body.name = "x";
    load.body.mass = 1;
    for (int k = 0; k < 3; k++) load.body.inertia[k][k] = 1;
    load.joint.type = GX_JOINT_SPHERICAL;
    def.loads = &load;
    def.n_loads = 1;
    gx_error err;
    gx_system *sys = gx_system_new(&def, &err);
    assert_non_null(sys);
    gx_system_free(sys);
    load.body.force[1] = NAN;
    assert_null(gx_system_new(&def, &err));
    assert_int_equal(err.code, GX_INVALID_REQUEST);
    assert_string_equal(err.pointer, "/loads/0/active");
    load.body.force[1] = 0;
    def.carrier.inertia[2][2] = INFINITY;
    assert_null(gx_system_new(&def, &err));
    assert_string_equal(err.pointer, "/carrier/inertia");
    def.carrier.inertia[2][2] = 1;
    def.gravity[0] = NAN;
    assert_null(gx_system_new(&def, &err));
    assert_string_equal(err.pointer, "/gravity");
    def.gravity[0] = 0;
    def.n_loads = 0;
    assert_null(gx_system_new(&def, &err));
    assert_string_equal(err.pointer, "/loads");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_validation_rule_names_its_field),
        cmocka_unit_test(test_malformed_json_has_line_and_column),
        cmocka_unit_test(test_more_loads_than_the_limit_is_too_large),
        cmocka_unit_test(test_the_c_api_rejects_non_finite_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
