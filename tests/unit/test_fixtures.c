/* The fourteen convention fixtures of ../shared/fixtures, solved through the
   JSON path and compared with their independently computed answers the way
   their README says: forces relative to the largest expected force, moments
   to the larger of the largest moment and force × 1 m, accelerations to the
   largest acceleration; also energies, friction states and held rows. */
#include "testlib.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const NAMES[] = {"default-spin", "five-mixed", "friction-release", "one-custom",
                                    "one-cylindrical", "one-fixed", "one-planar", "one-prismatic",
                                    "one-revolute", "one-spherical", "rail-slip", "rail-stick",
                                    "release-two-of-four", "three-friction"};

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    rewind(f);
    char *b = malloc((size_t)len + 1);
    *n = fread(b, 1, (size_t)len, f);
    b[*n] = '\0';
    fclose(f);
    return b;
}

static const char *fixture_dir(void)
{
    const char *env = getenv("GAUSSRX_FIXTURES");
    return env ? env : "../shared/fixtures";
}

static double vmax(json_t *arr_of_vecs, const char *key)
{
    double m = 0;
    size_t i;
    json_t *item;
    json_array_foreach(arr_of_vecs, i, item) {
        json_t *v = key ? json_object_get(item, key) : item;
        for (size_t k = 0; k < json_array_size(v); k++) m = fmax(m, fabs(json_number_value(json_array_get(v, k))));
    }
    return m;
}

static double vdiff(json_t *a, json_t *b)
{
    double m = 0;
    for (size_t k = 0; k < 3; k++)
        m = fmax(m, fabs(json_number_value(json_array_get(a, k)) - json_number_value(json_array_get(b, k))));
    return m;
}

static double worst_joints(json_t *je, json_t *jg, const char *key, const char *sub, double scale)
{
    double w = 0;
    assert_int_equal(json_array_size(je), json_array_size(jg));
    for (size_t j = 0; j < json_array_size(je); j++) {
        json_t *e = json_array_get(je, j), *g = json_array_get(jg, j);
        assert_string_equal(json_string_value(json_object_get(e, "load")), json_string_value(json_object_get(g, "load")));
        if (sub) { e = json_object_get(e, sub); g = json_object_get(g, sub); }
        w = fmax(w, vdiff(json_object_get(e, key), json_object_get(g, key)) / scale);
    }
    return w;
}

static double worst_motion(json_t *me, json_t *mg)
{
    json_t *ce = json_object_get(me, "carrier"), *cg = json_object_get(mg, "carrier");
    json_t *le = json_object_get(me, "loads"), *lg = json_object_get(mg, "loads");
    double scale = fmax(vmax(le, "linear"), vmax(le, "angular"));
    json_t *just_carrier = json_pack("[O]", ce);
    scale = fmax(scale, fmax(vmax(just_carrier, "linear"), vmax(just_carrier, "angular")));
    json_decref(just_carrier);
    double w = fmax(vdiff(json_object_get(ce, "linear"), json_object_get(cg, "linear")),
                    vdiff(json_object_get(ce, "angular"), json_object_get(cg, "angular")));
    for (size_t i = 0; i < json_array_size(le); i++) {
        json_t *a = json_array_get(le, i), *b = json_array_get(lg, i);
        w = fmax(w, vdiff(json_object_get(a, "linear"), json_object_get(b, "linear")));
        w = fmax(w, vdiff(json_object_get(a, "angular"), json_object_get(b, "angular")));
    }
    return w / scale;
}

static void compare_joints(const char *name, json_t *je, json_t *jg, double tol)
{
    double F = vmax(je, "force"), M = fmax(vmax(je, "moment"), F);
    char label[128];
    snprintf(label, sizeof label, "%s: forces", name);
    assert_close_msg(worst_joints(je, jg, "force", NULL, F), 0, 0, tol, label);
    snprintf(label, sizeof label, "%s: moments", name);
    assert_close_msg(worst_joints(je, jg, "moment", NULL, M), 0, 0, tol, label);
    snprintf(label, sizeof label, "%s: friction forces", name);
    assert_close_msg(worst_joints(je, jg, "force", "friction", M), 0, 0, tol, label);
    assert_close_msg(worst_joints(je, jg, "moment", "friction", M), 0, 0, tol, label);
    for (size_t j = 0; j < json_array_size(je); j++) {
        json_t *fe = json_object_get(json_array_get(je, j), "friction");
        json_t *fg = json_object_get(json_array_get(jg, j), "friction");
        for (const char *const *k = (const char *const[]){"state", "slide", "turn", NULL}; *k; k++)
            if (strcmp(json_string_value(json_object_get(fe, *k)), json_string_value(json_object_get(fg, *k))))
                fail_msg("%s: joint %zu friction %s: expected %s, got %s", name, j, *k,
                         json_string_value(json_object_get(fe, *k)), json_string_value(json_object_get(fg, *k)));
    }
}

static void check_fixture(const char *name)
{
    char path[512];
    size_t n = 0, m = 0;
    snprintf(path, sizeof path, "%s/%s.request.json", fixture_dir(), name);
    char *req = slurp(path, &n);
    if (!req) fail_msg("cannot read %s (set GAUSSRX_FIXTURES to the fixtures folder)", path);
    snprintf(path, sizeof path, "%s/%s.expected.json", fixture_dir(), name);
    char *exp = slurp(path, &m);
    assert_non_null(exp);
    gx_buf out = {0, 0, 0};
    int status = gx_solve_json(req, n, NULL, 0, &out, NULL, NULL);
    if (status != 200) fail_msg("%s: status %d: %s", name, status, out.data);
    json_error_t je;
    json_t *e = json_loads(exp, 0, &je), *g = json_loads(out.data, 0, &je);
    assert_non_null(e);
    assert_non_null(g);
    int friction = strstr(req, "\"friction\"") != NULL;
    double tol = friction ? 1e-10 : 1e-12;
    compare_joints(name, json_object_get(e, "joints"), json_object_get(g, "joints"), tol);
    char label[128];
    snprintf(label, sizeof label, "%s: accelerations", name);
    assert_close_msg(worst_motion(json_object_get(e, "accelerations"), json_object_get(g, "accelerations")), 0, 0, tol,
                     label);
    double dze = json_number_value(json_object_get(json_object_get(e, "least_constraint"), "min_delta_z"));
    double dzg = json_number_value(json_object_get(json_object_get(g, "least_constraint"), "min_delta_z"));
    snprintf(label, sizeof label, "%s: min_delta_z", name);
    assert_close_msg(dzg, dze, tol, 0, label);
    json_int_t rows_e = json_integer_value(json_object_get(json_object_get(e, "diagnostics"), "constraint_rows"));
    json_int_t rows_g = json_integer_value(json_object_get(json_object_get(g, "diagnostics"), "constraint_rows"));
    assert_int_equal(rows_e, rows_g);
    json_t *se = json_object_get(e, "separation"), *sg = json_object_get(g, "separation");
    if (se) {
        assert_non_null(sg);
        compare_joints(name, json_object_get(se, "joints_after"), json_object_get(sg, "joints_after"), tol);
        snprintf(label, sizeof label, "%s: accelerations after release", name);
        assert_close_msg(worst_motion(json_object_get(se, "accelerations_after"), json_object_get(sg, "accelerations_after")),
                         0, 0, tol, label);
        for (const char *const *k = (const char *const[]){"delta_s", "energy_before", "energy_after", "min_delta_z_before",
                                                           "min_delta_z_after", NULL};
             *k; k++) {
            snprintf(label, sizeof label, "%s: %s", name, *k);
            double a = json_number_value(json_object_get(se, *k)), b = json_number_value(json_object_get(sg, *k));
            assert_close_msg(b, a, tol, tol * dze, label);
        }
    } else {
        assert_null(sg);
    }
    json_decref(e);
    json_decref(g);
    gx_buf_free(&out);
    free(req);
    free(exp);
}

static void test_fixtures_agree_with_their_independent_answers(void **state)
{
    (void)state;
    for (size_t k = 0; k < sizeof NAMES / sizeof *NAMES; k++) check_fixture(NAMES[k]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_fixtures_agree_with_their_independent_answers)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
