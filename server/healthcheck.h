/*
 * gaussrxd --health-check URL: a minimal HTTP/1.1 GET over a plain socket, so a
 * container's HEALTHCHECK needs nothing but the daemon's own binary.
 */
#ifndef GXD_HEALTHCHECK_H
#define GXD_HEALTHCHECK_H

/* 0 when URL (http://host[:port][/path]) answers 200 within timeout_s seconds
   (0: no limit); else 1, with the reason on stderr. */
int gxd_health_check(const char *url, unsigned timeout_s);

#endif
