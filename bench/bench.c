/* make bench: medians of repeated in-process runs (never part of make test).
 *   - solve time without JSON, dense and structured, L = 1 .. 10^6
 *   - the same with 5 friction iterations
 *   - heap held by the system and its solution, per load
 *   - the Soyuz-like example: decode / solve / encode shares, and its solve with friction
 * Usage: bench [--quick] [--max-loads N] [--soyuz FILE] [--soyuz-only]
 *        bench --profile L K [friction]   (K structured solves of the L-load system, with the
 *                                          5 friction iterations of the table; for perf/callgrind;
 *                                          the time printed is that of solves 2..K)
 *        bench --profile-file FILE K  (K solves of a request document's system)
 *        bench --emit L FILE     (the L-load system as a request document)
 * With build/peer/simbody_peer built (make test-peer), the table also times
 * Simbody on the same systems (its --time mode) and prints the ratio.
 */
#include "gaussrx.h"

#include <malloc.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}
static double sym(void) { return 2.0 * urand() - 1.0; }

static void quat_to_C(const double *q, double (*C)[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[i][j] = R[j][i];
}

/* L loads on a ring around the carrier, joint types in turn; with friction,
   every channel gets a relative velocity so that 5 iterations are 5 solves. */
static gx_system_def make_system(size_t L, int friction)
{
    /* the draws start afresh: a system is a function of L and friction alone,
       so the table's row, --profile's and --emit's are one system (they were
       not: the table's drew on after the sizes before it) */
    rng = 0x9E3779B97F4A7C15ull;
    gx_system_def d;
    gx_system_def_init(&d);
    d.carrier.mass = 1e5;
    d.carrier.inertia[0][0] = 1e5; d.carrier.inertia[1][1] = 7e6; d.carrier.inertia[2][2] = 7e6;
    d.carrier.has_angular_velocity = 1;
    d.carrier.angular_velocity[1] = 0.01; d.carrier.angular_velocity[2] = -0.004;
    d.carrier.force[0] = 1e6;
    d.gravity[0] = -9.81;
    d.loads = calloc(L, sizeof *d.loads);
    d.n_loads = L;
    for (size_t i = 0; i < L; i++) {
        gx_load_def *ld = &d.loads[i];
        gx_load_def_init(ld);
        char *nm = malloc(32);
        snprintf(nm, 32, "load-%zu", i);
        ld->body.name = nm;
        ld->body.mass = 1e3 + 4e4 * urand();
        /* a slender body: Iyy ≈ Izz ≫ Ixx, within the triangle inequality |Iyy − Izz| ≤ Ixx */
        ld->body.inertia[0][0] = 1e4 * (1 + urand());
        ld->body.inertia[1][1] = 1e6 * (1 + urand());
        ld->body.inertia[2][2] = ld->body.inertia[1][1] + 0.9 * ld->body.inertia[0][0] * sym();
        double q[4] = {1 + sym(), 0.3 * sym(), 0.3 * sym(), 0.3 * sym()}, n = 0;
        for (int k = 0; k < 4; k++) n += q[k] * q[k];
        for (int k = 0; k < 4; k++) q[k] /= sqrt(n);
        ld->orientation_kind = GX_ORIENTATION_QUATERNION;
        memcpy(ld->quaternion, q, sizeof q);
        double th = 2 * M_PI * (double)i / (double)L;
        gx_joint_def *j = &ld->joint;
        j->type = (gx_joint_type)(i % 6);   /* fixed .. planar */
        j->pole_load[0] = 8; j->pole_load[1] = -1.2;
        j->pole_carrier[0] = 4; j->pole_carrier[1] = 1.5 * cos(th); j->pole_carrier[2] = 1.5 * sin(th);
        j->has_axis = 1;
        j->axis[0] = 1; j->axis[1] = 0.2 * sym(); j->axis[2] = 0.2 * sym();
        double an = sqrt(j->axis[0] * j->axis[0] + j->axis[1] * j->axis[1] + j->axis[2] * j->axis[2]);
        for (int k = 0; k < 3; k++) j->axis[k] /= an;
        ld->body.force[0] = 8e5 * (1 + 0.1 * sym()); ld->body.force[1] = 1e3 * sym();
        ld->body.moment[2] = 1e3 * sym();
        if (friction && j->type != GX_JOINT_FIXED) {
            j->has_friction = 1;
            j->friction_coefficient = 0.1;
            j->friction_radius = 0.2;
            /* relative motion along the free directions */
            double wrel[3] = {0, 0, 0};
            if (j->type == GX_JOINT_PRISMATIC || j->type == GX_JOINT_CYLINDRICAL)
                for (int k = 0; k < 3; k++) j->relative_velocity[k] = 0.5 * j->axis[k];
            if (j->type == GX_JOINT_PLANAR) {
                double t[3] = {-j->axis[1], j->axis[0], 0};
                for (int k = 0; k < 3; k++) j->relative_velocity[k] = 0.5 * t[k];
            }
            if (j->type == GX_JOINT_REVOLUTE || j->type == GX_JOINT_CYLINDRICAL || j->type == GX_JOINT_SPHERICAL)
                for (int k = 0; k < 3; k++) wrel[k] = 0.3 * j->axis[k];
            double C[3][3], wc[3];
            quat_to_C(q, C);
            for (int k = 0; k < 3; k++) wc[k] = d.carrier.angular_velocity[k] + wrel[k];
            ld->body.has_angular_velocity = 1;
            for (int r = 0; r < 3; r++) ld->body.angular_velocity[r] = C[r][0] * wc[0] + C[r][1] * wc[1] + C[r][2] * wc[2];
        }
    }
    if (friction) {
        d.options.friction_method = GX_FRICTION_FIXED_POINT;
        d.options.friction_max_iterations = 5;
        d.options.friction_tolerance = 1e-300;
    }
    return d;
}

static void put_num(FILE *f, double v)
{
    char b[40];
    gx_format_double(v, b);
    fputs(b, f);
}

static void put_vec(FILE *f, const char *key, const double *v)
{
    fprintf(f, "\"%s\":[", key);
    for (int k = 0; k < 3; k++) {
        if (k) fputc(',', f);
        put_num(f, v[k]);
    }
    fputc(']', f);
}

static void put_body(FILE *f, const gx_body_def *b)
{
    fputs("\"mass\":", f);
    put_num(f, b->mass);
    fputs(",\"inertia\":[", f);
    for (int r = 0; r < 3; r++) {
        if (r) fputc(',', f);
        fputc('[', f);
        for (int c = 0; c < 3; c++) {
            if (c) fputc(',', f);
            put_num(f, b->inertia[r][c]);
        }
        fputc(']', f);
    }
    fputs("],", f);
    if (b->has_angular_velocity) { put_vec(f, "angular_velocity", b->angular_velocity); fputc(',', f); }
    fputs("\"active\":{", f);
    put_vec(f, "force", b->force);
    fputc(',', f);
    put_vec(f, "moment", b->moment);
    fputc('}', f);
}

/* The bench's system as a request document, for other engines to time. */
static void emit(const gx_system_def *d, FILE *f)
{
    fputs("{\"carrier\":{", f);
    put_body(f, &d->carrier);
    fputs("},\"loads\":[", f);
    for (size_t i = 0; i < d->n_loads; i++) {
        const gx_load_def *ld = &d->loads[i];
        if (i) fputc(',', f);
        fprintf(f, "{\"name\":\"%s\",", ld->body.name);
        put_body(f, &ld->body);
        fputs(",\"orientation\":{\"quaternion\":[", f);
        for (int k = 0; k < 4; k++) {
            if (k) fputc(',', f);
            put_num(f, ld->quaternion[k]);
        }
        fprintf(f, "]},\"joint\":{\"type\":\"%s\",\"pole\":{", gx_joint_type_name(ld->joint.type));
        put_vec(f, "load", ld->joint.pole_load);
        fputc(',', f);
        put_vec(f, "carrier", ld->joint.pole_carrier);
        fputs("},", f);
        put_vec(f, "axis", ld->joint.axis);
        fputc(',', f);
        put_vec(f, "relative_velocity", ld->joint.relative_velocity);
        fputs("}}", f);
    }
    fputs("],", f);
    put_vec(f, "gravity", d->gravity);
    fputs("}\n", f);
}

static const char *simbody_peer = "build/peer/simbody_peer";

/* Seconds per Simbody solve of the same system, or NaN without the peer. */
static double time_simbody(const gx_system_def *d)
{
    FILE *probe = fopen(simbody_peer, "rb");
    if (!probe) return NAN;
    fclose(probe);
    char path[] = "/tmp/gaussrx-bench-XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) return NAN;
    FILE *f = fdopen(fd, "w");
    emit(d, f);
    fclose(f);
    long k = d->n_loads >= 1024 ? 22 : d->n_loads >= 64 ? 220 : 22000;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s --time %ld %s", simbody_peer, k, path);
    FILE *p = popen(cmd, "r");
    double t = NAN;
    char line[512];
    if (p) {
        while (fgets(line, sizeof line, p)) {
            char *at = strstr(line, "\"seconds_per_solve\":");
            if (at) t = strtod(at + strlen("\"seconds_per_solve\":"), NULL);
        }
        pclose(p);
    }
    remove(path);
    return t;
}

static void free_def(gx_system_def *d)
{
    for (size_t i = 0; i < d->n_loads; i++) free((char *)d->loads[i].body.name);
    free(d->loads);
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median seconds per solve over `reps` repeats of at least `min_s` each. */
static double time_solve(const gx_system *sys, gx_solution *sol, int reps, double min_s)
{
    double t[64];
    if (reps > 64) reps = 64;
    gx_solve(sys, sol, NULL);   /* warm the solution's memory */
    long k = 1;
    for (;;) {
        double t0 = now();
        for (long i = 0; i < k; i++) gx_solve(sys, sol, NULL);
        double dt = now() - t0;
        if (dt >= min_s || k > (1L << 30)) break;
        k *= 2;
    }
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        for (long i = 0; i < k; i++) gx_solve(sys, sol, NULL);
        t[r] = (now() - t0) / (double)k;
    }
    qsort(t, (size_t)reps, sizeof *t, cmp);
    return t[reps / 2];
}

static size_t heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
}

typedef struct row {
    size_t L;
    double t_dense, t_struct, t_fric;
    double bytes_per_load;
    double violation;
    double t_simbody;
    double t_par;               /* structured on every CPU (options.threads "auto") */
    int par_threads;
} row;

static row measure(size_t L, int with_dense, int reps, double min_s)
{
    row r = {L, NAN, NAN, NAN, NAN, NAN, NAN, NAN, 1};
    gx_error err;
    gx_system_def d = make_system(L, 0);
    if (L <= 4096) r.t_simbody = time_simbody(&d);
    size_t h0 = heap_in_use();
    d.options.solver = GX_SOLVER_STRUCTURED;
    gx_system *sys = gx_system_new(&d, &err);
    if (!sys) { fprintf(stderr, "L=%zu: %s at %s\n", L, err.message, err.pointer); exit(1); }
    gx_solution *sol = gx_solution_new();
    r.t_struct = time_solve(sys, sol, reps, min_s);
    r.violation = sol->diagnostics.constraint_violation;
    r.bytes_per_load = (double)(heap_in_use() - h0) / (double)L;
    gx_solution_free(sol);
    gx_system_free(sys);
    if (L >= 256) {   /* below, a solve stays on one thread whatever the option (lib/par.h) */
        d.options.threads = GX_THREADS_AUTO;
        sys = gx_system_new(&d, &err);
        sol = gx_solution_new();
        r.t_par = time_solve(sys, sol, reps, min_s);
        r.par_threads = sol->diagnostics.threads;
        gx_solution_free(sol);
        gx_system_free(sys);
        d.options.threads = 1;
    }
    if (with_dense) {
        d.options.solver = GX_SOLVER_DENSE;
        sys = gx_system_new(&d, &err);
        sol = gx_solution_new();
        r.t_dense = time_solve(sys, sol, reps > 5 && L > 256 ? 3 : reps, min_s);
        gx_solution_free(sol);
        gx_system_free(sys);
    }
    free_def(&d);
    d = make_system(L, 1);
    d.options.solver = GX_SOLVER_STRUCTURED;
    sys = gx_system_new(&d, &err);
    if (!sys) { fprintf(stderr, "L=%zu friction: %s at %s\n", L, err.message, err.pointer); exit(1); }
    sol = gx_solution_new();
    r.t_fric = time_solve(sys, sol, reps, min_s);
    /* one load: its joint is the fixed one, which has no friction (the column shows -) */
    if (!sol->friction.active) r.t_fric = NAN;
    else if (sol->friction.iterations != 5)
        fprintf(stderr, "note: L=%zu ran %d friction iterations\n", L, sol->friction.iterations);
    gx_solution_free(sol);
    gx_system_free(sys);
    free_def(&d);
    return r;
}

static char *read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    rewind(f);
    char *b = malloc((size_t)len + 1);
    *n = fread(b, 1, (size_t)len, f);
    fclose(f);
    return b;
}

static void soyuz_shares(const char *path)
{
    size_t n;
    char *json = read_file(path, &n);
    if (!json) { fprintf(stderr, "no %s\n", path); return; }
    gx_limits lim = {0};
    gx_solution *sol = gx_solution_new();
    gx_buf out = {0, 0, 0};
    enum { REPS = 21 };
    double dec[REPS], slv[REPS], enc[REPS], tot[REPS], solve_only[REPS];
    const int K = 2000;
    gx_error err;
    gx_system *sys = gx_decode(json, n, &lim, &err);
    for (int r = 0; r < REPS; r++) {
        uint64_t d = 0, s = 0, e = 0;
        double t0 = now();
        for (int k = 0; k < K; k++) {
            gx_request_stats st;
            out.len = 0;
            gx_solve_json(json, n, &lim, 0, &out, sol, &st);
            d += st.decode_ns; s += st.solve_ns; e += st.encode_ns;
        }
        tot[r] = (now() - t0) / K;
        dec[r] = 1e-9 * (double)d / K; slv[r] = 1e-9 * (double)s / K; enc[r] = 1e-9 * (double)e / K;
        t0 = now();
        for (int k = 0; k < 20 * K; k++) gx_solve(sys, sol, NULL);
        solve_only[r] = (now() - t0) / (20 * K);
    }
    qsort(dec, REPS, sizeof *dec, cmp); qsort(slv, REPS, sizeof *slv, cmp); qsort(enc, REPS, sizeof *enc, cmp);
    qsort(tot, REPS, sizeof *tot, cmp); qsort(solve_only, REPS, sizeof *solve_only, cmp);
    double sum = dec[REPS / 2] + slv[REPS / 2] + enc[REPS / 2];
    printf("\nSoyuz-like example (%s), medians of %d runs:\n", path, REPS);
    printf("  solve in-process (gx_solve, diagnostics included): %.3f us\n", 1e6 * solve_only[REPS / 2]);
    printf("  JSON request -> JSON response: %.2f us per request (%zu bytes out)\n", 1e6 * tot[REPS / 2], out.len);
    printf("    decode %.2f us (%.0f%%), solve %.2f us (%.0f%%), encode %.2f us (%.0f%%)\n", 1e6 * dec[REPS / 2],
           100 * dec[REPS / 2] / sum, 1e6 * slv[REPS / 2], 100 * slv[REPS / 2] / sum, 1e6 * enc[REPS / 2],
           100 * enc[REPS / 2] / sum);
    gx_system_free(sys);
    gx_solution_free(sol);
    gx_buf_free(&out);
    free(json);
}

/* The Soyuz-like example with Coulomb friction in its four ball joints (μ 0.1,
   r_f 0.2 m) and each booster spinning 0.3 rad/s about its axis relative to the
   core, so that the turning channels slip and five fixed-point iterations are
   five solves: issue 5's "with five friction iterations" target, in-process. */
static void soyuz_friction(const char *path)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) { fprintf(stderr, "%s: %s\n", path, je.text); return; }
    json_t *w0 = json_object_get(json_object_get(root, "carrier"), "angular_velocity");
    size_t i;
    json_t *load;
    json_array_foreach(json_object_get(root, "loads"), i, load) {
        double w[3];
        for (int k = 0; k < 3; k++) w[k] = w0 ? json_number_value(json_array_get(w0, (size_t)k)) : 0.0;
        w[0] += 0.3;   /* identity orientations: own axes are the core's */
        json_object_set_new(load, "angular_velocity", json_pack("[fff]", w[0], w[1], w[2]));
        json_object_set_new(json_object_get(load, "joint"), "friction",
                            json_pack("{s:f,s:f}", "coefficient", 0.1, "radius", 0.2));
    }
    json_object_set_new(root, "options",
                        json_pack("{s:{s:s,s:i,s:f}}", "friction", "method", "fixed_point", "max_iterations", 5,
                                  "tolerance", 1e-300));
    char *text = json_dumps(root, JSON_COMPACT);
    json_decref(root);
    gx_limits lim = {0};
    gx_error err;
    gx_system *sys = text ? gx_decode(text, strlen(text), &lim, &err) : NULL;
    free(text);
    if (!sys) { fprintf(stderr, "soyuz with friction: %s at %s\n", err.message, err.pointer); return; }
    gx_solution *sol = gx_solution_new();
    double t = time_solve(sys, sol, 21, 0.05);
    printf("  with friction in the 4 ball joints, 5 fixed-point iterations (%d ran, history recorded): %.3f us\n",
           sol->friction.iterations, 1e6 * t);
    gx_system_free(sys);
    gx_solution_free(sol);
}

/* The fitted exponent of the structured time over L >= 256, on one thread
   or (par) on every CPU. */
static void print_exponent(const row *rows, int nr, int par)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int k = 0; k < nr; k++) {
        double t = par ? rows[k].t_par : rows[k].t_struct;
        if (rows[k].L < 256 || isnan(t)) continue;
        double x = log((double)rows[k].L), y = log(t);
        sx += x; sy += y; sxx += x * x; sxy += x * y; m++;
    }
    if (m >= 2)
        printf("structured time ~ L^%.3f over L >= 256 (%s)\n", (m * sxy - sx * sy) / (m * sxx - sx * sx),
               par ? "all CPUs" : "one thread");
}

static const char usage_text[] =
    "usage: bench [--quick] [--max-loads N] [--soyuz FILE] [--soyuz-only]   (the table; about a minute)\n"
    "       bench --profile L K [friction] [threads N]   (K solves of the table's L-load system)\n"
    "       bench --profile-file FILE K                  (K solves of a request document's system)\n"
    "       bench --emit L FILE                          (the L-load system as a request document)\n";

/* A count on the command line: digits only, at least min. */
static int count_arg(const char *s, unsigned long min, unsigned long *out)
{
    char *end;
    if (!s || !*s || *s == '-') return -1;
    unsigned long v = strtoul(s, &end, 10);
    if (*end || v < min) return -1;
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    size_t max_loads = 1000000;
    int quick = 0, soyuz_only = 0;
    const char *soyuz = "examples/soyuz.json";
    unsigned long n_loads, n_reps;
    if (argc == 4 && !strcmp(argv[1], "--emit")) {
        if (count_arg(argv[2], 1, &n_loads)) { fputs(usage_text, stderr); return 2; }
        gx_system_def d = make_system(n_loads, 0);
        FILE *f = fopen(argv[3], "w");
        if (!f) { perror(argv[3]); return 1; }
        emit(&d, f);
        fclose(f);
        free_def(&d);
        return 0;
    }
    if (argc >= 4 && !strcmp(argv[1], "--profile")) {
        int friction = 0;
        unsigned threads = 1;
        unsigned long t;
        if (count_arg(argv[2], 1, &n_loads) || count_arg(argv[3], 1, &n_reps)) { fputs(usage_text, stderr); return 2; }
        for (int i = 4; i < argc; i++) {
            if (!strcmp(argv[i], "friction")) friction = 1;
            else if (!strcmp(argv[i], "threads") && i + 1 < argc && !count_arg(argv[i + 1], 0, &t) && t <= GX_THREADS_MAX) {
                threads = (unsigned)t;
                i++;
            } else { fputs(usage_text, stderr); return 2; }
        }
        gx_system_def d = make_system(n_loads, friction);
        d.options.threads = threads;
        gx_error err;
        gx_system *sys = gx_system_new(&d, &err);
        if (!sys) { fprintf(stderr, "L=%lu: %s at %s\n", n_loads, err.message, err.pointer); return 1; }
        gx_solution *sol = gx_solution_new();
        long k = (long)n_reps;
        /* the first solve grows the solution's memory (page faults): timed apart */
        double t0 = now();
        if (gx_solve(sys, sol, &err) != GX_OK) { fprintf(stderr, "L=%lu: %s\n", n_loads, err.message); return 1; }
        double first = now() - t0;
        t0 = now();
        for (long i = 1; i < k; i++) gx_solve(sys, sol, NULL);
        double warm = k > 1 ? (now() - t0) / (double)(k - 1) : first;
        printf("%.3e s per solve (refinement steps %d, residual %.2e, condition estimate %.3g, %d thread%s; the "
               "first solve %.3e s)\n",
               warm, sol->diagnostics.refinement_steps, sol->diagnostics.residual,
               sol->diagnostics.condition_estimate, sol->diagnostics.threads, sol->diagnostics.threads > 1 ? "s" : "",
               first);
        for (size_t w = 0; w < sol->n_warnings; w++)
            printf("warning %s: %s\n", sol->warnings[w].code, sol->warnings[w].message);
        gx_solution_free(sol);
        gx_system_free(sys);
        free_def(&d);
        return 0;
    }
    if (argc == 4 && !strcmp(argv[1], "--profile-file")) {
        if (count_arg(argv[3], 1, &n_reps)) { fputs(usage_text, stderr); return 2; }
        size_t n;
        char *json = read_file(argv[2], &n);
        gx_limits lim = {0};
        gx_error err;
        gx_system *sys = json ? gx_decode(json, n, &lim, &err) : NULL;
        if (!sys) { fprintf(stderr, "%s: cannot decode\n", argv[2]); return 1; }
        gx_solution *sol = gx_solution_new();
        long k = (long)n_reps;
        double t0 = now();
        for (long i = 0; i < k; i++) gx_solve(sys, sol, NULL);
        printf("%.3e s per solve\n", (now() - t0) / (double)k);
        gx_solution_free(sol);
        gx_system_free(sys);
        free(json);
        return 0;
    }
    for (int i = 1; i < argc; i++) {
        unsigned long v;
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--max-loads") && i + 1 < argc && !count_arg(argv[i + 1], 1, &v)) {
            max_loads = v;
            i++;
        } else if (!strcmp(argv[i], "--soyuz") && i + 1 < argc) soyuz = argv[++i];
        else if (!strcmp(argv[i], "--soyuz-only")) soyuz_only = 1;
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(usage_text, stdout);
            return 0;
        } else {
            /* an unknown or malformed option, not a minute-long table run without it */
            fprintf(stderr, "bench: unexpected argument '%s'\n%s", argv[i], usage_text);
            return 2;
        }
    }
    if (soyuz_only) {
        soyuz_shares(soyuz);
        soyuz_friction(soyuz);
        return 0;
    }
    static const size_t sizes[] = {1, 4, 16, 64, 256, 1024, 4096, 16384, 65536, 262144, 1000000};
    printf("gaussrx %s bench: medians of repeated runs in one process (seconds per solve)\n", GX_VERSION);
    printf("%9s %12s %12s %10s %10s %12s %10s %12s %10s %16s %8s %8s\n", "L", "dense", "structured", "dense/str",
           "us/load", "5 friction", "B/load", "simbody", "simb/str", "all CPUs", "speedup", "us/load");
    row rows[16];
    int nr = 0;
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes && sizes[k] <= max_loads; k++) {
        size_t L = sizes[k];
        int dense = L <= (quick ? 256 : 1024);
        int reps = L >= 65536 ? 5 : 11;
        row r = measure(L, dense, reps, L >= 65536 ? 0.0 : (quick ? 0.002 : 0.01));
        rows[nr++] = r;
        char dstr[16] = "-", ratio[16] = "-", sstr[16] = "-", sratio[16] = "-", pstr[24] = "-", pratio[16] = "-",
             pload[16] = "-", fstr[16] = "-";
        if (!isnan(r.t_fric)) snprintf(fstr, sizeof fstr, "%.3e", r.t_fric);
        if (!isnan(r.t_par)) {
            snprintf(pstr, sizeof pstr, "%.3e (%d)", r.t_par, r.par_threads);
            snprintf(pratio, sizeof pratio, "%.2f", r.t_struct / r.t_par);
            snprintf(pload, sizeof pload, "%.4f", 1e6 * r.t_par / (double)L);
        }
        if (!isnan(r.t_dense)) {
            snprintf(dstr, sizeof dstr, "%.3e", r.t_dense);
            snprintf(ratio, sizeof ratio, "%.1f", r.t_dense / r.t_struct);
        }
        if (!isnan(r.t_simbody)) {
            snprintf(sstr, sizeof sstr, "%.3e", r.t_simbody);
            snprintf(sratio, sizeof sratio, "%.1f", r.t_simbody / r.t_struct);
        }
        printf("%9zu %12s %12.3e %10s %10.4f %12s %10.0f %12s %10s %16s %8s %8s\n", L, dstr, r.t_struct, ratio,
               1e6 * r.t_struct / (double)L, fstr, r.bytes_per_load, sstr, sratio, pstr, pratio, pload);
        fflush(stdout);
    }
    print_exponent(rows, nr, 0);
    print_exponent(rows, nr, 1);
    soyuz_shares(soyuz);
    soyuz_friction(soyuz);
    return 0;
}
