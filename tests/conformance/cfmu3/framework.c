/* A generic FMI 3.0 Co-Simulation front end over a Model (model.h).
 *
 * It defines every function of fmi3Functions.h (importers such as fmpy load
 * them all), with the standard's Co-Simulation state machine (instantiated,
 * configuration, initialization, event and step mode, terminated), checked
 * value references, types and array sizes, FMU states as copies of the value
 * arrays, and doStep's eventHandlingNeeded / terminateSimulation / earlyReturn /
 * lastSuccessfulTime from the model's step.  Model Exchange, Scheduled
 * Execution, clocks, derivatives and serialization answer fmi3Error with a log
 * message.  A function named in MODEL.refused does so too, and fmi3GetFloat32
 * is left out of the library altogether when CFMU3_OMIT_fmi3GetFloat32 is
 * defined (build.py's recipes say which FMU omits it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

static const size_t ELEMENT_SIZE[N_TYPES] = {
    sizeof(fmi3Float32), sizeof(fmi3Float64), sizeof(fmi3Int8), sizeof(fmi3UInt8), sizeof(fmi3Int16),
    sizeof(fmi3UInt16), sizeof(fmi3Int32), sizeof(fmi3UInt32), sizeof(fmi3Int64), sizeof(fmi3UInt64),
    sizeof(fmi3Boolean), sizeof(char *), sizeof(Bytes)};
static const char *const TYPE_NAME[N_TYPES] = {
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary"};
static const char *const MODE_NAME[] = {
    "Instantiated", "Configuration Mode", "Initialization Mode", "Event Mode", "Step Mode", "Terminated"};

void cfmu3_log(Instance *m, fmi3Status status, const char *category, const char *message) {
    if (m && m->logger) m->logger(m->environment, status, category, message);
}

static fmi3Status refuse(Instance *m, const char *call, const char *why) {
    char text[320];
    snprintf(text, sizeof text, "%s: %s", call, why);
    cfmu3_log(m, fmi3Error, "logStatusError", text);
    return fmi3Error;
}

/* fmi3Error with a message when the model lists `call` as refused. */
static int refused(Instance *m, const char *call) {
    if (!MODEL.refused) return 0;
    for (const char *const *name = MODEL.refused; *name; name++) {
        if (strcmp(*name, call) == 0) {
            refuse(m, call, "not implemented by this FMU");
            return 1;
        }
    }
    return 0;
}

static fmi3Status wrong_mode(Instance *m, const char *call, const char *allowed) {
    char why[200];
    snprintf(why, sizeof why, "not allowed in %s (only in %s)", MODE_NAME[m->mode], allowed);
    return refuse(m, call, why);
}

static char *copy_text(const char *text) {
    char *copy = malloc(strlen(text ? text : "") + 1);
    strcpy(copy, text ? text : "");
    return copy;
}

void cfmu3_set_string(Instance *m, int k, const char *text) {
    char *copy = copy_text(text);
    free(STR(m)[k]);
    STR(m)[k] = copy;
}

void cfmu3_set_binary(Instance *m, int k, const fmi3Byte *bytes, size_t size) {
    fmi3Byte *copy = malloc(size ? size : 1);
    if (size) memcpy(copy, bytes, size);
    free(BIN(m)[k].data);
    BIN(m)[k].data = copy;
    BIN(m)[k].size = size;
}

size_t cfmu3_size(const Instance *m, int vr) {
    const Variable *v = &MODEL.vars[vr];
    if (v->size_vr < 0) return (size_t)v->size;
    return (size_t)U64(m)[MODEL.vars[v->size_vr].first];
}

static void free_values(void *data[N_TYPES]) {
    for (int k = 0; data[T_STRING] && k < MODEL.count[T_STRING]; k++) free(((char **)data[T_STRING])[k]);
    for (int k = 0; data[T_BINARY] && k < MODEL.count[T_BINARY]; k++) free(((Bytes *)data[T_BINARY])[k].data);
    for (int t = 0; t < N_TYPES; t++) {
        free(data[t]);
        data[t] = NULL;
    }
}

static void allocate_values(void *data[N_TYPES]) {
    for (int t = 0; t < N_TYPES; t++) data[t] = calloc((size_t)MODEL.count[t] + 1, ELEMENT_SIZE[t]);
}

/* Deep copy of the value arrays of `from` into freshly allocated `to`. */
static void copy_values(void *to[N_TYPES], void *const from[N_TYPES]) {
    allocate_values(to);
    for (int t = 0; t < N_TYPES; t++) memcpy(to[t], from[t], ELEMENT_SIZE[t] * (size_t)MODEL.count[t]);
    for (int k = 0; k < MODEL.count[T_STRING]; k++)
        ((char **)to[T_STRING])[k] = copy_text(((char **)from[T_STRING])[k]);
    for (int k = 0; k < MODEL.count[T_BINARY]; k++) {
        const Bytes *b = &((Bytes *)from[T_BINARY])[k];
        Bytes *c = &((Bytes *)to[T_BINARY])[k];
        c->data = malloc(b->size ? b->size : 1);
        if (b->size) memcpy(c->data, b->data, b->size);
        c->size = b->size;
    }
}

static void start_values(Instance *m) {
    free_values(m->data);
    allocate_values(m->data);
    for (int k = 0; k < MODEL.count[T_STRING]; k++) STR(m)[k] = copy_text("");
    for (int k = 0; k < MODEL.count[T_BINARY]; k++) BIN(m)[k].data = malloc(1);
    m->time = m->start_time = 0.0;
    m->terminated = false;
    MODEL.start(m);
}

/* -- information and life cycle --------------------------------------------------- */
FMI3_Export const char *fmi3GetVersion(void) { return fmi3Version; }

FMI3_Export fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean on, size_t n,
                                           const fmi3String categories[]) {
    (void)instance; (void)on; (void)n; (void)categories;
    return fmi3OK;
}

FMI3_Export fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible, fmi3Boolean logging,
    fmi3Boolean event_mode_used, fmi3Boolean early_return_allowed, const fmi3ValueReference required[],
    size_t n_required, fmi3InstanceEnvironment environment, fmi3LogMessageCallback logger,
    fmi3IntermediateUpdateCallback intermediate) {
    (void)token; (void)resources; (void)visible; (void)logging; (void)required; (void)intermediate;
    Instance *m = calloc(1, sizeof(Instance));
    m->name = copy_text(name);
    m->environment = environment;
    m->logger = logger;
    m->event_mode_used = event_mode_used;
    m->early_return_allowed = early_return_allowed;
    m->mode = INSTANTIATED;
    if (n_required) {
        refuse(m, "fmi3InstantiateCoSimulation", "no intermediate variables (providesIntermediateUpdate=false)");
        free(m->name);
        free(m);
        return NULL;
    }
    start_values(m);
    return m;
}

FMI3_Export fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                                      fmi3Boolean visible, fmi3Boolean logging,
                                                      fmi3InstanceEnvironment environment,
                                                      fmi3LogMessageCallback logger) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging;
    if (logger) logger(environment, fmi3Error, "logStatusError", "fmi3InstantiateModelExchange: Co-Simulation only");
    return NULL;
}

FMI3_Export fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible, fmi3Boolean logging,
    fmi3InstanceEnvironment environment, fmi3LogMessageCallback logger, fmi3ClockUpdateCallback clock,
    fmi3LockPreemptionCallback lock, fmi3UnlockPreemptionCallback unlock) {
    (void)name; (void)token; (void)resources; (void)visible; (void)logging; (void)clock; (void)lock; (void)unlock;
    if (logger) logger(environment, fmi3Error, "logStatusError", "fmi3InstantiateScheduledExecution: Co-Simulation only");
    return NULL;
}

FMI3_Export void fmi3FreeInstance(fmi3Instance instance) {
    Instance *m = instance;
    if (!m) return;
    free_values(m->data);
    free(m->name);
    free(m);
}

FMI3_Export fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    Instance *m = instance;
    if (m->mode != INSTANTIATED) return wrong_mode(m, "fmi3EnterConfigurationMode", "Instantiated");
    m->mode = CONFIGURATION;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    Instance *m = instance;
    if (m->mode != CONFIGURATION) return wrong_mode(m, "fmi3ExitConfigurationMode", "Configuration Mode");
    for (int vr = 0; vr < MODEL.n_vars; vr++) {
        if (MODEL.vars[vr].size_vr >= 0 && cfmu3_size(m, vr) > (size_t)MODEL.vars[vr].size) {
            char why[160];
            snprintf(why, sizeof why, "the array with value reference %d holds at most %d elements, not %zu",
                     vr, MODEL.vars[vr].size, cfmu3_size(m, vr));
            return refuse(m, "fmi3ExitConfigurationMode", why);
        }
    }
    m->mode = INSTANTIATED;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean tolerance_defined,
                                                   fmi3Float64 tolerance, fmi3Float64 start,
                                                   fmi3Boolean stop_defined, fmi3Float64 stop) {
    Instance *m = instance;
    (void)stop_defined; (void)stop;
    if (m->mode != INSTANTIATED) return wrong_mode(m, "fmi3EnterInitializationMode", "Instantiated");
    m->tolerance_defined = tolerance_defined;
    m->tolerance = tolerance;
    m->time = m->start_time = start;
    m->mode = INITIALIZATION;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Instance *m = instance;
    if (m->mode != INITIALIZATION) return wrong_mode(m, "fmi3ExitInitializationMode", "Initialization Mode");
    fmi3Status status = MODEL.exit_initialization ? MODEL.exit_initialization(m) : fmi3OK;
    if (status <= fmi3Warning) m->mode = m->event_mode_used ? EVENT : STEPPING;
    return status;
}

FMI3_Export fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    Instance *m = instance;
    if (refused(m, "fmi3EnterEventMode")) return fmi3Error;
    if (!m->event_mode_used) return refuse(m, "fmi3EnterEventMode", "instantiated with eventModeUsed=false");
    if (m->mode != STEPPING) return wrong_mode(m, "fmi3EnterEventMode", "Step Mode");
    m->mode = EVENT;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    Instance *m = instance;
    if (m->mode != EVENT) return wrong_mode(m, "fmi3EnterStepMode", "Event Mode");
    m->mode = STEPPING;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3Terminate(fmi3Instance instance) {
    Instance *m = instance;
    m->mode = TERMINATED;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3Reset(fmi3Instance instance) {
    Instance *m = instance;
    m->mode = INSTANTIATED;
    start_values(m);
    return fmi3OK;
}

/* -- values ------------------------------------------------------------------------- */
/* Check the references of a get or set of `type` and that n_values is their total size. */
static fmi3Status check_refs(Instance *m, const char *call, int type, const fmi3ValueReference vr[], size_t n,
                             size_t n_values, int setting) {
    char why[200];
    size_t total = 0;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] >= (fmi3ValueReference)MODEL.n_vars) {
            snprintf(why, sizeof why, "value reference %u does not exist", vr[k]);
            return refuse(m, call, why);
        }
        const Variable *v = &MODEL.vars[vr[k]];
        if (v->type != type) {
            snprintf(why, sizeof why, "value reference %u is a %s, not a %s", vr[k], TYPE_NAME[v->type], TYPE_NAME[type]);
            return refuse(m, call, why);
        }
        if (setting && v->first == TIME) return refuse(m, call, "time (the independent variable) cannot be set");
        if (setting && v->structural && m->mode != CONFIGURATION) {
            snprintf(why, sizeof why, "value reference %u is a structural parameter: set it in Configuration Mode", vr[k]);
            return refuse(m, call, why);
        }
        total += cfmu3_size(m, (int)vr[k]);
    }
    if (total != n_values) {
        snprintf(why, sizeof why, "nValues is %zu, the variables have %zu elements", n_values, total);
        return refuse(m, call, why);
    }
    return fmi3OK;
}

#define DEFINE_GET(TYPE, T, ARRAY)                                                                   \
    FMI3_Export fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, \
                                         fmi3##TYPE values[], size_t n_values) {                     \
        Instance *m = instance;                                                                     \
        if (refused(m, "fmi3Get" #TYPE)) return fmi3Error;                                          \
        if (check_refs(m, "fmi3Get" #TYPE, T, vr, n, n_values, 0)) return fmi3Error;                \
        if (MODEL.outputs) MODEL.outputs(m);                                                        \
        size_t j = 0;                                                                               \
        for (size_t k = 0; k < n; k++) {                                                            \
            const Variable *v = &MODEL.vars[vr[k]];                                                 \
            size_t size = cfmu3_size(m, (int)vr[k]);                                                \
            for (size_t e = 0; e < size; e++)                                                       \
                values[j++] = v->first == TIME ? (fmi3##TYPE)m->time : ARRAY(m)[v->first + e];      \
        }                                                                                           \
        return fmi3OK;                                                                              \
    }

#define DEFINE_SET(TYPE, T, ARRAY)                                                                   \
    FMI3_Export fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t n, \
                                         const fmi3##TYPE values[], size_t n_values) {               \
        Instance *m = instance;                                                                     \
        if (refused(m, "fmi3Set" #TYPE)) return fmi3Error;                                          \
        if (check_refs(m, "fmi3Set" #TYPE, T, vr, n, n_values, 1)) return fmi3Error;                \
        size_t j = 0;                                                                               \
        for (size_t k = 0; k < n; k++) {                                                            \
            const Variable *v = &MODEL.vars[vr[k]];                                                 \
            size_t size = cfmu3_size(m, (int)vr[k]);                                                \
            for (size_t e = 0; e < size; e++) ARRAY(m)[v->first + e] = values[j++];                 \
        }                                                                                           \
        return fmi3OK;                                                                              \
    }

#define DEFINE_ACCESS(TYPE, T, ARRAY) DEFINE_GET(TYPE, T, ARRAY) DEFINE_SET(TYPE, T, ARRAY)

#ifndef CFMU3_OMIT_fmi3GetFloat32
DEFINE_GET(Float32, T_FLOAT32, F32)
#endif
DEFINE_SET(Float32, T_FLOAT32, F32)
DEFINE_ACCESS(Float64, T_FLOAT64, F64)
DEFINE_ACCESS(Int8, T_INT8, I8)
DEFINE_ACCESS(UInt8, T_UINT8, U8)
DEFINE_ACCESS(Int16, T_INT16, I16)
DEFINE_ACCESS(UInt16, T_UINT16, U16)
DEFINE_ACCESS(Int32, T_INT32, I32)
DEFINE_ACCESS(UInt32, T_UINT32, U32)
DEFINE_ACCESS(Int64, T_INT64, I64)
DEFINE_ACCESS(UInt64, T_UINT64, U64)
DEFINE_ACCESS(Boolean, T_BOOLEAN, BOOL)

FMI3_Export fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                     fmi3String values[], size_t n_values) {
    Instance *m = instance;
    if (refused(m, "fmi3GetString")) return fmi3Error;
    if (check_refs(m, "fmi3GetString", T_STRING, vr, n, n_values, 0)) return fmi3Error;
    if (MODEL.outputs) MODEL.outputs(m);
    size_t j = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t e = 0; e < cfmu3_size(m, (int)vr[k]); e++) values[j++] = STR(m)[MODEL.vars[vr[k]].first + e];
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                     const fmi3String values[], size_t n_values) {
    Instance *m = instance;
    if (refused(m, "fmi3SetString")) return fmi3Error;
    if (check_refs(m, "fmi3SetString", T_STRING, vr, n, n_values, 1)) return fmi3Error;
    size_t j = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t e = 0; e < cfmu3_size(m, (int)vr[k]); e++)
            cfmu3_set_string(m, MODEL.vars[vr[k]].first + (int)e, values[j++]);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                     size_t sizes[], fmi3Binary values[], size_t n_values) {
    Instance *m = instance;
    if (refused(m, "fmi3GetBinary")) return fmi3Error;
    if (check_refs(m, "fmi3GetBinary", T_BINARY, vr, n, n_values, 0)) return fmi3Error;
    if (MODEL.outputs) MODEL.outputs(m);
    size_t j = 0;
    for (size_t k = 0; k < n; k++) {
        for (size_t e = 0; e < cfmu3_size(m, (int)vr[k]); e++, j++) {
            const Bytes *b = &BIN(m)[MODEL.vars[vr[k]].first + e];
            values[j] = b->data;
            sizes[j] = b->size;
        }
    }
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                     const size_t sizes[], const fmi3Binary values[], size_t n_values) {
    Instance *m = instance;
    if (refused(m, "fmi3SetBinary")) return fmi3Error;
    if (check_refs(m, "fmi3SetBinary", T_BINARY, vr, n, n_values, 1)) return fmi3Error;
    size_t j = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t e = 0; e < cfmu3_size(m, (int)vr[k]); e++, j++)
            cfmu3_set_binary(m, MODEL.vars[vr[k]].first + (int)e, values[j], sizes[j]);
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                    fmi3Clock values[]) {
    (void)vr; (void)n; (void)values;
    return refuse(instance, "fmi3GetClock", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                    const fmi3Clock values[]) {
    (void)vr; (void)n; (void)values;
    return refuse(instance, "fmi3SetClock", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference vr,
                                                           size_t *n) {
    (void)vr; (void)n;
    return refuse(instance, "fmi3GetNumberOfVariableDependencies", "see the modelDescription's ModelStructure");
}

FMI3_Export fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                                   size_t element_of_dependent[], fmi3ValueReference independents[],
                                                   size_t element_of_independents[], fmi3DependencyKind kinds[],
                                                   size_t n) {
    (void)dependent; (void)element_of_dependent; (void)independents; (void)element_of_independents;
    (void)kinds; (void)n;
    return refuse(instance, "fmi3GetVariableDependencies", "see the modelDescription's ModelStructure");
}

/* -- FMU state: a copy of the instance's values and its time and mode ---------------- */
typedef struct {
    void *data[N_TYPES];
    double time, start_time;
    int mode;
    bool terminated;
} State;

static fmi3Status no_state(Instance *m, const char *call) {
    if (refused(m, call)) return fmi3Error;
    if (!MODEL.can_get_and_set_state) return refuse(m, call, "not supported (canGetAndSetFMUState=false)");
    return fmi3OK;
}

static void free_state(State *s) {
    if (!s) return;
    free_values(s->data);
    free(s);
}

FMI3_Export fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state) {
    Instance *m = instance;
    if (no_state(m, "fmi3GetFMUState")) return fmi3Error;
    if (*state) free_state(*state);
    State *s = calloc(1, sizeof(State));
    copy_values(s->data, m->data);
    s->time = m->time;
    s->start_time = m->start_time;
    s->mode = m->mode;
    s->terminated = m->terminated;
    *state = s;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state) {
    Instance *m = instance;
    const State *s = state;
    if (no_state(m, "fmi3SetFMUState")) return fmi3Error;
    if (!s) return refuse(m, "fmi3SetFMUState", "no state given");
    free_values(m->data);
    copy_values(m->data, s->data);
    m->time = s->time;
    m->start_time = s->start_time;
    m->mode = s->mode;
    m->terminated = s->terminated;
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state) {
    if (no_state(instance, "fmi3FreeFMUState")) return fmi3Error;
    if (state && *state) {
        free_state(*state);
        *state = NULL;
    }
    return fmi3OK;
}

FMI3_Export fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size) {
    (void)state; (void)size;
    return refuse(instance, "fmi3SerializedFMUStateSize", "not supported (canSerializeFMUState=false)");
}

FMI3_Export fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte bytes[],
                                             size_t size) {
    (void)state; (void)bytes; (void)size;
    return refuse(instance, "fmi3SerializeFMUState", "not supported (canSerializeFMUState=false)");
}

FMI3_Export fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte bytes[], size_t size,
                                               fmi3FMUState *state) {
    (void)bytes; (void)size; (void)state;
    return refuse(instance, "fmi3DeserializeFMUState", "not supported (canSerializeFMUState=false)");
}

FMI3_Export fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                    size_t n_unknowns, const fmi3ValueReference knowns[],
                                                    size_t n_knowns, const fmi3Float64 seed[], size_t n_seed,
                                                    fmi3Float64 sensitivity[], size_t n_sensitivity) {
    (void)unknowns; (void)n_unknowns; (void)knowns; (void)n_knowns; (void)seed; (void)n_seed;
    (void)sensitivity; (void)n_sensitivity;
    return refuse(instance, "fmi3GetDirectionalDerivative", "not provided (providesDirectionalDerivatives=false)");
}

FMI3_Export fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                                size_t n_unknowns, const fmi3ValueReference knowns[],
                                                size_t n_knowns, const fmi3Float64 seed[], size_t n_seed,
                                                fmi3Float64 sensitivity[], size_t n_sensitivity) {
    (void)unknowns; (void)n_unknowns; (void)knowns; (void)n_knowns; (void)seed; (void)n_seed;
    (void)sensitivity; (void)n_sensitivity;
    return refuse(instance, "fmi3GetAdjointDerivative", "not provided (providesAdjointDerivatives=false)");
}

/* -- clocks (none) ------------------------------------------------------------------ */
FMI3_Export fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                              fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)n; (void)intervals; (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalDecimal", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                               fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                               fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)n; (void)counters; (void)resolutions; (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalFraction", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                           fmi3Float64 shifts[]) {
    (void)vr; (void)n; (void)shifts;
    return refuse(instance, "fmi3GetShiftDecimal", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                            fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)vr; (void)n; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3GetShiftFraction", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                              const fmi3Float64 intervals[]) {
    (void)vr; (void)n; (void)intervals;
    return refuse(instance, "fmi3SetIntervalDecimal", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                               const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)n; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3SetIntervalFraction", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                           const fmi3Float64 shifts[]) {
    (void)vr; (void)n; (void)shifts;
    return refuse(instance, "fmi3SetShiftDecimal", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                            const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)n; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3SetShiftFraction", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return refuse(instance, "fmi3EvaluateDiscreteStates", "the FMU has no clocks");
}

FMI3_Export fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clock,
                                                  fmi3Float64 time) {
    (void)clock; (void)time;
    return refuse(instance, "fmi3ActivateModelPartition", "Co-Simulation only");
}

/* -- events --------------------------------------------------------------------------- */
FMI3_Export fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *need_update,
                                                fmi3Boolean *terminate, fmi3Boolean *nominals_changed,
                                                fmi3Boolean *values_changed, fmi3Boolean *next_defined,
                                                fmi3Float64 *next_time) {
    Instance *m = instance;
    if (refused(m, "fmi3UpdateDiscreteStates")) return fmi3Error;
    if (m->mode != EVENT) return wrong_mode(m, "fmi3UpdateDiscreteStates", "Event Mode");
    EventResult e = {false, false, false, 0.0};
    fmi3Status status = MODEL.update_discrete_states ? MODEL.update_discrete_states(m, &e) : fmi3OK;
    if (e.terminate) m->terminated = true;
    *need_update = e.discrete_states_need_update;
    *terminate = e.terminate;
    *nominals_changed = false;
    *values_changed = false;
    *next_defined = e.next_event_time_defined;
    *next_time = e.next_event_time_defined ? e.next_event_time : 0.0;
    return status;
}

/* -- Model Exchange (not provided) ------------------------------------------------- */
FMI3_Export fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterContinuousTimeMode", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean no_set_prior,
                                                   fmi3Boolean *enter_event_mode, fmi3Boolean *terminate) {
    (void)no_set_prior; (void)enter_event_mode; (void)terminate;
    return refuse(instance, "fmi3CompletedIntegratorStep", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    return refuse(instance, "fmi3SetTime", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return refuse(instance, "fmi3SetContinuousStates", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t n) {
    (void)dx; (void)n;
    return refuse(instance, "fmi3GetContinuousStateDerivatives", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 z[], size_t n) {
    (void)z; (void)n;
    return refuse(instance, "fmi3GetEventIndicators", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t n) {
    (void)x; (void)n;
    return refuse(instance, "fmi3GetContinuousStates", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t n) {
    (void)nominals; (void)n;
    return refuse(instance, "fmi3GetNominalsOfContinuousStates", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *n) {
    (void)n;
    return refuse(instance, "fmi3GetNumberOfEventIndicators", "Co-Simulation only");
}

FMI3_Export fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *n) {
    (void)n;
    return refuse(instance, "fmi3GetNumberOfContinuousStates", "Co-Simulation only");
}

/* -- co-simulation ------------------------------------------------------------------ */
FMI3_Export fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                                const fmi3Int32 orders[], fmi3Float64 values[], size_t n_values) {
    (void)vr; (void)n; (void)orders; (void)values; (void)n_values;
    return refuse(instance, "fmi3GetOutputDerivatives", "not provided (maxOutputDerivativeOrder=0)");
}

FMI3_Export fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean no_set_prior,
                                  fmi3Boolean *event_handling_needed, fmi3Boolean *terminate,
                                  fmi3Boolean *early_return, fmi3Float64 *last_successful_time) {
    Instance *m = instance;
    (void)no_set_prior;
    *event_handling_needed = false;
    *terminate = false;
    *early_return = false;
    *last_successful_time = m->time;
    if (refused(m, "fmi3DoStep")) return fmi3Error;
    if (m->mode != STEPPING) return wrong_mode(m, "fmi3DoStep", "Step Mode");
    if (m->terminated) return refuse(m, "fmi3DoStep", "the model has ended the simulation");
    if (!(h > 0)) return refuse(m, "fmi3DoStep", "communication step size must be > 0");
    if (fabs(t - m->time) > 1e-9 * (fabs(t) + h))
        return refuse(m, "fmi3DoStep", "currentCommunicationPoint is not the FMU's time");
    m->time = t;
    StepResult r = {false, false, false, t + h};
    fmi3Status status = MODEL.step(m, h, &r);
    if (status > fmi3Warning) return status;
    if (r.early_return && !m->early_return_allowed) {
        return refuse(m, "fmi3DoStep", "the model returned early although earlyReturnAllowed=false");
    }
    m->time = r.end_time;
    if (r.terminate) m->terminated = true;
    *event_handling_needed = r.event_handling_needed && m->event_mode_used;
    *terminate = r.terminate;
    *early_return = r.early_return;
    *last_successful_time = r.end_time;
    return status;
}
