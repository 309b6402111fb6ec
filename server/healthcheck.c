#include "healthcheck.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

typedef struct url_parts {
    char host[256];
    char port[8];
    const char *path;
} url_parts;

/* http://host[:port][/path]; host may be [v6]. */
static int parse_url(const char *url, url_parts *u)
{
    static const char scheme[] = "http://";
    if (strncmp(url, scheme, sizeof scheme - 1) != 0)
        return -1;
    const char *p = url + sizeof scheme - 1, *end;
    if (*p == '[') {
        end = strchr(++p, ']');
        if (!end)
            return -1;
    } else {
        end = p + strcspn(p, ":/");
    }
    size_t n = (size_t)(end - p);
    if (n == 0 || n >= sizeof u->host)
        return -1;
    memcpy(u->host, p, n);
    u->host[n] = '\0';
    p = end + (*end == ']');
    snprintf(u->port, sizeof u->port, "80");
    if (*p == ':') {
        size_t d = strspn(++p, "0123456789");
        if (d == 0 || d >= sizeof u->port || (p[d] && p[d] != '/'))
            return -1;
        memcpy(u->port, p, d);
        u->port[d] = '\0';
        p += d;
    }
    if (*p && *p != '/')
        return -1;
    u->path = *p ? p : "/";
    return 0;
}

static int connect_timeout(int fd, const struct addrinfo *ai, int timeout_ms)
{
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0)
        return -1;
    if (connect(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
        if (errno != EINPROGRESS)
            return -1;
        struct pollfd pfd = {.fd = fd, .events = POLLOUT};
        int soerr = 0;
        socklen_t len = sizeof soerr;
        if (poll(&pfd, 1, timeout_ms) != 1 ||
            getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &len) != 0 || soerr != 0) {
            errno = soerr ? soerr : ETIMEDOUT;
            return -1;
        }
    }
    return fcntl(fd, F_SETFL, fl);
}

static int dial(const url_parts *u, unsigned timeout_s)
{
    struct addrinfo hints = {.ai_family = AF_UNSPEC, .ai_socktype = SOCK_STREAM};
    struct addrinfo *res = NULL;
    int rc = getaddrinfo(u->host, u->port, &hints, &res);
    if (rc != 0) {
        fprintf(stderr, "health check: %s: %s\n", u->host, gai_strerror(rc));
        return -1;
    }
    int fd = -1;
    int timeout_ms = timeout_s ? (int)timeout_s * 1000 : -1;
    for (struct addrinfo *ai = res; ai && fd < 0; ai = ai->ai_next) {
        fd = socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
        if (fd >= 0 && connect_timeout(fd, ai, timeout_ms) != 0) {
            close(fd);
            fd = -1;
        }
    }
    freeaddrinfo(res);
    if (fd < 0)
        fprintf(stderr, "health check: cannot connect to %s port %s: %s\n", u->host, u->port,
                strerror(errno));
    struct timeval tv = {.tv_sec = (time_t)timeout_s};
    if (fd >= 0 && timeout_s) {
        setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    }
    return fd;
}

static int send_all(int fd, const char *s, size_t n)
{
    while (n) {
        ssize_t w = send(fd, s, n, MSG_NOSIGNAL);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Reads up to the end of the status line; returns the status or -1. */
static int read_status(int fd)
{
    char buf[256];
    size_t len = 0;
    while (len < sizeof buf - 1 && !memchr(buf, '\n', len)) {
        ssize_t r = recv(fd, buf + len, sizeof buf - 1 - len, 0);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        len += (size_t)r;
    }
    buf[len] = '\0';
    int major, minor, status;
    if (sscanf(buf, "HTTP/%d.%d %3d", &major, &minor, &status) != 3)
        return -1;
    return status;
}

int gxd_health_check(const char *url, unsigned timeout_s)
{
    url_parts u;
    if (parse_url(url, &u) != 0) {
        fprintf(stderr, "health check: bad URL '%s' (want http://host[:port][/path])\n", url);
        return 1;
    }
    int fd = dial(&u, timeout_s);
    if (fd < 0)
        return 1;
    char req[1024];
    int v6 = strchr(u.host, ':') != NULL;
    int n = snprintf(req, sizeof req,
                     "GET %s HTTP/1.1\r\nHost: %s%s%s:%s\r\nUser-Agent: gaussrxd-health-check\r\n"
                     "Connection: close\r\n\r\n",
                     u.path, v6 ? "[" : "", u.host, v6 ? "]" : "", u.port);
    int status = -1;
    if (n > 0 && (size_t)n < sizeof req && send_all(fd, req, (size_t)n) == 0)
        status = read_status(fd);
    close(fd);
    if (status == 200)
        return 0;
    if (status < 0)
        fprintf(stderr, "health check: %s: no HTTP answer\n", url);
    else
        fprintf(stderr, "health check: %s: status %d\n", url, status);
    return 1;
}
