/*
 * jsonp — a strict, fast JSON parser (RFC 8259) that builds a read-only tree
 * in one arena per document.
 *
 *  - Any value at the top level, surrounded by whitespace (space, \t, \n, \r)
 *    only. No NaN/Infinity, comments, trailing commas, leading zeros, '+'
 *    signs, bare control characters in strings, \u0000, unpaired surrogates,
 *    duplicate keys in one object; the input must be valid UTF-8 (no overlong
 *    forms, no surrogates, nothing above U+10FFFF, no truncated sequences).
 *  - Numbers are the correctly rounded double (as strtod in the "C" locale);
 *    one that overflows to ±inf is an error ("number out of range"), underflow
 *    to a subnormal or zero is not. is_integer: written without fraction or
 *    exponent ("-0" is an integer whose num is -0.0).
 *  - At most JP_MAX_DEPTH arrays/objects open at once (deeper input fails with
 *    "maximum nesting depth reached"); the parser never recurses.
 *  - buf need not be NUL-terminated: nothing past buf + len is read.
 *  - Strings (values and keys) are NUL-terminated UTF-8 in the arena; n and
 *    key_len are their byte lengths without the NUL. Items and members are
 *    contiguous arrays in document order. Everything lives until jp_free.
 *  - No global state: documents may be parsed concurrently, and a parsed
 *    document may be read by several threads at once.
 *
 * Errors: jp_parse returns NULL and, if err is not NULL, fills it: a
 * jansson-like text ("']' expected near '2'", "invalid token near 'nul'",
 * "duplicate object key near '\"a\"'", "out of memory", ...; always valid
 * UTF-8), the 1-based line and column (in characters, as jansson counts) of
 * the offending character and its 0-based byte offset (position == len when
 * the input ended too early). On success err gets an empty text and zeros.
 */
#ifndef GAUSSRX_JSONP_H
#define GAUSSRX_JSONP_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define JP_MAX_DEPTH 2048

typedef enum { JP_NULL, JP_FALSE, JP_TRUE, JP_NUMBER, JP_STRING, JP_ARRAY, JP_OBJECT } jp_type;

typedef struct jp_value jp_value;
typedef struct jp_member jp_member;

struct jp_value {
    jp_type type;
    uint32_t n;     /* JP_ARRAY: items, JP_OBJECT: members, JP_STRING: bytes (without the NUL) */
    int is_integer; /* JP_NUMBER written without fraction or exponent */
    union {
        double num;
        const char *str; /* NUL-terminated UTF-8 */
        jp_value *items;
        jp_member *members;
    } u;
};

struct jp_member {
    const char *key; /* NUL-terminated UTF-8 */
    uint32_t key_len;
    jp_value value;
};

typedef struct jp_error {
    char text[160];
    int line, column; /* 1-based */
    size_t position;  /* 0-based byte offset */
} jp_error;

typedef struct jp_doc jp_doc;

/* NULL + err on any error (also out of memory). */
jp_doc *jp_parse(const char *buf, size_t len, jp_error *err);
const jp_value *jp_root(const jp_doc *d);
void jp_free(jp_doc *d);

/* Member value or NULL for a key of key_len bytes (need not be
   NUL-terminated); obj may be NULL or not an object. Linear search. Inline:
   with a literal key, the length and the comparison fold into a few
   instructions per member. */
static inline const jp_value *jp_getn(const jp_value *obj, const char *key, size_t key_len)
{
    if (!obj || obj->type != JP_OBJECT || !key) return NULL;
    for (uint32_t i = 0; i < obj->n; i++) {
        const jp_member *m = &obj->u.members[i];
        if (m->key_len == key_len && memcmp(m->key, key, key_len) == 0) return &m->value;
    }
    return NULL;
}
/* The same for a NUL-terminated key. */
static inline const jp_value *jp_get(const jp_value *obj, const char *key)
{
    return key ? jp_getn(obj, key, strlen(key)) : NULL;
}
/* Item or NULL (arr may be NULL or not an array). */
static inline const jp_value *jp_at(const jp_value *arr, size_t i)
{
    if (!arr || arr->type != JP_ARRAY || i >= arr->n) return NULL;
    return &arr->u.items[i];
}

/* ------------------------------------------------------------ extensions */

/* Where the memory comes from: alloc(ctx, size) returns memory aligned as
   malloc's, or NULL; release(ctx, p) frees it (never called with NULL). */
typedef struct jp_allocator {
    void *(*alloc)(void *ctx, size_t size);
    void (*release)(void *ctx, void *p);
    void *ctx;
} jp_allocator;

/* jp_parse with an allocator (NULL: malloc/free); the document keeps a copy
   of *a and releases its memory through it in jp_free. */
jp_doc *jp_parse_with(const char *buf, size_t len, const jp_allocator *a, jp_error *err);

/* The inside of an array: one or more values separated by commas (and
   whitespace), without the brackets; the root is that array. Frames open at
   once, the implicit array included, are at most max_depth. Used to parse
   the cases of a large batch in slices, concurrently. */
jp_doc *jp_parse_items(const char *buf, size_t len, size_t max_depth, const jp_allocator *a, jp_error *err);

/* Bytes of arena held by the document (blocks, headers included). */
size_t jp_doc_bytes(const jp_doc *d);

#endif
