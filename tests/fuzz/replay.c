/*
 * A main() for the fuzz harnesses without libFuzzer: runs the harness once on
 * each file named (a directory: each file in it), each in a child process so
 * that one crash is one failure and the rest still run. Built with the normal
 * compiler and flags (make fuzz-replay; under ASan with BUILD=build-san).
 *
 *   fuzz_solve-replay FILE|DIR...     last line "N passed, N failed"
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int g_passed, g_failed;
static int g_argc;
static char **g_argv;

static int run_one(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        return -1;
    }
    size_t cap = 1 << 16, len = 0;
    uint8_t *buf = malloc(cap);
    size_t n;
    while (buf && (n = fread(buf + len, 1, cap - len, f)) > 0) {
        len += n;
        if (len == cap) {
            uint8_t *nb = realloc(buf, cap *= 2);
            if (!nb)
                free(buf);
            buf = nb;
        }
    }
    fclose(f);
    if (!buf)
        return -1;
    /* The exact size, as libFuzzer gives it: an overread is caught by ASan. */
    uint8_t *exact = malloc(len ? len : 1);
    if (!exact)
        return -1;
    memcpy(exact, buf, len);
    free(buf);
    LLVMFuzzerTestOneInput(exact, len);
    free(exact);
    return 0;
}

static void replay(const char *path)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        g_failed++;
        return;
    }
    if (pid == 0) {
        /* Initialised in the child: a harness may start threads (the batch
           pool), which a fork would not carry over. */
        LLVMFuzzerInitialize(&g_argc, &g_argv);
        exit(run_one(path) == 0 ? 0 : 3);   /* exit: LeakSanitizer runs at exit */
    }
    int st;
    while (waitpid(pid, &st, 0) < 0)
        ;
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) {
        g_passed++;
    } else {
        g_failed++;
        if (WIFSIGNALED(st))
            printf("FAIL %s (signal %d)\n", path, WTERMSIG(st));
        else
            printf("FAIL %s (exit %d)\n", path, WEXITSTATUS(st));
    }
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void replay_path(const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        printf("FAIL %s (missing)\n", path);
        g_failed++;
        return;
    }
    if (!S_ISDIR(sb.st_mode)) {
        replay(path);
        return;
    }
    DIR *d = opendir(path);
    if (!d) {
        g_failed++;
        return;
    }
    char **names = NULL;
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char **nn = realloc(names, (n + 1) * sizeof *names);
        if (!nn)
            break;
        names = nn;
        size_t l = strlen(path) + strlen(e->d_name) + 2;
        names[n] = malloc(l);
        if (!names[n])
            break;
        snprintf(names[n++], l, "%s/%s", path, e->d_name);
    }
    closedir(d);
    qsort(names, n, sizeof *names, by_name);
    for (size_t i = 0; i < n; i++) {
        replay_path(names[i]);
        free(names[i]);
    }
    free(names);
}

int main(int argc, char **argv)
{
    g_argc = argc;
    g_argv = argv;
    for (int i = 1; i < argc; i++)
        replay_path(argv[i]);
    const char *name = strrchr(argv[0], '/');
    printf("%s: %d passed, %d failed\n", name ? name + 1 : argv[0], g_passed, g_failed);
    return g_failed ? 1 : 0;
}
