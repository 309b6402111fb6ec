/* Error codes, their wire names and HTTP statuses, from one table. */
#include "internal.h"

#include <stdio.h>
#include <string.h>

static const struct {
    const char *name;
    int http;
} code_table[] = {
#define GX_XX_ROW(e, name, http) {name, http},
    GX_ERROR_MAP(GX_XX_ROW)
#undef GX_XX_ROW
};

const char *gx_code_name(gx_code code)
{
    if ((unsigned)code >= GX_CODE_COUNT) return "internal";
    return code_table[code].name;
}

int gx_code_http_status(gx_code code)
{
    if ((unsigned)code >= GX_CODE_COUNT) return 500;
    return code_table[code].http;
}

void gx_error_clear(gx_error *err)
{
    if (!err) return;
    err->code = GX_OK;
    err->message[0] = '\0';
    err->pointer[0] = '\0';
    err->line = err->column = 0;
}

/* The first error wins: a later failure on the way out must not hide its cause. */
void gx_fail(gx_error *err, gx_code code, const char *pointer, const char *fmt, ...)
{
    if (!err || err->code != GX_OK) return;
    err->code = code;
    snprintf(err->pointer, sizeof err->pointer, "%s", pointer ? pointer : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    err->line = err->column = 0;
}

const char *gx_joint_type_name(gx_joint_type t)
{
    static const char *const names[GX_JOINT_TYPE_COUNT] = {
        "fixed", "spherical", "revolute", "prismatic", "cylindrical", "planar", "custom"};
    return (unsigned)t < GX_JOINT_TYPE_COUNT ? names[t] : "unknown";
}

const char *gx_friction_method_name(gx_friction_method m)
{
    return m == GX_FRICTION_FIXED_POINT ? "fixed_point" : "accelerated";
}

const char *gx_solver_name(gx_solver_kind s)
{
    switch (s) {
    case GX_SOLVER_DENSE: return "dense";
    case GX_SOLVER_STRUCTURED: return "structured";
    default: return "auto";
    }
}

const char *gx_friction_state_name(gx_friction_state s)
{
    switch (s) {
    case GX_STATE_SLIP: return "slip";
    case GX_STATE_STICK: return "stick";
    default: return "none";
    }
}
