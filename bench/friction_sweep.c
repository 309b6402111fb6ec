/*
 * friction_sweep — iteration counts of the two friction methods as the
 * friction coefficient changes (issue 3's closing note).
 *
 *   friction_sweep [--max-iterations N] [--tolerance T] FILE|builtin:rod set|scale V...
 *
 * For every V and both methods (fixed_point, accelerated) the request FILE is
 * solved with every joint's friction coefficient set to V ("set") or its own
 * coefficient times V ("scale"); one line per solve: converged, the method that
 * ran, iterations, stick/slip rounds and warnings. The options not given keep
 * the request's values (the defaults: tolerance 1e-10, 100 iterations).
 *
 * builtin:rod is a point contact (custom joint holding translation along z
 * only) at ρ = (1, 0, −1) from the centre of mass of a 1 kg load of isotropic
 * inertia 0.1 kg·m², sliding along +x on a 1000 kg carrier: the friction's
 * moment turns the load into the contact, N = b / (A − μk) with k/A = 10/11.001,
 * so plain iteration contracts by 0.909 μ (tests/unit/test_friction.c).
 *
 * Build by hand (not part of make):
 *   cc -std=c11 -O2 -Iinclude bench/friction_sweep.c build/libgaussrx.a \
 *      -llapacke -llapack -lblas -ljansson -lm -lpthread -o build/friction_sweep
 */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gaussrx.h"

static const char ROD[] =
    "{\"carrier\": {\"name\": \"table\", \"mass\": 1000, \"inertia\": [500, 500, 500],"
    "  \"free_acceleration\": {\"linear\": [0, 0, 0]}},"
    " \"loads\": [{\"name\": \"rod\", \"mass\": 1, \"inertia\": [0.1, 0.1, 0.1],"
    "  \"free_acceleration\": {\"linear\": [0.5, 0, -9.81]},"
    "  \"joint\": {\"type\": \"custom\", \"constrained\": {\"translation\": [[0, 0, 1]]},"
    "   \"pole\": {\"load\": [1, 0, -1], \"carrier\": [0, 0, 0]},"
    "   \"relative_velocity\": [1, 0, 0], \"friction\": {\"coefficient\": 0.1}}}]}";

static void usage(void)
{
    fprintf(stderr, "usage: friction_sweep [--max-iterations N] [--tolerance T] FILE|builtin:rod set|scale V...\n");
    exit(2);
}

static json_t *load_request(const char *path)
{
    json_error_t e;
    json_t *doc = strcmp(path, "builtin:rod") ? json_load_file(path, 0, &e) : json_loads(ROD, 0, &e);
    if (!doc) {
        fprintf(stderr, "%s:%d:%d: %s\n", path, e.line, e.column, e.text);
        exit(1);
    }
    return doc;
}

/* The request with every friction coefficient set (or scaled) and the options. */
static char *variant(json_t *doc, const double *mu0, int scale, double v, const char *method, int max_it, double tol)
{
    json_t *d = json_deep_copy(doc), *loads = json_object_get(d, "loads");
    size_t i;
    json_t *ld;
    json_array_foreach(loads, i, ld) {
        json_t *f = json_object_get(json_object_get(ld, "joint"), "friction");
        if (f) json_object_set_new(f, "coefficient", json_real(scale ? mu0[i] * v : v));
    }
    json_t *opt = json_object_get(d, "options");
    if (!opt) json_object_set_new(d, "options", opt = json_object());
    json_t *fr = json_object_get(opt, "friction");
    if (!fr) json_object_set_new(opt, "friction", fr = json_object());
    json_object_set_new(fr, "method", json_string(method));
    if (max_it > 0) json_object_set_new(fr, "max_iterations", json_integer(max_it));
    if (tol > 0) json_object_set_new(fr, "tolerance", json_real(tol));
    char *s = json_dumps(d, JSON_COMPACT);
    json_decref(d);
    return s;
}

int main(int argc, char **argv)
{
    int max_it = 0, a = 1;
    double tol = 0;
    while (a < argc && !strncmp(argv[a], "--", 2)) {
        if (!strcmp(argv[a], "--max-iterations") && a + 1 < argc) max_it = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--tolerance") && a + 1 < argc) tol = atof(argv[a + 1]);
        else usage();
        a += 2;
    }
    if (argc - a < 3) usage();
    const char *path = argv[a];
    int scale = !strcmp(argv[a + 1], "scale");
    if (!scale && strcmp(argv[a + 1], "set")) usage();
    json_t *doc = load_request(path);
    json_t *loads = json_object_get(doc, "loads");
    size_t nl = json_array_size(loads);
    double *mu0 = calloc(nl ? nl : 1, sizeof *mu0);
    for (size_t i = 0; i < nl; i++) {
        json_t *f = json_object_get(json_object_get(json_array_get(loads, i), "joint"), "friction");
        mu0[i] = f ? json_number_value(json_object_get(f, "coefficient")) : 0;
    }
    static const char *methods[] = {"fixed_point", "accelerated"};
    printf("%-12s %-8s %-12s %-5s %-12s %5s %6s  %s\n", "file", scale ? "scale" : "mu", "method", "conv",
           "ran", "iter", "rounds", "warnings");
    gx_solution *sol = gx_solution_new();
    for (int k = a + 2; k < argc; k++) {
        double v = atof(argv[k]);
        for (int m = 0; m < 2; m++) {
            char *req = variant(doc, mu0, scale, v, methods[m], max_it, tol);
            gx_error err;
            gx_system *sys = gx_decode(req, strlen(req), NULL, &err);
            if (!sys) {
                printf("%-12s %-8g %-12s error %s: %s\n", path, v, methods[m], gx_code_name(err.code), err.message);
                free(req);
                continue;
            }
            if (gx_solve(sys, sol, &err) != GX_OK) {
                printf("%-12s %-8g %-12s error %s: %s\n", path, v, methods[m], gx_code_name(err.code), err.message);
            } else {
                char w[256] = "";
                for (size_t j = 0; j < sol->n_warnings; j++) {
                    strncat(w, j ? "," : "", sizeof w - strlen(w) - 1);
                    strncat(w, sol->warnings[j].code, sizeof w - strlen(w) - 1);
                }
                const char *base = strrchr(path, '/');
                printf("%-12.12s %-8g %-12s %-5s %-12s %5d %6d  %s\n", base ? base + 1 : path, v, methods[m],
                       sol->friction.converged ? "yes" : "no", gx_friction_method_name(sol->friction.method),
                       sol->friction.iterations, sol->friction.rounds, w[0] ? w : "-");
            }
            gx_system_free(sys);
            free(req);
        }
    }
    gx_solution_free(sol);
    free(mu0);
    json_decref(doc);
    return 0;
}
