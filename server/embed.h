/*
 * The schema files and the workbench page, embedded at build time (mk/server.mk
 * generates the definitions from the files in schemas/, server/www/ and
 * examples/), so the daemon serves exactly what it was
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

/* The workbench (GET /, /app.js, /style.css) and its examples (/examples/...). */
extern const unsigned char gxd_embed_www_index[];
extern const size_t gxd_embed_www_index_len;
extern const unsigned char gxd_embed_www_app[];
extern const size_t gxd_embed_www_app_len;
extern const unsigned char gxd_embed_www_style[];
extern const size_t gxd_embed_www_style_len;
extern const unsigned char gxd_embed_example_soyuz[];
extern const size_t gxd_embed_example_soyuz_len;
extern const unsigned char gxd_embed_example_energiya[];
extern const size_t gxd_embed_example_energiya_len;
extern const unsigned char gxd_embed_example_rail_store[];
extern const size_t gxd_embed_example_rail_store_len;
extern const unsigned char gxd_embed_example_soyuz_separation[];
extern const size_t gxd_embed_example_soyuz_separation_len;
extern const unsigned char gxd_embed_example_rail_release[];
extern const size_t gxd_embed_example_rail_release_len;

#endif
