/* A generic FMI 2.0 Model Exchange front end over a Model (model.h).
 *
 * It implements the FMI 2.0 ME API with the standard's modes (instantiated ->
 * initialization -> event <-> continuous time -> terminated): continuous states
 * are set only in continuous-time mode, discrete (Integer, Boolean) inputs only in
 * initialization and event mode, time moves only forward between events; a
 * call out of its mode is fmi2Error with a message.  The FMU state is a copy of the
 * value arrays and the event bookkeeping. */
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

static void start_values(Instance *m) {
    memset(m->r, 0, sizeof(double) * (MODEL.n_real + 1));
    memset(m->i, 0, sizeof(int) * (MODEL.n_integer + 1));
    memset(m->b, 0, sizeof(int) * (MODEL.n_boolean + 1));
    m->time = 0.0;
    m->time_event_defined = 0;
    m->next_event_time = 0.0;
    m->passes = 0;
    MODEL.start(m);
}

/* -- information and life cycle ------------------------------------------------ */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions *callbacks, fmi2Boolean visible, fmi2Boolean logging) {
    (void)guid; (void)resources; (void)visible; (void)logging;
    if (type != fmi2ModelExchange) return NULL;
    Instance *m = calloc(1, sizeof(Instance));
    m->r = calloc(MODEL.n_real + 1, sizeof(double));
    m->i = calloc(MODEL.n_integer + 1, sizeof(int));
    m->b = calloc(MODEL.n_boolean + 1, sizeof(int));
    char *copy = malloc(strlen(name) + 1);
    strcpy(copy, name);
    m->name = copy;
    m->callbacks = callbacks;
    m->mode = INSTANTIATED;
    start_values(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *m = c;
    if (!m) return;
    free(m->b); free(m->i); free(m->r); free((char *)m->name);
    free(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                               fmi2Real start, fmi2Boolean stop_defined, fmi2Real stop) {
    Instance *m = c;
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    if (m->mode != INSTANTIATED) return refuse(m, "fmi2SetupExperiment", "only allowed after fmi2Instantiate");
    m->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != INSTANTIATED) return refuse(m, "fmi2EnterInitializationMode", "only allowed once, after fmi2SetupExperiment");
    m->mode = INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != INITIALIZATION) return refuse(m, "fmi2ExitInitializationMode", "not in initialization mode");
    fmi2Status status = MODEL.exit_initialization ? MODEL.exit_initialization(m) : fmi2OK;
    if (status <= fmi2Warning) m->mode = EVENT;
    return status;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    ((Instance *)c)->mode = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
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

static int discrete_settable(const Instance *m) {
    return m->mode == INSTANTIATED || m->mode == INITIALIZATION || m->mode == EVENT;
}

#define DEFINE_GET(TYPE, FIELD, COUNT)                                                              \
    fmi2Status fmi2Get##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2##TYPE v[]) { \
        Instance *m = c;                                                                           \
        if (check_refs(m, "fmi2Get" #TYPE, vr, n, MODEL.COUNT)) return fmi2Error;                  \
        MODEL.evaluate(m);                                                                         \
        for (size_t k = 0; k < n; k++) v[k] = m->FIELD[vr[k]];                                     \
        return fmi2OK;                                                                             \
    }

DEFINE_GET(Real, r, n_real)
DEFINE_GET(Integer, i, n_integer)
DEFINE_GET(Boolean, b, n_boolean)

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *m = c;
    if (check_refs(m, "fmi2SetReal", vr, n, MODEL.n_real)) return fmi2Error;
    for (size_t k = 0; k < n; k++) m->r[vr[k]] = v[k];
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *m = c;
    if (check_refs(m, "fmi2SetInteger", vr, n, MODEL.n_integer)) return fmi2Error;
    if (!discrete_settable(m)) return refuse(m, "fmi2SetInteger", "a discrete input is set in event mode only");
    for (size_t k = 0; k < n; k++) m->i[vr[k]] = v[k];
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Instance *m = c;
    if (check_refs(m, "fmi2SetBoolean", vr, n, MODEL.n_boolean)) return fmi2Error;
    if (!discrete_settable(m)) return refuse(m, "fmi2SetBoolean", "a discrete input is set in event mode only");
    for (size_t k = 0; k < n; k++) m->b[vr[k]] = v[k] ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v;
    return n ? refuse(c, "fmi2GetString", "the model has no String variables") : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v;
    return n ? refuse(c, "fmi2SetString", "the model has no String variables") : fmi2OK;
}

/* -- FMU state: a copy of the instance ------------------------------------------ */
static Instance *snapshot(const Instance *m) {
    Instance *s = calloc(1, sizeof(Instance));
    *s = *m;
    s->r = malloc(sizeof(double) * (MODEL.n_real + 1));
    s->i = malloc(sizeof(int) * (MODEL.n_integer + 1));
    s->b = malloc(sizeof(int) * (MODEL.n_boolean + 1));
    memcpy(s->r, m->r, sizeof(double) * (MODEL.n_real + 1));
    memcpy(s->i, m->i, sizeof(int) * (MODEL.n_integer + 1));
    memcpy(s->b, m->b, sizeof(int) * (MODEL.n_boolean + 1));
    return s;
}

static void free_snapshot(Instance *s) {
    if (!s) return;
    free(s->b); free(s->i); free(s->r);
    free(s);
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    if (*state) free_snapshot(*state);
    *state = snapshot(c);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Instance *m = c, *s = state;
    if (!s) return refuse(m, "fmi2SetFMUstate", "no state given");
    memcpy(m->r, s->r, sizeof(double) * (MODEL.n_real + 1));
    memcpy(m->i, s->i, sizeof(int) * (MODEL.n_integer + 1));
    memcpy(m->b, s->b, sizeof(int) * (MODEL.n_boolean + 1));
    m->time = s->time;
    m->mode = s->mode;
    m->time_event_defined = s->time_event_defined;
    m->next_event_time = s->next_event_time;
    m->passes = s->passes;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c;
    if (state && *state) {
        free_snapshot(*state);
        *state = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    (void)s; (void)size;
    return refuse(c, "fmi2SerializedFMUstateSize", "not provided (canSerializeFMUstate=false)");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s; (void)b; (void)n;
    return refuse(c, "fmi2SerializeFMUstate", "not provided (canSerializeFMUstate=false)");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) {
    (void)s; (void)b; (void)n;
    return refuse(c, "fmi2DeSerializeFMUstate", "not provided (canSerializeFMUstate=false)");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return refuse(c, "fmi2GetDirectionalDerivative", "not provided (providesDirectionalDerivative=false)");
}

/* -- model exchange -------------------------------------------------------------- */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != CONTINUOUS_TIME && m->mode != EVENT) return refuse(m, "fmi2EnterEventMode", "not in continuous-time mode");
    m->mode = EVENT;
    m->passes = 0;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Instance *m = c;
    if (m->mode != EVENT) return refuse(m, "fmi2NewDiscreteStates", "only allowed in event mode");
    Update update = {0, 0, 0};
    m->passes++;
    MODEL.event(m, &update);
    info->newDiscreteStatesNeeded = update.again ? fmi2True : fmi2False;
    info->terminateSimulation = update.terminate ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = update.states_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = m->time_event_defined ? fmi2True : fmi2False;
    info->nextEventTime = m->next_event_time;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    Instance *m = c;
    if (m->mode != EVENT) return refuse(m, "fmi2EnterContinuousTimeMode", "only allowed in event mode");
    m->mode = CONTINUOUS_TIME;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set_prior, fmi2Boolean *enter_event_mode,
                                       fmi2Boolean *terminate) {
    Instance *m = c;
    (void)no_set_prior;
    if (m->mode != CONTINUOUS_TIME) return refuse(m, "fmi2CompletedIntegratorStep", "only allowed in continuous-time mode");
    *enter_event_mode = fmi2False;
    *terminate = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    Instance *m = c;
    if (m->mode != CONTINUOUS_TIME && m->mode != EVENT) return refuse(m, "fmi2SetTime", "only allowed in event and continuous-time mode");
    if (m->time_event_defined && time > m->next_event_time + 1e-9 * (1 + fabs(time)))
        return refuse(m, "fmi2SetTime", "time passed the next time event");
    m->time = time;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    Instance *m = c;
    if (m->mode != CONTINUOUS_TIME) return refuse(m, "fmi2SetContinuousStates", "only allowed in continuous-time mode");
    if ((int)nx != MODEL.n_states) return refuse(m, "fmi2SetContinuousStates", "wrong number of states");
    for (int k = 0; k < MODEL.n_states; k++) m->r[MODEL.state[k]] = x[k];
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    Instance *m = c;
    if ((int)nx != MODEL.n_states) return refuse(m, "fmi2GetContinuousStates", "wrong number of states");
    for (int k = 0; k < MODEL.n_states; k++) x[k] = m->r[MODEL.state[k]];
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    Instance *m = c;
    if ((int)nx != MODEL.n_states) return refuse(m, "fmi2GetDerivatives", "wrong number of states");
    MODEL.evaluate(m);
    for (int k = 0; k < MODEL.n_states; k++) dx[k] = m->r[MODEL.derivative[k]];
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    Instance *m = c;
    if ((int)nz != MODEL.n_indicators) return refuse(m, "fmi2GetEventIndicators", "wrong number of event indicators");
    if (MODEL.indicators) MODEL.indicators(m, z);
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)c;
    for (size_t k = 0; k < nx; k++) x_nominal[k] = 1.0;
    return fmi2OK;
}
