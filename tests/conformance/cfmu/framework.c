/* A generic FMI 2.0 Co-Simulation front end over a Model (model.h).
 *
 * It implements the whole FMI 2.0 CS API with the standard's state machine
 * (instantiated -> initialization mode -> stepping -> terminated), range-checked
 * value references, copies of the value arrays as FMU states (and their
 * serialization), and fmi2GetRealStatus(fmi2LastSuccessfulTime) /
 * fmi2GetBooleanStatus(fmi2Terminated) for models that end the run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

void cfmu_log(Instance *m, fmi2Status status, const char *category, const char *message) {
    if (m && m->callbacks && m->callbacks->logger)
        m->callbacks->logger(m->callbacks->componentEnvironment, m->name, status, category, "%s", message);
}

static fmi2Status refuse(Instance *m, const char *call, const char *why) {
    char text[256];
    snprintf(text, sizeof text, "%s: %s", call, why);
    cfmu_log(m, fmi2Error, "logStatusError", text);
    return fmi2Error;
}

static char *copy_string(const char *text) {
    char *copy = malloc(strlen(text ? text : "") + 1);
    strcpy(copy, text ? text : "");
    return copy;
}

static void free_strings(char **s) {
    for (int k = 0; k < MODEL.n_string; k++) {
        free(s[k]);
        s[k] = NULL;
    }
}

static void start_values(Instance *m) {
    memset(m->r, 0, sizeof(double) * (MODEL.n_real + 1));
    memset(m->i, 0, sizeof(int) * (MODEL.n_integer + 1));
    memset(m->b, 0, sizeof(int) * (MODEL.n_boolean + 1));
    free_strings(m->s);
    for (int k = 0; k < MODEL.n_string; k++) m->s[k] = copy_string("");
    m->time = 0.0;
    m->start_time = 0.0;
    m->terminated = 0;
    m->last_successful_time = 0.0;
    m->tolerance_defined = 0;
    m->tolerance = 0.0;
    MODEL.start(m);
}

/* -- information -------------------------------------------------------------- */
FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}

/* -- life cycle --------------------------------------------------------------- */
FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                          fmi2String resources, const fmi2CallbackFunctions *callbacks,
                                          fmi2Boolean visible, fmi2Boolean logging) {
    (void)guid; (void)resources; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Instance *m = calloc(1, sizeof(Instance));
    m->r = calloc(MODEL.n_real + 1, sizeof(double));
    m->i = calloc(MODEL.n_integer + 1, sizeof(int));
    m->b = calloc(MODEL.n_boolean + 1, sizeof(int));
    m->s = calloc(MODEL.n_string + 1, sizeof(char *));
    m->name = copy_string(name);
    m->callbacks = callbacks;
    m->mode = INSTANTIATED;
    start_values(m);
    return m;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) {
    Instance *m = c;
    if (!m) return;
    free_strings(m->s);
    free(m->s); free(m->b); free(m->i); free(m->r); free(m->name);
    free(m);
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                                           fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
    Instance *m = c;
    (void)stop_defined; (void)stop;
    if (m->mode != INSTANTIATED) return refuse(m, "fmi2SetupExperiment", "only allowed after fmi2Instantiate");
    m->tolerance_defined = tolerance_defined;
    m->tolerance = tolerance;
    m->time = m->start_time = m->last_successful_time = start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != INSTANTIATED) return refuse(m, "fmi2EnterInitializationMode", "only allowed once, after fmi2SetupExperiment");
    m->mode = INITIALIZATION;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != INITIALIZATION) return refuse(m, "fmi2ExitInitializationMode", "not in initialization mode");
    fmi2Status status = MODEL.exit_initialization ? MODEL.exit_initialization(m) : fmi2OK;
    if (status <= fmi2Warning) m->mode = STEPPING;
    return status;
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *m = c;
    m->mode = TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Instance *m = c;
    m->mode = INSTANTIATED;
    start_values(m);
    return fmi2OK;
}

/* -- values ------------------------------------------------------------------- */
static fmi2Status check_refs(Instance *m, const char *call, const fmi2ValueReference vr[], size_t n, int count) {
    for (size_t k = 0; k < n; k++) {
        if ((int)vr[k] >= count) {
            char why[96];
            snprintf(why, sizeof why, "value reference %u does not exist", vr[k]);
            return refuse(m, call, why);
        }
    }
    return fmi2OK;
}

static fmi2Status before_get(Instance *m) {
    if (MODEL.outputs) MODEL.outputs(m);
    return fmi2OK;
}

/* The eight accessors share one shape: check the references, then copy element by
 * element; getters first let the model refresh its outputs, setters store with STORE. */
#define DEFINE_GET(TYPE, FIELD, COUNT)                                                              \
    FMI2_EXPORT fmi2Status fmi2Get##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t n, \
                                         fmi2##TYPE v[]) {                                         \
        Instance *m = c;                                                                           \
        if (check_refs(m, "fmi2Get" #TYPE, vr, n, MODEL.COUNT)) return fmi2Error;                  \
        before_get(m);                                                                             \
        for (size_t k = 0; k < n; k++) v[k] = m->FIELD[vr[k]];                                     \
        return fmi2OK;                                                                             \
    }

#define DEFINE_SET(TYPE, COUNT, STORE)                                                             \
    FMI2_EXPORT fmi2Status fmi2Set##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t n, \
                                         const fmi2##TYPE v[]) {                                   \
        Instance *m = c;                                                                           \
        if (check_refs(m, "fmi2Set" #TYPE, vr, n, MODEL.COUNT)) return fmi2Error;                  \
        for (size_t k = 0; k < n; k++) { STORE; }                                                  \
        return fmi2OK;                                                                             \
    }

static void store_string(Instance *m, fmi2ValueReference vr, fmi2String value) {
    char *copy = copy_string(value);
    free(m->s[vr]);
    m->s[vr] = copy;
}

DEFINE_GET(Real, r, n_real)
DEFINE_GET(Integer, i, n_integer)
DEFINE_GET(Boolean, b, n_boolean)
DEFINE_GET(String, s, n_string)

DEFINE_SET(Real, n_real, m->r[vr[k]] = v[k])
DEFINE_SET(Integer, n_integer, m->i[vr[k]] = v[k])
DEFINE_SET(Boolean, n_boolean, m->b[vr[k]] = v[k] ? fmi2True : fmi2False)
DEFINE_SET(String, n_string, store_string(m, vr[k], v[k]))

/* -- FMU state: a copy of the instance ------------------------------------------ */
static Instance *snapshot(const Instance *m) {
    Instance *s = calloc(1, sizeof(Instance));
    *s = *m;
    s->r = malloc(sizeof(double) * (MODEL.n_real + 1));
    s->i = malloc(sizeof(int) * (MODEL.n_integer + 1));
    s->b = malloc(sizeof(int) * (MODEL.n_boolean + 1));
    s->s = calloc(MODEL.n_string + 1, sizeof(char *));
    memcpy(s->r, m->r, sizeof(double) * (MODEL.n_real + 1));
    memcpy(s->i, m->i, sizeof(int) * (MODEL.n_integer + 1));
    memcpy(s->b, m->b, sizeof(int) * (MODEL.n_boolean + 1));
    for (int k = 0; k < MODEL.n_string; k++) s->s[k] = copy_string(m->s[k]);
    s->name = NULL;
    return s;
}

static void restore(Instance *m, const Instance *s) {
    memcpy(m->r, s->r, sizeof(double) * (MODEL.n_real + 1));
    memcpy(m->i, s->i, sizeof(int) * (MODEL.n_integer + 1));
    memcpy(m->b, s->b, sizeof(int) * (MODEL.n_boolean + 1));
    for (int k = 0; k < MODEL.n_string; k++) {
        free(m->s[k]);
        m->s[k] = copy_string(s->s[k]);
    }
    m->time = s->time;
    m->start_time = s->start_time;
    m->mode = s->mode;
    m->terminated = s->terminated;
    m->last_successful_time = s->last_successful_time;
}

static void free_snapshot(Instance *s) {
    if (!s) return;
    free_strings(s->s);
    free(s->s); free(s->b); free(s->i); free(s->r);
    free(s);
}

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *m = c;
    if (*state) free_snapshot(*state);
    *state = snapshot(m);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Instance *m = c;
    if (!state) return refuse(m, "fmi2SetFMUstate", "no state given");
    restore(m, state);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c;
    if (state && *state) {
        free_snapshot(*state);
        *state = NULL;
    }
    return fmi2OK;
}

/* Serialized layout: five doubles/ints of the instance header, then the value arrays,
 * then each string with its terminating zero. */
static size_t serialized_size(const Instance *m) {
    size_t size = 3 * sizeof(double) + 2 * sizeof(int)
                + sizeof(double) * MODEL.n_real + sizeof(int) * (MODEL.n_integer + MODEL.n_boolean);
    for (int k = 0; k < MODEL.n_string; k++) size += strlen(m->s[k]) + 1;
    return size;
}

FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c;
    *size = serialized_size(state);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    Instance *m = c, *s = state;
    if (size < serialized_size(s)) return refuse(m, "fmi2SerializeFMUstate", "buffer too small");
    char *p = bytes;
    memcpy(p, &s->time, sizeof(double)); p += sizeof(double);
    memcpy(p, &s->start_time, sizeof(double)); p += sizeof(double);
    memcpy(p, &s->last_successful_time, sizeof(double)); p += sizeof(double);
    memcpy(p, &s->mode, sizeof(int)); p += sizeof(int);
    memcpy(p, &s->terminated, sizeof(int)); p += sizeof(int);
    memcpy(p, s->r, sizeof(double) * MODEL.n_real); p += sizeof(double) * MODEL.n_real;
    memcpy(p, s->i, sizeof(int) * MODEL.n_integer); p += sizeof(int) * MODEL.n_integer;
    memcpy(p, s->b, sizeof(int) * MODEL.n_boolean); p += sizeof(int) * MODEL.n_boolean;
    for (int k = 0; k < MODEL.n_string; k++) {
        size_t n = strlen(s->s[k]) + 1;
        memcpy(p, s->s[k], n);
        p += n;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                               fmi2FMUstate *state) {
    Instance *m = c;
    size_t fixed = 3 * sizeof(double) + 2 * sizeof(int)
                 + sizeof(double) * MODEL.n_real + sizeof(int) * (MODEL.n_integer + MODEL.n_boolean);
    if (size < fixed) return refuse(m, "fmi2DeSerializeFMUstate", "too few bytes");
    Instance *s = snapshot(m);
    const char *p = bytes, *end = bytes + size;
    memcpy(&s->time, p, sizeof(double)); p += sizeof(double);
    memcpy(&s->start_time, p, sizeof(double)); p += sizeof(double);
    memcpy(&s->last_successful_time, p, sizeof(double)); p += sizeof(double);
    memcpy(&s->mode, p, sizeof(int)); p += sizeof(int);
    memcpy(&s->terminated, p, sizeof(int)); p += sizeof(int);
    memcpy(s->r, p, sizeof(double) * MODEL.n_real); p += sizeof(double) * MODEL.n_real;
    memcpy(s->i, p, sizeof(int) * MODEL.n_integer); p += sizeof(int) * MODEL.n_integer;
    memcpy(s->b, p, sizeof(int) * MODEL.n_boolean); p += sizeof(int) * MODEL.n_boolean;
    for (int k = 0; k < MODEL.n_string; k++) {
        size_t n = strnlen(p, (size_t)(end - p));
        if (p + n >= end) {
            free_snapshot(s);
            return refuse(m, "fmi2DeSerializeFMUstate", "truncated string");
        }
        free(s->s[k]);
        s->s[k] = copy_string(p);
        p += n + 1;
    }
    if (*state) free_snapshot(*state);
    *state = s;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz,
                                                    const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return refuse(c, "fmi2GetDirectionalDerivative", "not provided (providesDirectionalDerivative=false)");
}

/* -- co-simulation -------------------------------------------------------------- */
FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return refuse(c, "fmi2SetRealInputDerivatives", "not provided (canInterpolateInputs=false)");
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    return refuse(c, "fmi2GetRealOutputDerivatives", "not provided (maxOutputDerivativeOrder=0)");
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    Instance *m = c;
    (void)no_set_prior;
    if (m->mode != STEPPING) return refuse(m, "fmi2DoStep", "only allowed after fmi2ExitInitializationMode");
    if (m->terminated) return refuse(m, "fmi2DoStep", "the model has ended the simulation");
    if (!(h > 0)) return refuse(m, "fmi2DoStep", "communication step size must be > 0");
    if (fabs(t - m->time) > 1e-9 * (fabs(t) + h)) return refuse(m, "fmi2DoStep", "currentCommunicationPoint is not the FMU's time");
    fmi2Status status = MODEL.step(m, h);
    if (status == fmi2OK || status == fmi2Warning) {
        m->time = t + h;
        m->last_successful_time = m->time;
    }
    return status;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {
    return refuse(c, "fmi2CancelStep", "steps are never pending");
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)s; (void)v;
    return refuse(c, "fmi2GetStatus", "no asynchronous steps");
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    Instance *m = c;
    if (s != fmi2LastSuccessfulTime) return refuse(m, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime");
    *v = m->last_successful_time;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)s; (void)v;
    return refuse(c, "fmi2GetIntegerStatus", "no integer status");
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    Instance *m = c;
    if (s != fmi2Terminated) return refuse(m, "fmi2GetBooleanStatus", "only fmi2Terminated");
    *v = m->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)s; (void)v;
    return refuse(c, "fmi2GetStringStatus", "no string status");
}
