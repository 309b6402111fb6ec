/* The request codec (request-format.md): the parsed tree (jsonp.c) into a
   gx_system_def, with the schema's rules — types, required and unknown
   fields — reported by JSON pointer, then gx_system_new() for the physics.
   jsonp rather than jansson: parsing was 80 % of a request (make bench). */
#include "internal.h"

#include "jsonp.h"
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static inline int is_type(const jp_value *v, jp_type t) { return v && v->type == t; }
static inline int is_object(const jp_value *v) { return is_type(v, JP_OBJECT); }
static inline int is_array(const jp_value *v) { return is_type(v, JP_ARRAY); }
static inline int is_number(const jp_value *v) { return is_type(v, JP_NUMBER); }
static inline int is_string(const jp_value *v) { return is_type(v, JP_STRING); }
static inline int is_boolean(const jp_value *v) { return is_type(v, JP_TRUE) || is_type(v, JP_FALSE); }
static inline int is_true(const jp_value *v) { return is_type(v, JP_TRUE); }
static inline size_t count(const jp_value *v) { return v ? v->n : 0; }
static inline double number(const jp_value *v) { return v->u.num; }
static inline const char *text(const jp_value *v) { return v->u.str; }

/* Where the decoder is, as a path of keys and indices: pushed and popped on
   every field, written out as a JSON pointer only when something fails. */
#define PATH_MAX_DEPTH 32

typedef struct dec {
    gx_error *err;
    struct step { const char *key; size_t index; } path[PATH_MAX_DEPTH];   /* key NULL: index */
    size_t depth;
    char ptr[GX_POINTER_MAX];   /* rendered by render() */
} dec;


static void dec_init(dec *d, gx_error *err)
{
    d->err = err;
    d->depth = 0;
}

static size_t push_key(dec *d, const char *key)
{
    size_t saved = d->depth;
    if (d->depth < PATH_MAX_DEPTH) d->path[d->depth] = (struct step){key, 0};
    d->depth++;
    return saved;
}

static size_t push_index(dec *d, size_t i)
{
    size_t saved = d->depth;
    if (d->depth < PATH_MAX_DEPTH) d->path[d->depth] = (struct step){NULL, i};
    d->depth++;
    return saved;
}

static void pop(dec *d, size_t saved) { d->depth = saved; }

/* The path as a JSON pointer (RFC 6901: '~' as "~0", '/' as "~1"), cut at
   GX_POINTER_MAX: a key is cut off where the room ends, an index that does not
   fit is left out. */
static const char *render(dec *d)
{
    size_t len = 0, n = d->depth < PATH_MAX_DEPTH ? d->depth : PATH_MAX_DEPTH;
    for (size_t k = 0; k < n; k++) {
        const char *key = d->path[k].key;
        if (key) {
            char *p = d->ptr + len;
            size_t room = sizeof d->ptr - len;
            if (room > 1) { *p++ = '/'; room--; }
            for (; *key && room > 2; key++) {
                if (*key == '~' || *key == '/') { *p++ = '~'; *p++ = *key == '~' ? '0' : '1'; room -= 2; }
                else { *p++ = *key; room--; }
            }
            len = (size_t)(p - d->ptr);
        } else {
            char tmp[24];
            int m = 0;
            size_t i = d->path[k].index;
            do { tmp[m++] = (char)('0' + i % 10); i /= 10; } while (i);
            if (len + (size_t)m + 2 > sizeof d->ptr) continue;
            d->ptr[len++] = '/';
            while (m) d->ptr[len++] = tmp[--m];
        }
    }
    d->ptr[len] = '\0';
    return d->ptr;
}

static int fail(dec *d, const char *what)
{
    const char *ptr = render(d);
    gx_fail(d->err, GX_INVALID_REQUEST, ptr, "%s: %s", ptr[0] ? ptr : "(document)", what);
    return -1;
}

/* Only the listed keys: a misspelt "gravty" must not pass silently. */
static int only_keys(dec *d, const jp_value *obj, const char *const *keys)
{
    for (uint32_t m = 0; m < obj->n; m++) {
        const char *k = obj->u.members[m].key;
        int ok = 0;
        for (const char *const *p = keys; *p; p++)
            if ((*p)[0] == k[0] && !strcmp(*p, k)) { ok = 1; break; }
        if (!ok) {
            size_t s = push_key(d, k);
            fail(d, "unknown field");
            pop(d, s);
            return -1;
        }
    }
    return 0;
}

static int get_number(dec *d, const jp_value *v, double *out)
{
    if (!is_number(v)) return fail(d, "must be a number");
    *out = number(v);
    return 0;
}

static int get_vec(dec *d, const jp_value *v, double *out, size_t n)
{
    if (!is_array(v) || count(v) != n) {
        char what[48];
        snprintf(what, sizeof what, "must be an array of %zu numbers", n);
        return fail(d, what);
    }
    for (size_t i = 0; i < n; i++) {
        size_t s = push_index(d, i);
        if (get_number(d, jp_at(v, i), out + i)) return -1;
        pop(d, s);
    }
    return 0;
}

static int get_mat3(dec *d, const jp_value *v, double (*m)[3])
{
    if (!is_array(v) || count(v) != 3) return fail(d, "must be 3 rows of 3 numbers");
    for (size_t i = 0; i < 3; i++) {
        size_t s = push_index(d, i);
        if (get_vec(d, jp_at(v, i), m[i], 3)) return -1;
        pop(d, s);
    }
    return 0;
}

/* Field helpers: look up key, push it, run, pop. */
#define FIELD(d, obj, key, var) const jp_value *var = jp_get(obj, key)

static inline int opt_vec(dec *d, const jp_value *obj, const char *key, double *out, int *present)
{
    FIELD(d, obj, key, v);
    if (present) *present = v != NULL;
    if (!v) return 0;
    size_t s = push_key(d, key);
    int rc = get_vec(d, v, out, 3);
    pop(d, s);
    return rc;
}

static inline int need(dec *d, const jp_value *obj, const char *key, const jp_value **out)
{
    *out = jp_get(obj, key);
    if (*out) return 0;
    size_t s = push_key(d, key);
    fail(d, "required field missing");
    pop(d, s);
    return -1;
}

static int get_object(dec *d, const jp_value *v, const char *const *keys)
{
    if (!is_object(v)) return fail(d, "must be an object");
    return only_keys(d, v, keys);
}

static int get_inertia(dec *d, const jp_value *v, double (*I)[3])
{
    memset(I, 0, 9 * sizeof(double));
    if (is_array(v) && count(v) == 3 && is_number(jp_at(v, 0))) {
        double diag[3];
        if (get_vec(d, v, diag, 3)) return -1;
        for (int k = 0; k < 3; k++) I[k][k] = diag[k];
        return 0;
    }
    if (!is_array(v) || count(v) != 3) return fail(d, "must be 3 numbers (diagonal) or 3 rows of 3 numbers");
    return get_mat3(d, v, I);
}

static int get_pair(dec *d, const jp_value *body, const char *key, const char *k1, const char *k2, double *v1, double *v2)
{
    static const char *const active_keys[] = {"force", "moment", NULL};
    static const char *const free_keys[] = {"linear", "angular", NULL};
    const jp_value *v = jp_get(body, key);
    size_t s = push_key(d, key);
    int rc = get_object(d, v, !strcmp(k1, "force") ? active_keys : free_keys) || opt_vec(d, v, k1, v1, NULL) ||
             opt_vec(d, v, k2, v2, NULL);
    pop(d, s);
    return rc;
}

static int get_body(dec *d, const jp_value *v, gx_body_def *b, int is_load)
{
    static const char *const carrier_keys[] = {"name", "mass", "inertia", "angular_velocity", "active",
                                               "free_acceleration", NULL};
    static const char *const load_keys[] = {"name", "mass", "inertia", "angular_velocity", "active",
                                            "free_acceleration", "orientation", "joint", NULL};
    if (get_object(d, v, is_load ? load_keys : carrier_keys)) return -1;
    const jp_value *x;
    if ((x = jp_get(v, "name")) || is_load) {
        if (need(d, v, "name", &x)) return -1;
        size_t s = push_key(d, "name");
        if (!is_string(x)) return fail(d, "must be a string");
        if (!count(x)) return fail(d, "must not be empty");
        if (strlen(text(x)) != count(x)) return fail(d, "must not contain NUL");
        b->name = text(x);
        pop(d, s);
    }
    if (need(d, v, "mass", &x)) return -1;
    size_t s = push_key(d, "mass");
    if (get_number(d, x, &b->mass)) return -1;
    pop(d, s);
    if (need(d, v, "inertia", &x)) return -1;
    s = push_key(d, "inertia");
    if (get_inertia(d, x, b->inertia)) return -1;
    pop(d, s);
    if (opt_vec(d, v, "angular_velocity", b->angular_velocity, &b->has_angular_velocity)) return -1;
    const jp_value *act = jp_get(v, "active"), *fa = jp_get(v, "free_acceleration");
    if (act && fa) {
        s = push_key(d, "free_acceleration");
        return fail(d, "give either \"active\" or \"free_acceleration\", not both");
    }
    b->motion = fa ? GX_MOTION_FREE_ACCELERATION : GX_MOTION_ACTIVE;
    if (act && get_pair(d, v, "active", "force", "moment", b->force, b->moment)) return -1;
    if (fa && get_pair(d, v, "free_acceleration", "linear", "angular", b->linear, b->angular)) return -1;
    return 0;
}

static int get_orientation(dec *d, const jp_value *v, gx_load_def *ld)
{
    static const char *const q_keys[] = {"quaternion", NULL};
    if (is_object(v)) {
        const jp_value *q;
        if (only_keys(d, v, q_keys) || need(d, v, "quaternion", &q)) return -1;
        size_t s = push_key(d, "quaternion");
        if (get_vec(d, q, ld->quaternion, 4)) return -1;
        pop(d, s);
        ld->orientation_kind = GX_ORIENTATION_QUATERNION;
        return 0;
    }
    if (!is_array(v)) return fail(d, "must be 3 rows of 3 numbers or {\"quaternion\": [w, x, y, z]}");
    ld->orientation_kind = GX_ORIENTATION_MATRIX;
    return get_mat3(d, v, ld->orientation);
}

static int get_directions(dec *d, const jp_value *obj, const char *key, double (*out)[3], int *n)
{
    const jp_value *v = jp_get(obj, key);
    *n = 0;
    if (!v) return 0;
    size_t s = push_key(d, key);
    if (!is_array(v) || count(v) > 3) return fail(d, "must be an array of 0 to 3 directions");
    for (size_t k = 0; k < count(v); k++) {
        size_t s2 = push_index(d, k);
        if (get_vec(d, jp_at(v, k), out[k], 3)) return -1;
        pop(d, s2);
    }
    *n = (int)count(v);
    pop(d, s);
    return 0;
}

static int joint_type(dec *d, const jp_value *v, gx_joint_type *t)
{
    if (!is_string(v)) return fail(d, "must be a string");
    for (int k = 0; k < GX_JOINT_TYPE_COUNT; k++)
        if (!strcmp(text(v), gx_joint_type_name((gx_joint_type)k))) { *t = (gx_joint_type)k; return 0; }
    return fail(d, "must be one of fixed, spherical, revolute, prismatic, cylindrical, planar, custom");
}

static int get_friction(dec *d, const jp_value *v, gx_joint_def *j)
{
    static const char *const keys[] = {"coefficient", "radius", NULL};
    const jp_value *x;
    if (get_object(d, v, keys) || need(d, v, "coefficient", &x)) return -1;
    size_t s = push_key(d, "coefficient");
    if (get_number(d, x, &j->friction_coefficient)) return -1;
    pop(d, s);
    if ((x = jp_get(v, "radius"))) {
        s = push_key(d, "radius");
        if (get_number(d, x, &j->friction_radius)) return -1;
        pop(d, s);
    }
    j->has_friction = 1;
    return 0;
}

static int get_joint(dec *d, const jp_value *v, gx_joint_def *j)
{
    static const char *const keys[] = {"type", "pole", "axis", "constrained", "relative_velocity", "friction", NULL};
    static const char *const pole_keys[] = {"load", "carrier", NULL};
    static const char *const con_keys[] = {"translation", "rotation", NULL};
    const jp_value *x, *y;
    if (get_object(d, v, keys) || need(d, v, "type", &x)) return -1;
    size_t s = push_key(d, "type");
    if (joint_type(d, x, &j->type)) return -1;
    pop(d, s);
    if (need(d, v, "pole", &x)) return -1;
    s = push_key(d, "pole");
    if (get_object(d, x, pole_keys) || need(d, x, "load", &y) || need(d, x, "carrier", &y) ||
        opt_vec(d, x, "load", j->pole_load, NULL) || opt_vec(d, x, "carrier", j->pole_carrier, NULL))
        return -1;
    pop(d, s);
    if (opt_vec(d, v, "axis", j->axis, &j->has_axis) || opt_vec(d, v, "relative_velocity", j->relative_velocity, NULL))
        return -1;
    x = jp_get(v, "constrained");
    if (j->type == GX_JOINT_CUSTOM && need(d, v, "constrained", &x)) return -1;
    if (x) {
        s = push_key(d, "constrained");
        if (j->type != GX_JOINT_CUSTOM) return fail(d, "only a custom joint takes \"constrained\"");
        if (get_object(d, x, con_keys) || get_directions(d, x, "translation", j->translation, &j->n_translation) ||
            get_directions(d, x, "rotation", j->rotation, &j->n_rotation))
            return -1;
        if (j->n_translation + j->n_rotation == 0) return fail(d, "needs at least one direction in all");
        pop(d, s);
    }
    if ((x = jp_get(v, "friction"))) {
        s = push_key(d, "friction");
        if (get_friction(d, x, j)) return -1;
        pop(d, s);
    }
    return 0;
}

static int get_load(dec *d, const jp_value *v, gx_load_def *ld)
{
    gx_load_def_init(ld);
    if (get_body(d, v, &ld->body, 1)) return -1;
    const jp_value *x = jp_get(v, "orientation");
    if (x) {
        size_t s = push_key(d, "orientation");
        if (get_orientation(d, x, ld)) return -1;
        pop(d, s);
    }
    if (need(d, v, "joint", &x)) return -1;
    size_t s = push_key(d, "joint");
    if (get_joint(d, x, &ld->joint)) return -1;
    pop(d, s);
    return 0;
}

static int enum_of(dec *d, const jp_value *v, const char *const *names, int *out, const char *what)
{
    if (!is_string(v)) return fail(d, "must be a string");
    for (int k = 0; names[k]; k++)
        if (!strcmp(names[k], text(v))) { *out = k; return 0; }
    return fail(d, what);
}

static int get_friction_options(dec *d, const jp_value *v, gx_options *o)
{
    static const char *const keys[] = {"tolerance", "max_iterations", "method", NULL};
    static const char *const methods[] = {"accelerated", "fixed_point", NULL};
    if (get_object(d, v, keys)) return -1;
    const jp_value *x;
    size_t s;
    if ((x = jp_get(v, "tolerance"))) {
        s = push_key(d, "tolerance");
        if (get_number(d, x, &o->friction_tolerance)) return -1;
        if (!(o->friction_tolerance > 0)) return fail(d, "must be > 0");
        pop(d, s);
    }
    if ((x = jp_get(v, "max_iterations"))) {
        s = push_key(d, "max_iterations");
        /* JSON has one number type: 100.0 is the integer 100, as JSON Schema reads it */
        double it = is_number(x) ? number(x) : 0.5;
        if (!is_number(x) || it != floor(it)) return fail(d, "must be an integer");
        if (it < 1 || it > 10000) return fail(d, "must be 1 to 10000");
        o->friction_max_iterations = (int)it;
        pop(d, s);
    }
    if ((x = jp_get(v, "method"))) {
        int m;
        s = push_key(d, "method");
        if (enum_of(d, x, methods, &m, "must be \"fixed_point\" or \"accelerated\"")) return -1;
        o->friction_method = (gx_friction_method)m;
        pop(d, s);
    }
    return 0;
}

static int get_release(dec *d, const jp_value *v, gx_options *o, const char ***names)
{
    if (is_string(v)) {
        if (strcmp(text(v), "all")) return fail(d, "must be \"all\" or a list of load names");
        o->release_all = 1;
        return 0;
    }
    if (!is_array(v) || count(v) == 0) return fail(d, "must be \"all\" or a non-empty list of load names");
    size_t n = count(v);
    *names = calloc(n, sizeof **names);
    if (!*names) { gx_fail(d->err, GX_INTERNAL, "", "out of memory"); return -1; }
    for (size_t k = 0; k < n; k++) {
        const jp_value *x = jp_at(v, k);
        size_t s = push_index(d, k);
        if (!is_string(x) || !count(x)) return fail(d, "must be a non-empty load name");
        (*names)[k] = text(x);
        pop(d, s);
    }
    o->n_release = n;
    o->release = *names;
    return 0;
}

/* options.threads: 1 to GX_THREADS_MAX, or "auto" (the CPUs); then no more
   than the caller allows (gx_limits.max_threads), which a daemon sets. */
static int get_threads(dec *d, const jp_value *x, const gx_limits *lim, gx_options *o)
{
    unsigned t;
    if (is_string(x)) {
        if (strcmp(text(x), "auto") != 0) return fail(d, "must be an integer 1 to 64 or \"auto\"");
        t = gx_cpus();
    } else {
        double v = is_number(x) ? number(x) : 0.5;
        if (!is_number(x) || v != floor(v)) return fail(d, "must be an integer 1 to 64 or \"auto\"");
        if (v < 1 || v > GX_THREADS_MAX) return fail(d, "must be 1 to 64");
        t = (unsigned)v;
    }
    unsigned most = lim && lim->max_threads ? lim->max_threads : 1;
    o->threads = t < most ? t : most;
    return 0;
}

static int get_options(dec *d, const jp_value *v, const gx_limits *lim, gx_options *o, const char ***names)
{
    static const char *const keys[] = {"friction", "solver", "release", "include_matrix", "threads", NULL};
    static const char *const solvers[] = {"auto", "dense", "structured", NULL};
    if (get_object(d, v, keys)) return -1;
    const jp_value *x;
    size_t s;
    if ((x = jp_get(v, "friction"))) {
        s = push_key(d, "friction");
        if (get_friction_options(d, x, o)) return -1;
        pop(d, s);
    }
    if ((x = jp_get(v, "solver"))) {
        int k;
        s = push_key(d, "solver");
        if (enum_of(d, x, solvers, &k, "must be \"auto\", \"dense\" or \"structured\"")) return -1;
        o->solver = (gx_solver_kind)k;
        pop(d, s);
    }
    if ((x = jp_get(v, "release"))) {
        s = push_key(d, "release");
        if (get_release(d, x, o, names)) return -1;
        pop(d, s);
    }
    if ((x = jp_get(v, "include_matrix"))) {
        s = push_key(d, "include_matrix");
        if (!is_boolean(x)) return fail(d, "must be true or false");
        o->include_matrix = is_true(x);
        pop(d, s);
    }
    if ((x = jp_get(v, "threads"))) {
        s = push_key(d, "threads");
        if (get_threads(d, x, lim, o)) return -1;
        pop(d, s);
    }
    return 0;
}

static int decode_def(dec *d, const jp_value *root, const gx_limits *lim, gx_system_def *def, const char ***names)
{
    static const char *const keys[] = {"carrier", "loads", "gravity", "options", NULL};
    const jp_value *x;
    if (get_object(d, root, keys) || need(d, root, "carrier", &x)) return -1;
    size_t s = push_key(d, "carrier");
    if (get_body(d, x, &def->carrier, 0)) return -1;
    pop(d, s);
    if (need(d, root, "loads", &x)) return -1;
    s = push_key(d, "loads");
    if (!is_array(x)) return fail(d, "must be an array of loads");
    size_t n = count(x);
    if (n == 0) return fail(d, "must hold at least one load");
    if (lim && lim->max_loads && n > lim->max_loads) {
        gx_fail(d->err, GX_TOO_LARGE, render(d), "/loads: %zu loads is more than the limit of %zu", n, lim->max_loads);
        return -1;
    }
    def->loads = malloc(n * sizeof *def->loads);
    if (!def->loads) { gx_fail(d->err, GX_INTERNAL, "", "out of memory"); return -1; }
    def->n_loads = n;
    for (size_t i = 0; i < n; i++) {
        size_t s2 = push_index(d, i);
        if (get_load(d, jp_at(x, i), &def->loads[i])) return -1;
        pop(d, s2);
    }
    pop(d, s);
    if (opt_vec(d, root, "gravity", def->gravity, NULL)) return -1;
    if ((x = jp_get(root, "options"))) {
        s = push_key(d, "options");
        if (get_options(d, x, lim, &def->options, names)) return -1;
        pop(d, s);
    }
    return 0;
}

static gx_system *decode_tree(const jp_value *root, const gx_limits *lim, gx_error *err)
{
    dec d;
    dec_init(&d, err);
    gx_system_def def;
    gx_system_def_init(&def);
    const char **names = NULL;
    gx_system *sys = NULL;
    if (!decode_def(&d, root, lim, &def, &names)) sys = gx_system_new(&def, err);
    free(def.loads);
    free(names);
    return sys;
}

static jp_doc *parse(const char *json, size_t len, gx_error *err)
{
    jp_error je;
    jp_doc *doc = json ? jp_parse(json, len, &je) : NULL;
    if (!doc) {
        /* the parser says so when memory, not the document, ran out */
        int oom = json && !strcmp(je.text, "out of memory");
        gx_fail(err, oom ? GX_INTERNAL : GX_MALFORMED_JSON, "", "%s", json ? je.text : "no document");
        if (err) { err->line = json && je.line > 0 ? je.line : 1; err->column = json && je.column > 0 ? je.column : 1; }
    }
    return doc;
}

gx_system *gx_decode(const char *json, size_t len, const gx_limits *lim, gx_error *err)
{
    gx_error local;
    if (!err) err = &local;
    gx_error_clear(err);
    jp_doc *doc = parse(json, len, err);
    if (!doc) return NULL;
    gx_system *sys = decode_tree(jp_root(doc), lim, err);
    jp_free(doc);
    return sys;
}

/* ---------------------------------------------------------------- batches
 *
 * A large batch is parsed in slices on several threads: the text between
 * "[" and "]" of {"cases": [...]} is cut at commas that look like they part
 * two cases, and each slice is parsed as the inside of an array
 * (jp_parse_items). The cut points are guesses, but the result does not rest
 * on them: a slice that parses from a true case boundary to the end as whole
 * values separated by commas ends at a true boundary too, so when every slice
 * parses, the document is {"cases": [slice, slice, ...]}, well-formed, with
 * exactly these cases. When any slice fails, or the document is not plainly
 * {"cases": [...]}, the whole document is parsed in one piece as before, and
 * its first error (message, line, column) is the one reported. */

#define SLICES_MAX 16
#define PARALLEL_MIN_BYTES ((size_t)1 << 20)   /* smaller batches: one piece */

typedef struct slice {
    const char *beg;
    size_t len;
    jp_doc *doc;        /* root: the implicit array of its cases */
    jp_error err;
    size_t first;       /* index of its first case in the batch */
} slice;

struct gx_batch {
    jp_doc *doc;                  /* parsed in one piece, or NULL */
    const jp_value *cases;        /* ... its cases */
    size_t n;
    size_t n_slices;
    slice slices[SLICES_MAX];
};

static int json_ws(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

/* [*a, *z): the inside of the cases array of a document that is, whitespace
   aside, exactly {"cases":[...]}. 0 if it is not. */
static int cases_span(const char *json, size_t len, size_t *a, size_t *z)
{
    size_t p = 0, q = len;
    while (p < len && json_ws(json[p])) p++;
    if (p == len || json[p] != '{') return 0;
    for (p++; p < len && json_ws(json[p]); p++) {}
    if (len - p < 7 || memcmp(json + p, "\"cases\"", 7)) return 0;
    for (p += 7; p < len && json_ws(json[p]); p++) {}
    if (p == len || json[p] != ':') return 0;
    for (p++; p < len && json_ws(json[p]); p++) {}
    if (p == len || json[p] != '[') return 0;
    p++;
    while (q > p && json_ws(json[q - 1])) q--;
    if (q == p || json[q - 1] != '}') return 0;
    for (q--; q > p && json_ws(json[q - 1]); q--) {}
    if (q == p || json[q - 1] != ']') return 0;
    *a = p;
    *z = q - 1;
    return 1;
}

/* From i (outside strings, depth 0) to at most end: the first ',' at depth 0
   (*comma = 1) or the first close that takes the depth below 0 (*comma = 0),
   strings skipped; end if neither comes first. */
static size_t scan_top(const char *s, size_t i, size_t end, int *comma)
{
    long depth = 0;
    *comma = 0;
    while (i < end) {
        char c = s[i];
        if (c == '"') {
            for (i++; i < end && s[i] != '"'; i++)
                if (s[i] == '\\') i++;
            if (i >= end) return end;
        } else if (c == '{' || c == '[') {
            depth++;
        } else if (c == '}' || c == ']') {
            if (--depth < 0) return i;
        } else if (c == ',' && depth == 0) {
            *comma = 1;
            return i;
        }
        i++;
    }
    return end;
}

/* Does the comma at c look like it parts two cases? Between '}' and '{', and
   what follows stays at depth ≥ 0 for window bytes, or up to z exactly (a
   comma between two loads of one case fails this at the loads' ']'). */
static int looks_like_boundary(const char *s, size_t c, size_t z, size_t window)
{
    size_t i = c;
    while (i > 0 && json_ws(s[i - 1])) i--;
    if (i == 0 || s[i - 1] != '}') return 0;
    for (i = c + 1; i < z && json_ws(s[i]); i++) {}
    if (i == z || s[i] != '{') return 0;
    size_t end = z - i > window ? i + window : z, at = i;
    for (;;) {
        int comma;
        at = scan_top(s, at, end, &comma);
        if (at >= end) return 1;        /* the window passed without a close */
        if (!comma) return at == z;     /* a close: only the array's own */
        at++;
    }
}

static void *parse_slice(void *arg)
{
    slice *sl = arg;
    /* the implicit array stands for "[", and "{" of the document is not there */
    sl->doc = jp_parse_items(sl->beg, sl->len, JP_MAX_DEPTH - 1, NULL, &sl->err);
    return NULL;
}

static void free_slices(gx_batch *b)
{
    for (size_t k = 0; k < b->n_slices; k++) jp_free(b->slices[k].doc);
    b->n_slices = 0;
}

/* The fast path: 1 with b's slices parsed, 0 to parse in one piece instead. */
static int parse_sliced(gx_batch *b, const char *json, size_t len, unsigned threads)
{
    size_t a, z;
    if (threads < 2 || len < PARALLEL_MIN_BYTES || !cases_span(json, len, &a, &z)) return 0;
    if (threads > SLICES_MAX) threads = SLICES_MAX;
    while (a < z && json_ws(json[a])) a++;
    int comma;
    size_t first_end = scan_top(json, a, z, &comma);   /* the first case's size guides the guesses */
    if (!comma) return 0;
    size_t window = 2 * (first_end - a) + 4096;
    size_t cuts[SLICES_MAX], n_cuts = 0, from = first_end;
    for (unsigned k = 1; k < threads; k++) {
        size_t guess = a + (z - a) / threads * k;
        size_t c = guess > from ? guess : from;
        size_t stop = z - c > (z - a) / threads ? c + (z - a) / threads : z;   /* else no cut here */
        const char *hit = NULL;
        while (c < stop && (hit = memchr(json + c, ',', stop - c)) != NULL) {
            c = (size_t)(hit - json);
            if (looks_like_boundary(json, c, z, window)) break;
            c++;
            hit = NULL;
        }
        if (!hit) continue;
        cuts[n_cuts++] = c;
        from = c + 1;
    }
    if (n_cuts == 0) return 0;
    b->n_slices = n_cuts + 1;
    for (size_t k = 0; k <= n_cuts; k++) {
        size_t beg = k == 0 ? a : cuts[k - 1] + 1, end = k == n_cuts ? z : cuts[k];
        b->slices[k] = (slice){.beg = json + beg, .len = end - beg};
    }
    pthread_t tid[SLICES_MAX];
    int started[SLICES_MAX] = {0};
    for (size_t k = 1; k < b->n_slices; k++)
        started[k] = pthread_create(&tid[k], NULL, parse_slice, &b->slices[k]) == 0;
    parse_slice(&b->slices[0]);
    for (size_t k = 1; k < b->n_slices; k++) {
        if (started[k]) pthread_join(tid[k], NULL);
        else parse_slice(&b->slices[k]);
    }
    size_t n = 0;
    for (size_t k = 0; k < b->n_slices; k++) {
        if (!b->slices[k].doc) { free_slices(b); return 0; }
        b->slices[k].first = n;
        n += jp_root(b->slices[k].doc)->n;
    }
    b->n = n;
    return 1;
}

gx_batch *gx_batch_parse_threads(const char *json, size_t len, unsigned threads, gx_error *err)
{
    gx_error local;
    if (!err) err = &local;
    gx_error_clear(err);
    gx_batch *b = calloc(1, sizeof *b);
    if (!b) { gx_fail(err, GX_INTERNAL, "", "out of memory"); return NULL; }
    if (json && parse_sliced(b, json, len, threads)) return b;
    jp_doc *doc = parse(json, len, err);
    if (!doc) { free(b); return NULL; }
    dec d;
    dec_init(&d, err);
    static const char *const keys[] = {"cases", NULL};
    const jp_value *root = jp_root(doc), *cases = NULL;
    if (get_object(&d, root, keys) || need(&d, root, "cases", &cases)) { jp_free(doc); free(b); return NULL; }
    if (!is_array(cases)) {
        push_key(&d, "cases");
        fail(&d, "must be an array of request documents");
        jp_free(doc);
        free(b);
        return NULL;
    }
    b->doc = doc;
    b->cases = cases;
    b->n = count(cases);
    return b;
}

gx_batch *gx_batch_parse(const char *json, size_t len, gx_error *err)
{
    return gx_batch_parse_threads(json, len, 1, err);
}

static const jp_value *batch_case(const gx_batch *b, size_t i)
{
    if (b->doc) return jp_at(b->cases, i);
    size_t k = b->n_slices - 1;
    while (k > 0 && b->slices[k].first > i) k--;
    return jp_at(jp_root(b->slices[k].doc), i - b->slices[k].first);
}

size_t gx_batch_count(const gx_batch *b) { return b ? b->n : 0; }

gx_system *gx_batch_decode_case(const gx_batch *b, size_t i, const gx_limits *lim, gx_error *err)
{
    gx_error local;
    if (!err) err = &local;
    gx_error_clear(err);
    if (!b || i >= b->n) {
        gx_fail(err, GX_INTERNAL, "", "no such case");
        return NULL;
    }
    return decode_tree(batch_case(b, i), lim, err);
}

void gx_batch_free(gx_batch *b)
{
    if (!b) return;
    jp_free(b->doc);
    free_slices(b);
    free(b);
}
