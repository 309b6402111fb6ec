/*
 * gaussrx — the solver from the command line.
 *
 *   gaussrx solve [--pretty] [FILE|-]     print the solution (or error) JSON
 *   gaussrx validate [--pretty] [FILE|-]  decode and validate only: print ok
 *
 * The JSON printed is exactly what POST /v1/solve answers (plus a newline), so
 * the two can be compared byte for byte. Exit status: 0 ok, 1 the input was
 * refused (the reason, with its JSON pointer, on stderr), 2 usage.
 */
#include <errno.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gaussrx.h"

enum { EXIT_OK = 0, EXIT_INPUT = 1, EXIT_USAGE = 2 };

static const char USAGE[] =
    "usage: gaussrx solve [--pretty] [FILE|-]\n"
    "       gaussrx validate [--pretty] [FILE|-]\n"
    "       gaussrx --help | --version\n"
    "\n"
    "solve     read a request document (request-format.md) from FILE, or standard\n"
    "          input when FILE is - or missing, and print the solution JSON; a\n"
    "          refused request prints the error JSON instead\n"
    "validate  decode and validate the request only; print ok\n"
    "--pretty  indent the JSON by two spaces\n"
    "\n"
    "Exit status: 0 ok, 1 input refused (reason and JSON pointer on stderr), 2 usage.\n";

typedef struct args {
    const char *command;
    const char *file;           /* NULL or "-": standard input */
    int pretty;
} args;

/* ---------------------------------------------------------------- input */

static char *read_all(FILE *f, size_t *len)
{
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n - 1, f);
        if (n < cap - 1)
            break;
        char *bigger = realloc(buf, cap * 2);
        if (!bigger) {
            free(buf);
            return NULL;
        }
        buf = bigger;
        cap *= 2;
    }
    if (!buf || ferror(f)) {
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

static const char *input_name(const args *a)
{
    return a->file && strcmp(a->file, "-") != 0 ? a->file : "<stdin>";
}

static char *read_input(const args *a, size_t *len)
{
    int use_stdin = !a->file || strcmp(a->file, "-") == 0;
    FILE *f = use_stdin ? stdin : fopen(a->file, "rb");
    if (!f) {
        fprintf(stderr, "gaussrx: %s: %s\n", a->file, strerror(errno));
        return NULL;
    }
    char *data = read_all(f, len);
    if (!data)
        fprintf(stderr, "gaussrx: %s: cannot read (%s)\n", input_name(a), strerror(errno));
    if (!use_stdin)
        fclose(f);
    return data;
}

/* ---------------------------------------------------------------- reporting */

static void report(const args *a, const char *code, const char *message, const char *pointer,
                   long line, long column)
{
    fprintf(stderr, "gaussrx: %s: %s: %s", input_name(a), code, message);
    if (pointer && *pointer)
        fprintf(stderr, " (at %s)", pointer);
    if (line > 0)
        fprintf(stderr, " (line %ld, column %ld)", line, column);
    fputc('\n', stderr);
}

static void report_error(const args *a, const gx_error *e)
{
    report(a, gx_code_name(e->code), e->message, e->pointer, e->line, e->column);
}

/* gx_solve_json gives the error as JSON only: read it back for stderr. */
static void report_error_json(const args *a, const gx_buf *out)
{
    json_t *doc = json_loadb(out->data, out->len, 0, NULL);
    json_t *err = json_object_get(doc, "error");
    const char *code = json_string_value(json_object_get(err, "code"));
    const char *msg = json_string_value(json_object_get(err, "message"));
    report(a, code ? code : "error", msg ? msg : "request refused",
           json_string_value(json_object_get(err, "pointer")),
           (long)json_integer_value(json_object_get(err, "line")),
           (long)json_integer_value(json_object_get(err, "column")));
    json_decref(doc);
}

static int print_buf(const gx_buf *out)
{
    if (fwrite(out->data, 1, out->len, stdout) != out->len || fputc('\n', stdout) == EOF ||
        fflush(stdout) != 0) {
        fprintf(stderr, "gaussrx: cannot write the output: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- commands */

static int cmd_solve(const args *a, const char *data, size_t len)
{
    gx_limits lim = {.max_loads = 0, .max_threads = GX_THREADS_MAX};
    gx_request_stats st;
    gx_buf out = {0};
    gx_solution *sol = gx_solution_new();
    if (!sol) {
        fprintf(stderr, "gaussrx: out of memory\n");
        return EXIT_INPUT;
    }
    int status = gx_solve_json(data, len, &lim, a->pretty, &out, sol, &st);
    int rc = status == 200 ? EXIT_OK : EXIT_INPUT;
    if (out.len == 0) {
        fprintf(stderr, "gaussrx: out of memory\n");
        rc = EXIT_INPUT;
    } else {
        if (print_buf(&out) != 0)
            rc = EXIT_INPUT;
        if (status != 200)
            report_error_json(a, &out);
    }
    gx_buf_free(&out);
    gx_solution_free(sol);
    return rc;
}

static int cmd_validate(const args *a, const char *data, size_t len)
{
    gx_limits lim = {.max_loads = 0, .max_threads = GX_THREADS_MAX};
    gx_error err;
    gx_error_clear(&err);
    gx_system *sys = gx_decode(data, len, &lim, &err);
    if (sys) {
        gx_system_free(sys);
        return puts("ok") == EOF ? EXIT_INPUT : EXIT_OK;
    }
    gx_buf out = {0};
    if (gx_encode_error(&err, -1, a->pretty, &out) == 0)
        print_buf(&out);
    gx_buf_free(&out);
    report_error(a, &err);
    return EXIT_INPUT;
}

/* ---------------------------------------------------------------- arguments */

static int usage_error(const char *what, const char *arg)
{
    fprintf(stderr, "gaussrx: %s%s%s%s\n%s", what, arg ? " '" : "", arg ? arg : "", arg ? "'" : "",
            USAGE);
    return EXIT_USAGE;
}

/* Returns -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, args *a)
{
    *a = (args){0};
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
            fputs(USAGE, stdout);
            return EXIT_OK;
        } else if (strcmp(s, "--version") == 0) {
            printf("gaussrx %s\n", GX_VERSION);
            return EXIT_OK;
        } else if (strcmp(s, "--pretty") == 0) {
            a->pretty = 1;
        } else if (s[0] == '-' && s[1] != '\0') {
            return usage_error("unknown option", s);
        } else if (!a->command) {
            a->command = s;
        } else if (!a->file) {
            a->file = s;
        } else {
            return usage_error("unexpected argument", s);
        }
    }
    if (!a->command)
        return usage_error("no command given", NULL);
    if (strcmp(a->command, "solve") != 0 && strcmp(a->command, "validate") != 0)
        return usage_error("unknown command", a->command);
    return -1;
}

int main(int argc, char **argv)
{
    args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    size_t len = 0;
    char *data = read_input(&a, &len);
    if (!data)
        return EXIT_INPUT;
    rc = strcmp(a.command, "solve") == 0 ? cmd_solve(&a, data, len) : cmd_validate(&a, data, len);
    free(data);
    return rc;
}
