/* The response codec (response-format.md): the solution written straight
   into a buffer, no tree, numbers by gx_format_double. */
#include "internal.h"
#include "vec3.h"

#include <stdio.h>
#include <string.h>

/* The same value is often written more than once in a response (a joint's
   force is also its load-axes force for an unrotated load, and its
   multipliers; the last history entry repeats the result): a small
   direct-mapped cache of formatted doubles, keyed by their bits, saves
   formatting them again. */
#define NUM_CACHE 64

typedef struct out {
    gx_buf *b;
    int failed;
    uint64_t key[NUM_CACHE];        /* 0 (+0.0, never cached): empty */
    unsigned char len[NUM_CACHE];
    char text[NUM_CACHE][32];
} out;

static void out_init(out *o, gx_buf *b)
{
    o->b = b;
    o->failed = 0;
    memset(o->key, 0, sizeof o->key);
}

/* Appends inline; the terminating NUL is written once, by finish(). */
static inline void put(out *o, const char *s, size_t n)
{
    gx_buf *b = o->b;
    if (b->len + n + 1 > b->cap && (o->failed || gx_buf_reserve(b, n))) {
        o->failed = 1;
        return;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
}
#define PUT(o, lit) put(o, lit, sizeof(lit) - 1)

static inline void num(out *o, double v)
{
    gx_buf *b = o->b;
    if (b->len + 33 > b->cap && (o->failed || gx_buf_reserve(b, 32))) {
        o->failed = 1;
        return;
    }
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    if (bits == 0) {   /* +0.0: most moments of ball joints, most friction */
        memcpy(b->data + b->len, "0.0", 3);
        b->len += 3;
        return;
    }
    unsigned slot = (unsigned)((bits * 0x9E3779B97F4A7C15ull) >> 58);
    char *dst = b->data + b->len;
    if (o->key[slot] == bits) {
        memcpy(dst, o->text[slot], 32);   /* the buffer has room for 32 (above) */
        b->len += o->len[slot];
        return;
    }
    int n = gx_format_double(v, dst);
    o->key[slot] = bits;
    o->len[slot] = (unsigned char)n;
    memcpy(o->text[slot], dst, 32);
    b->len += (size_t)n;
}

static void str(out *o, const char *s)
{
    PUT(o, "\"");
    const char *run = s;
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c >= 0x20 && c != '"' && c != '\\') continue;
        put(o, run, (size_t)(s - run));
        char esc[8];
        if (c == '"') memcpy(esc, "\\\"", 3);
        else if (c == '\\') memcpy(esc, "\\\\", 3);
        else if (c == '\n') memcpy(esc, "\\n", 3);
        else if (c == '\t') memcpy(esc, "\\t", 3);
        else if (c == '\r') memcpy(esc, "\\r", 3);
        else snprintf(esc, sizeof esc, "\\u%04x", c);
        put(o, esc, strlen(esc));
        run = s + 1;
    }
    put(o, run, (size_t)(s - run));
    PUT(o, "\"");
}

/* Our own keys are literals without escapes: written pre-quoted. */
#define KEY(o, k) PUT(o, "\"" k "\":")
#define KVEC(o, k, v) (KEY(o, k), vec(o, (v), 3))
#define KNUM(o, k, v) (KEY(o, k), num(o, (v)))
#define KINT(o, k, v) (KEY(o, k), integer(o, (v)))
#define KSTR(o, k, v) (KEY(o, k), str(o, (v)))

static void vec(out *o, const double *v, int n)
{
    PUT(o, "[");
    for (int k = 0; k < n; k++) {
        if (k) PUT(o, ",");
        num(o, v[k]);
    }
    PUT(o, "]");
}

static void integer(out *o, long v)
{
    char t[24], *p = t + sizeof t;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    do { *--p = (char)('0' + u % 10); u /= 10; } while (u);
    if (v < 0) *--p = '-';
    put(o, p, (size_t)(t + sizeof t - p));
}

static void boolean(out *o, int v)
{
    if (v) PUT(o, "true");
    else PUT(o, "false");
}

/* line and column are known only for malformed JSON: null otherwise */
static void int_or_null(out *o, int v)
{
    if (v > 0) integer(o, v);
    else PUT(o, "null");
}

static void rows(out *o, const double *m, int n)
{
    PUT(o, "[");
    for (int k = 0; k < n; k++) {
        if (k) PUT(o, ",");
        vec(o, m + 3 * k, 3);
    }
    PUT(o, "]");
}

static const char *load_name(const gx_system *sys, size_t i) { return gx_system_body_name(sys, i + 1); }

static void joint(out *o, const gx_system *sys, const gx_joint_result *j)
{
    PUT(o, "{");
    KSTR(o, "load", load_name(sys, j->load));
    PUT(o, ",");
    KSTR(o, "type", gx_joint_type_name(j->type));
    PUT(o, ",");
    KVEC(o, "force", j->force);
    PUT(o, ",");
    KVEC(o, "moment", j->moment);
    PUT(o, ",");
    KVEC(o, "force_load_axes", j->force_load_axes);
    PUT(o, ",");
    KVEC(o, "moment_load_axes", j->moment_load_axes);
    PUT(o, ",\"basis\":{\"translation\":");
    rows(o, &j->basis_translation[0][0], j->n_translation);
    PUT(o, ",\"rotation\":");
    rows(o, &j->basis_rotation[0][0], j->n_rotation);
    PUT(o, "},\"multipliers\":{\"translation\":");
    vec(o, j->multipliers_translation, j->n_translation);
    PUT(o, ",\"rotation\":");
    vec(o, j->multipliers_rotation, j->n_rotation);
    PUT(o, "},\"friction\":{");
    KSTR(o, "state", gx_friction_state_name(j->state));
    PUT(o, ",");
    KSTR(o, "slide", gx_friction_state_name(j->slide));
    PUT(o, ",");
    KSTR(o, "turn", gx_friction_state_name(j->turn));
    PUT(o, ",");
    KVEC(o, "force", j->friction_force);
    PUT(o, ",");
    KVEC(o, "moment", j->friction_moment);
    PUT(o, "}}");
}

static void joints(out *o, const gx_system *sys, const gx_joint_result *js, size_t n)
{
    PUT(o, "[");
    for (size_t k = 0; k < n; k++) {
        if (k) PUT(o, ",");
        joint(o, sys, &js[k]);
    }
    PUT(o, "]");
}

static void body_motion(out *o, const gx_body_motion *m)
{
    KVEC(o, "linear", m->linear);
    PUT(o, ",");
    KVEC(o, "angular", m->angular);
}

static void motion(out *o, const gx_system *sys, const gx_motion *m)
{
    PUT(o, "{\"carrier\":{");
    body_motion(o, &m->carrier);
    PUT(o, "},\"loads\":[");
    size_t n = gx_system_load_count(sys);
    for (size_t i = 0; i < n; i++) {
        if (i) PUT(o, ",");
        PUT(o, "{");
        KSTR(o, "name", load_name(sys, i));
        PUT(o, ",");
        body_motion(o, &m->loads[i]);
        PUT(o, "}");
    }
    PUT(o, "]}");
}

static void least_constraint(out *o, const gx_system *sys, const gx_solution *s)
{
    PUT(o, "{");
    KNUM(o, "min_delta_z", s->min_delta_z);
    PUT(o, ",\"by_body\":{");
    size_t n = gx_system_load_count(sys);
    for (size_t b = 0; b <= n; b++) {
        if (b) PUT(o, ",");
        str(o, gx_system_body_name(sys, b));
        PUT(o, ":");
        num(o, s->delta_z_by_body[b]);
    }
    PUT(o, "}}");
}

static void history(out *o, const gx_system *sys, const gx_solution *s)
{
    const gx_friction_report *f = &s->friction;
    PUT(o, "[");
    for (size_t k = 0; k < f->n_history; k++) {
        const gx_iteration *it = &f->history[k];
        if (k) PUT(o, ",");
        PUT(o, "{");
        KINT(o, "iteration", it->iteration);
        PUT(o, ",\"relative_change\":");
        if (it->has_relative_change) num(o, it->relative_change);
        else PUT(o, "null");
        PUT(o, ",");
        KNUM(o, "min_delta_z", it->min_delta_z);
        PUT(o, ",\"joints\":[");
        for (size_t j = 0; j < s->n_joints; j++) {
            const gx_history_joint *h = &it->joints[j];
            if (j) PUT(o, ",");
            PUT(o, "{");
            KSTR(o, "load", load_name(sys, s->joints[j].load));
            PUT(o, ",");
            KVEC(o, "force", h->force);
            PUT(o, ",");
            KVEC(o, "moment", h->moment);
            PUT(o, ",");
            KVEC(o, "friction_force", h->friction_force);
            PUT(o, ",");
            KVEC(o, "friction_moment", h->friction_moment);
            PUT(o, "}");
        }
        PUT(o, "]}");
    }
    PUT(o, "]");
}

static void friction_report(out *o, const gx_system *sys, const gx_solution *s)
{
    const gx_friction_report *f = &s->friction;
    PUT(o, "{\"converged\":");
    boolean(o, f->converged);
    PUT(o, ",");
    KSTR(o, "method", gx_friction_method_name(f->method));
    PUT(o, ",");
    KINT(o, "iterations", f->iterations);
    PUT(o, ",");
    KINT(o, "rounds", f->rounds);
    PUT(o, ",\"history\":");
    history(o, sys, s);
    PUT(o, "}");
}

static void separation(out *o, const gx_system *sys, const gx_separation *sp)
{
    PUT(o, "{\"released\":[");
    for (size_t k = 0; k < sp->n_released; k++) {
        if (k) PUT(o, ",");
        str(o, load_name(sys, sp->released[k]));
    }
    PUT(o, "],\"accelerations_after\":");
    motion(o, sys, &sp->accelerations_after);
    PUT(o, ",\"joints_after\":");
    joints(o, sys, sp->joints_after, sp->n_joints_after);
    PUT(o, ",\"friction_after\":{\"converged\":");
    boolean(o, sp->friction_after.converged);
    PUT(o, ",");
    KINT(o, "iterations", sp->friction_after.iterations);
    PUT(o, ",");
    KSTR(o, "method", gx_friction_method_name(sp->friction_after.method));
    PUT(o, "},");
    KNUM(o, "delta_s", sp->delta_s);
    PUT(o, ",");
    KNUM(o, "energy_before", sp->energy_before);
    PUT(o, ",");
    KNUM(o, "energy_after", sp->energy_after);
    PUT(o, ",");
    KNUM(o, "min_delta_z_before", sp->min_delta_z_before);
    PUT(o, ",");
    KNUM(o, "min_delta_z_after", sp->min_delta_z_after);
    PUT(o, ",\"relative_pole_accelerations\":[");
    for (size_t k = 0; k < sp->n_released; k++) {
        if (k) PUT(o, ",");
        PUT(o, "{");
        KSTR(o, "load", load_name(sys, sp->relative[k].load));
        PUT(o, ",");
        KVEC(o, "linear", sp->relative[k].linear);
        PUT(o, ",");
        KVEC(o, "angular", sp->relative[k].angular);
        PUT(o, "}");
    }
    PUT(o, "]}");
}

static void warnings(out *o, const gx_solution *s)
{
    PUT(o, "[");
    for (size_t k = 0; k < s->n_warnings; k++) {
        const gx_warning *w = &s->warnings[k];
        if (k) PUT(o, ",");
        PUT(o, "{");
        KSTR(o, "code", w->code);
        PUT(o, ",");
        KSTR(o, "message", w->message);
        if (w->pointer[0]) {
            PUT(o, ",");
            KSTR(o, "pointer", w->pointer);
        }
        PUT(o, "}");
    }
    PUT(o, "]");
}

static void diagnostics(out *o, const gx_diagnostics *d)
{
    PUT(o, "{");
    KINT(o, "constraint_rows", d->constraint_rows);
    PUT(o, ",");
    KNUM(o, "half_b_Ainv_b", d->half_b_Ainv_b);
    PUT(o, ",");
    KNUM(o, "half_x_A_x", d->half_x_A_x);
    PUT(o, ",");
    KNUM(o, "residual", d->residual);
    PUT(o, ",");
    KNUM(o, "backward_error", d->backward_error);
    PUT(o, ",");
    KNUM(o, "constraint_violation", d->constraint_violation);
    PUT(o, ",");
    KNUM(o, "condition_estimate", d->condition_estimate);
    PUT(o, ",");
    KNUM(o, "smallest_pivot", d->smallest_pivot);
    PUT(o, ",");
    KSTR(o, "solver", gx_solver_name(d->solver));
    PUT(o, ",");
    KINT(o, "refinement_steps", d->refinement_steps);
    PUT(o, ",");
    KINT(o, "threads", d->threads);
    PUT(o, "}");
}

static void matrix(out *o, const gx_solution *s)
{
    PUT(o, "{\"A\":[");
    for (size_t r = 0; r < s->matrix_n; r++) {
        if (r) PUT(o, ",");
        PUT(o, "[");
        for (size_t c = 0; c < s->matrix_n; c++) {
            if (c) PUT(o, ",");
            num(o, s->matrix_A[r * s->matrix_n + c]);
        }
        PUT(o, "]");
    }
    PUT(o, "],\"b\":[");
    for (size_t r = 0; r < s->matrix_n; r++) {
        if (r) PUT(o, ",");
        num(o, s->matrix_b[r]);
    }
    PUT(o, "]}");
}

/* Pretty printing re-indents the compact text: one writer to keep right. */
static int reindent(gx_buf *b, size_t from)
{
    size_t n = b->len - from;
    gx_buf t = {0, 0, 0};
    if (gx_buf_reserve(&t, n * 2)) return -1;
    const char *s = b->data + from;
    int depth = 0, in_str = 0, rc = 0;
    for (size_t k = 0; k < n && !rc; k++) {
        char c = s[k];
        if (in_str) {
            rc |= gx_buf_append(&t, &c, 1);
            if (c == '\\' && k + 1 < n) rc |= gx_buf_append(&t, &s[++k], 1);
            else if (c == '"') in_str = 0;
            continue;
        }
        if (c == '"') in_str = 1;
        if ((c == ']' || c == '}') && !(k > 0 && (s[k - 1] == '[' || s[k - 1] == '{'))) {
            depth--;
            rc |= gx_buf_append(&t, "\n", 1);
            for (int d = 0; d < depth; d++) rc |= gx_buf_append(&t, "  ", 2);
        }
        rc |= gx_buf_append(&t, &c, 1);
        if (c == ':') rc |= gx_buf_append(&t, " ", 1);
        if ((c == '[' || c == '{') && !(k + 1 < n && (s[k + 1] == ']' || s[k + 1] == '}'))) depth++;
        if (c == ',' || ((c == '[' || c == '{') && !(k + 1 < n && (s[k + 1] == ']' || s[k + 1] == '}')))) {
            rc |= gx_buf_append(&t, "\n", 1);
            for (int d = 0; d < depth; d++) rc |= gx_buf_append(&t, "  ", 2);
        }
    }
    if (!rc) {
        b->len = from;
        rc = gx_buf_append(b, t.data, t.len);
    }
    gx_buf_free(&t);
    return rc ? -1 : 0;
}

static int finish(out *o, size_t from, int pretty)
{
    if (!o->failed) o->b->data[o->b->len] = '\0';   /* put() kept room for it */
    if (!o->failed && pretty && reindent(o->b, from)) o->failed = 1;
    return o->failed ? -1 : 0;
}

/* A solution or an error object; batch items carry their "index" first. */
static void open_item(out *o, long index)
{
    PUT(o, "{");
    if (index >= 0) {
        KINT(o, "index", index);
        PUT(o, ",");
    }
}

int gx_encode_solution(const gx_system *sys, const gx_solution *s, long index, int pretty, gx_buf *b)
{
    out o;
    out_init(&o, b);
    size_t from = b->len;
    open_item(&o, index);
    PUT(&o, "\"status\":\"ok\",\"joints\":");
    joints(&o, sys, s->joints, s->n_joints);
    PUT(&o, ",\"accelerations\":");
    motion(&o, sys, &s->accelerations);
    PUT(&o, ",\"least_constraint\":");
    least_constraint(&o, sys, s);
    PUT(&o, ",\"friction\":");
    friction_report(&o, sys, s);
    if (s->has_separation) {
        PUT(&o, ",\"separation\":");
        separation(&o, sys, &s->separation);
    }
    PUT(&o, ",\"warnings\":");
    warnings(&o, s);
    PUT(&o, ",\"diagnostics\":");
    diagnostics(&o, &s->diagnostics);
    if (s->matrix_A) {
        PUT(&o, ",\"matrix\":");
        matrix(&o, s);
    }
    PUT(&o, "}");
    return finish(&o, from, pretty);
}

int gx_encode_error(const gx_error *err, long index, int pretty, gx_buf *b)
{
    out o;
    out_init(&o, b);
    size_t from = b->len;
    open_item(&o, index);
    PUT(&o, "\"status\":\"error\",\"error\":{");
    KSTR(&o, "code", gx_code_name(err->code));
    PUT(&o, ",");
    KSTR(&o, "message", err->message);
    PUT(&o, ",");
    KSTR(&o, "pointer", err->pointer);
    PUT(&o, ",");
    KEY(&o, "line");
    int_or_null(&o, err->line);
    PUT(&o, ",");
    KEY(&o, "column");
    int_or_null(&o, err->column);
    PUT(&o, "}}");
    return finish(&o, from, pretty);
}
