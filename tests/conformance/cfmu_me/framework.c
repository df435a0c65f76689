/* The FMI 2.0 Model Exchange front end over a Model (model.h): the FMI 2.0 ME API mapped
 * onto the shared instance of common.c. */
#include "common.c"

void cfmu_log(Instance *m, fmi2Status status, const char *category, const char *message) {
    const fmi2CallbackFunctions *callbacks = m ? m->host : NULL;
    if (callbacks && callbacks->logger)
        callbacks->logger(callbacks->componentEnvironment, m->name, status, category, "%s", message);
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
    return type == fmi2ModelExchange ? new_instance(name, callbacks, NULL) : NULL;
}

void fmi2FreeInstance(fmi2Component c) { free_instance(c); }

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
    return enter_initialization(m, "fmi2EnterInitializationMode", m->time);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return exit_initialization(c, "fmi2ExitInitializationMode"); }

fmi2Status fmi2Terminate(fmi2Component c) {
    ((Instance *)c)->mode = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    reset(c);
    return fmi2OK;
}

/* -- values ------------------------------------------------------------------- */
#define DEFINE_GET(TYPE, FIELD, COUNT)                                                              \
    fmi2Status fmi2Get##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2##TYPE v[]) { \
        Instance *m = c;                                                                           \
        if (bad_refs(m, "fmi2Get" #TYPE, vr, n, MODEL.COUNT)) return fmi2Error;                    \
        MODEL.evaluate(m);                                                                         \
        for (size_t k = 0; k < n; k++) v[k] = m->FIELD[vr[k]];                                     \
        return fmi2OK;                                                                             \
    }

DEFINE_GET(Real, r, n_real)
DEFINE_GET(Integer, i, n_integer)
DEFINE_GET(Boolean, b, n_boolean)

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *m = c;
    if (bad_refs(m, "fmi2SetReal", vr, n, MODEL.n_real)) return fmi2Error;
    for (size_t k = 0; k < n; k++) m->r[vr[k]] = v[k];
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *m = c;
    if (bad_refs(m, "fmi2SetInteger", vr, n, MODEL.n_integer)) return fmi2Error;
    if (!discrete_settable(m)) return refuse(m, "fmi2SetInteger", "a discrete input is set in event mode only");
    for (size_t k = 0; k < n; k++) m->i[vr[k]] = v[k];
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Instance *m = c;
    if (bad_refs(m, "fmi2SetBoolean", vr, n, MODEL.n_boolean)) return fmi2Error;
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

/* -- FMU state ---------------------------------------------------------------------- */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    if (*state) free_snapshot(*state);
    *state = snapshot(c);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    if (!state) return refuse(c, "fmi2SetFMUstate", "no state given");
    restore(c, state);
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
fmi2Status fmi2EnterEventMode(fmi2Component c) { return enter_event_mode(c, "fmi2EnterEventMode"); }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    Instance *m = c;
    Update update;
    fmi2Status status = update_discrete_states(m, "fmi2NewDiscreteStates", &update);
    if (status != fmi2OK) return status;
    info->newDiscreteStatesNeeded = update.again ? fmi2True : fmi2False;
    info->terminateSimulation = update.terminate ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = update.states_changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = m->time_event_defined ? fmi2True : fmi2False;
    info->nextEventTime = m->next_event_time;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return enter_continuous_time_mode(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set_prior, fmi2Boolean *enter_event_mode,
                                       fmi2Boolean *terminate) {
    (void)no_set_prior;
    int enter = 0;
    fmi2Status status = completed_integrator_step(c, "fmi2CompletedIntegratorStep", &enter);
    *enter_event_mode = enter ? fmi2True : fmi2False;
    *terminate = fmi2False;
    return status;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) { return set_time(c, "fmi2SetTime", time); }

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    return set_states(c, "fmi2SetContinuousStates", x, nx);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    return get_states(c, "fmi2GetContinuousStates", x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
    return get_derivatives(c, "fmi2GetDerivatives", dx, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t nz) {
    return get_indicators(c, "fmi2GetEventIndicators", z, nz);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)c;
    return get_nominals(x_nominal, nx);
}
