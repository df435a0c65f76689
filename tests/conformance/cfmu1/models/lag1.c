/* An FMI 1.0 Co-Simulation FMU: a first-order lag T dy/dt = u - y, y(0) = x0, stepped
 * exactly with u held over each step; n counts the steps, high is y > 0.5.
 * Real 0 u (input), 1 y (output), 2 T, 3 x0 (parameters); Integer 0 n (output);
 * Boolean 0 high (output).  A step of a negative size is refused with fmiError and a
 * message; a step that does not start where the last one ended is refused likewise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../fmi1_api.h"

enum { U, Y, T, X0, N_REAL };
enum { N, N_INTEGER };
enum { HIGH, N_BOOLEAN };

typedef struct {
    fmiReal r[N_REAL];
    fmiInteger i[N_INTEGER];
    fmiBoolean b[N_BOOLEAN];
    double time;
    int initialized;
    char *name;
    fmiCallbackFunctions functions;
} Lag;

static void start_values(Lag *m) {
    m->r[U] = 0.0; m->r[Y] = 0.0; m->r[T] = 1.0; m->r[X0] = 0.0;
    m->i[N] = 0; m->b[HIGH] = fmiFalse;
    m->time = 0.0; m->initialized = 0;
}

static fmiStatus refuse(Lag *m, const char *call, const char *why) {
    m->functions.logger(m, m->name, fmiError, "error", "%s: %s", call, why);
    return fmiError;
}

FMI1_EXPORT const char *FMI1_FUNCTION(fmiGetTypesPlatform)(void) { return "standard32"; }
FMI1_EXPORT const char *FMI1_FUNCTION(fmiGetVersion)(void) { return "1.0"; }
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiSetDebugLogging)(fmiComponent c, fmiBoolean on) {
    (void)c; (void)on; return fmiOK;
}

FMI1_EXPORT fmiComponent FMI1_FUNCTION(fmiInstantiateSlave)(
        fmiString name, fmiString guid, fmiString location, fmiString mime, fmiReal timeout,
        fmiBoolean visible, fmiBoolean interactive, fmiCallbackFunctions functions, fmiBoolean logging) {
    (void)location; (void)mime; (void)timeout; (void)visible; (void)interactive; (void)logging;
    if (strcmp(guid, "{5f3b2a91-c4d7-4e08-a6b1-7d2e9c0f4a35}") != 0) {
        functions.logger(NULL, name, fmiError, "error", "fmiInstantiateSlave: wrong GUID %s", guid);
        return NULL;
    }
    Lag *m = calloc(1, sizeof(Lag));
    m->name = strdup(name);
    m->functions = functions;
    start_values(m);
    return m;
}

FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiInitializeSlave)(fmiComponent c, fmiReal start,
                                                        fmiBoolean stop_defined, fmiReal stop) {
    Lag *m = c;
    (void)stop_defined; (void)stop;
    if (m->initialized) return refuse(m, "fmiInitializeSlave", "initialized already");
    if (!(m->r[T] > 0)) return refuse(m, "fmiInitializeSlave", "T must be positive");
    m->time = start;
    m->r[Y] = m->r[X0];
    m->b[HIGH] = m->r[Y] > 0.5;
    m->initialized = 1;
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiDoStep)(fmiComponent c, fmiReal t, fmiReal h, fmiBoolean new_step) {
    Lag *m = c;
    (void)new_step;
    if (!m->initialized) return refuse(m, "fmiDoStep", "not initialized");
    if (h < 0) return refuse(m, "fmiDoStep", "negative step size");
    if (fabs(t - m->time) > 1e-9 * (1 + fabs(t))) return refuse(m, "fmiDoStep", "the step does not start where the last one ended");
    double u = m->r[U];
    m->r[Y] = u + (m->r[Y] - u) * exp(-h / m->r[T]);
    m->i[N] += 1;
    m->b[HIGH] = m->r[Y] > 0.5;
    m->time = t + h;
    return fmiOK;
}

FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiCancelStep)(fmiComponent c) { (void)c; return fmiError; }
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiTerminateSlave)(fmiComponent c) { (void)c; return fmiOK; }
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiResetSlave)(fmiComponent c) { start_values(c); return fmiOK; }
FMI1_EXPORT void FMI1_FUNCTION(fmiFreeSlaveInstance)(fmiComponent c) {
    Lag *m = c;
    if (m) { free(m->name); free(m); }
}

/* fmiGet<Type> and fmiSet<Type> of the values array `array` of `count` elements. */
#define ACCESSORS(Type, CType, array, count)                                                       \
    FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGet##Type)(fmiComponent c, const fmiValueReference vr[], \
                                                      size_t n, CType v[]) {                        \
        for (size_t k = 0; k < n; k++)                                                             \
            if (vr[k] >= (count)) return refuse(c, "fmiGet" #Type, "unknown value reference");    \
        for (size_t k = 0; k < n; k++) v[k] = ((Lag *)c)->array[vr[k]];                          \
        return fmiOK;                                                                              \
    }                                                                                              \
    FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiSet##Type)(fmiComponent c, const fmiValueReference vr[], \
                                                      size_t n, const CType v[]) {                  \
        for (size_t k = 0; k < n; k++)                                                             \
            if (vr[k] >= (count)) return refuse(c, "fmiSet" #Type, "unknown value reference");    \
        for (size_t k = 0; k < n; k++) ((Lag *)c)->array[vr[k]] = v[k];                          \
        return fmiOK;                                                                              \
    }

ACCESSORS(Real, fmiReal, r, N_REAL)
ACCESSORS(Integer, fmiInteger, i, N_INTEGER)
ACCESSORS(Boolean, fmiBoolean, b, N_BOOLEAN)

/* lag1 has no String variables: every value reference is unknown. */
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetString)(fmiComponent c, const fmiValueReference vr[], size_t n, fmiString v[]) {
    (void)vr; (void)v;
    return n ? refuse(c, "fmiGetString", "unknown value reference") : fmiOK;
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiSetString)(fmiComponent c, const fmiValueReference vr[], size_t n, const fmiString v[]) {
    (void)vr; (void)v;
    return n ? refuse(c, "fmiSetString", "unknown value reference") : fmiOK;
}

FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiSetRealInputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t n,
                                                                const fmiInteger order[], const fmiReal v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return refuse(c, "fmiSetRealInputDerivatives", "not supported (canInterpolateInputs is false)");
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetRealOutputDerivatives)(fmiComponent c, const fmiValueReference vr[], size_t n,
                                                                 const fmiInteger order[], fmiReal v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return refuse(c, "fmiGetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder is 0)");
}

FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetStatus)(fmiComponent c, const fmiStatusKind s, fmiStatus *v) {
    (void)c; (void)s; (void)v; return fmiDiscard;
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetRealStatus)(fmiComponent c, const fmiStatusKind s, fmiReal *v) {
    if (s != fmiLastSuccessfulTime) return fmiDiscard;
    *v = ((Lag *)c)->time;
    return fmiOK;
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetIntegerStatus)(fmiComponent c, const fmiStatusKind s, fmiInteger *v) {
    (void)c; (void)s; (void)v; return fmiDiscard;
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetBooleanStatus)(fmiComponent c, const fmiStatusKind s, fmiBoolean *v) {
    (void)c; (void)s; (void)v; return fmiDiscard;
}
FMI1_EXPORT fmiStatus FMI1_FUNCTION(fmiGetStringStatus)(fmiComponent c, const fmiStatusKind s, fmiString *v) {
    (void)c; (void)s; (void)v; return fmiDiscard;
}
