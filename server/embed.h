/*
 * The schema files, embedded at build time (mk/server.mk generates the
 * definitions from the files in schemas/), so the daemon serves exactly what it was
 * built with and needs no data directory. Each array has a NUL after its last
 * byte; the length does not count it.
 */
#ifndef GXD_EMBED_H
#define GXD_EMBED_H

#include <stddef.h>

extern const unsigned char gxd_embed_request_schema[];
extern const size_t gxd_embed_request_schema_len;
extern const unsigned char gxd_embed_response_schema[];
extern const size_t gxd_embed_response_schema_len;
extern const unsigned char gxd_embed_openapi[];
extern const size_t gxd_embed_openapi_len;

#endif
