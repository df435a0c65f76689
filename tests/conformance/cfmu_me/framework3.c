/* The FMI 3.0 Model Exchange front end over a Model (model.h): the FMI 3.0 ME API mapped
 * onto the shared instance of common.c.  Integer variables are Int32, Boolean ones Boolean;
 * as FMI 3.0 value references are unique across types, Float64 k is r[k], Int32
 * n_real + k is i[k] and Boolean n_real + n_integer + k is b[k]. */
#include "common.c"
#include "fmi3Functions.h"

void cfmu_log(Instance *m, fmi2Status status, const char *category, const char *message) {
    fmi3LogMessageCallback logger = m ? (fmi3LogMessageCallback)m->logger : NULL;
    if (logger) logger((fmi3InstanceEnvironment)m->host, (fmi3Status)status, category, message);
}

/* -- information and life cycle ------------------------------------------------ */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cats[]) {
    (void)c; (void)on; (void)n; (void)cats;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token, fmi3String resources,
                                          fmi3Boolean visible, fmi3Boolean logging,
                                          fmi3InstanceEnvironment environment, fmi3LogMessageCallback logger) {
    (void)token; (void)resources; (void)visible; (void)logging;
    return new_instance(name, environment, (void *)logger);
}

void fmi3FreeInstance(fmi3Instance c) { free_instance(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolerance_defined, fmi3Float64 tolerance,
                                       fmi3Float64 start, fmi3Boolean stop_defined, fmi3Float64 stop) {
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    return (fmi3Status)enter_initialization(c, "fmi3EnterInitializationMode", start);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    return (fmi3Status)exit_initialization(c, "fmi3ExitInitializationMode");
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    ((Instance *)c)->mode = TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c) {
    reset(c);
    return fmi3OK;
}

/* -- values ------------------------------------------------------------------- */
/* The indices into a value array of the value references vr[0..n), or 0 after refusing one. */
static int indices(Instance *m, const char *call, const fmi3ValueReference vr[], size_t n, size_t n_values,
                   int first, int count, unsigned int index[]) {
    if (n_values != n) {
        refuse(m, call, "arrays are not supported");
        return 0;
    }
    for (size_t k = 0; k < n; k++) {
        if (vr[k] < (unsigned int)first) {
            refuse(m, call, "value reference of another type");
            return 0;
        }
        index[k] = vr[k] - (unsigned int)first;
    }
    return !bad_refs(m, call, index, n, count);
}

#define FIRST_INT32 (MODEL.n_real)
#define FIRST_BOOLEAN (MODEL.n_real + MODEL.n_integer)
#define DEFINE_GET(TYPE, C_TYPE, FIELD, FIRST, COUNT)                                               \
    fmi3Status fmi3Get##TYPE(fmi3Instance c, const fmi3ValueReference vr[], size_t n, C_TYPE v[],  \
                             size_t n_values) {                                                    \
        Instance *m = c;                                                                           \
        unsigned int index[64];                                                                    \
        if (n > 64 || !indices(m, "fmi3Get" #TYPE, vr, n, n_values, FIRST, MODEL.COUNT, index))    \
            return fmi3Error;                                                                      \
        MODEL.evaluate(m);                                                                         \
        for (size_t k = 0; k < n; k++) v[k] = m->FIELD[index[k]];                                  \
        return fmi3OK;                                                                             \
    }

DEFINE_GET(Float64, fmi3Float64, r, 0, n_real)
DEFINE_GET(Int32, fmi3Int32, i, FIRST_INT32, n_integer)
DEFINE_GET(Boolean, fmi3Boolean, b, FIRST_BOOLEAN, n_boolean)

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Float64 v[],
                          size_t n_values) {
    Instance *m = c;
    unsigned int index[64];
    if (n > 64 || !indices(m, "fmi3SetFloat64", vr, n, n_values, 0, MODEL.n_real, index)) return fmi3Error;
    for (size_t k = 0; k < n; k++) m->r[index[k]] = v[k];
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t n, const fmi3Int32 v[],
                        size_t n_values) {
    Instance *m = c;
    unsigned int index[64];
    if (n > 64 || !indices(m, "fmi3SetInt32", vr, n, n_values, FIRST_INT32, MODEL.n_integer, index))
        return fmi3Error;
    if (!discrete_settable(m)) return (fmi3Status)refuse(m, "fmi3SetInt32", "a discrete input is set in event mode only");
    for (size_t k = 0; k < n; k++) m->i[index[k]] = v[k];
    return fmi3OK;
}

/* -- FMU state ---------------------------------------------------------------------- */
fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *state) {
    if (*state) free_snapshot(*state);
    *state = snapshot(c);
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState state) {
    if (!state) return (fmi3Status)refuse(c, "fmi3SetFMUState", "no state given");
    restore(c, state);
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *state) {
    (void)c;
    if (state && *state) {
        free_snapshot(*state);
        *state = NULL;
    }
    return fmi3OK;
}

/* -- model exchange -------------------------------------------------------------- */
fmi3Status fmi3EnterEventMode(fmi3Instance c) { return (fmi3Status)enter_event_mode(c, "fmi3EnterEventMode"); }

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *again, fmi3Boolean *terminate,
                                    fmi3Boolean *nominals_changed, fmi3Boolean *states_changed,
                                    fmi3Boolean *time_event_defined, fmi3Float64 *next_event_time) {
    Instance *m = c;
    Update update;
    fmi2Status status = update_discrete_states(m, "fmi3UpdateDiscreteStates", &update);
    if (status != fmi2OK) return (fmi3Status)status;
    *again = update.again != 0;
    *terminate = update.terminate != 0;
    *nominals_changed = fmi3False;
    *states_changed = update.states_changed != 0;
    *time_event_defined = m->time_event_defined != 0;
    *next_event_time = m->next_event_time;
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) {
    return (fmi3Status)enter_continuous_time_mode(c, "fmi3EnterContinuousTimeMode");
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean no_set_prior, fmi3Boolean *enter_event_mode,
                                       fmi3Boolean *terminate) {
    (void)no_set_prior;
    int enter = 0;
    fmi2Status status = completed_integrator_step(c, "fmi3CompletedIntegratorStep", &enter);
    *enter_event_mode = enter != 0;
    *terminate = fmi3False;
    return (fmi3Status)status;
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) { return (fmi3Status)set_time(c, "fmi3SetTime", time); }

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t nx) {
    return (fmi3Status)set_states(c, "fmi3SetContinuousStates", x, nx);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t nx) {
    return (fmi3Status)get_states(c, "fmi3GetContinuousStates", x, nx);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t nx) {
    return (fmi3Status)get_derivatives(c, "fmi3GetContinuousStateDerivatives", dx, nx);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t nz) {
    return (fmi3Status)get_indicators(c, "fmi3GetEventIndicators", z, nz);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 x_nominal[], size_t nx) {
    (void)c;
    return (fmi3Status)get_nominals(x_nominal, nx);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n) {
    (void)c;
    *n = (size_t)MODEL.n_indicators;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n) {
    (void)c;
    *n = (size_t)MODEL.n_states;
    return fmi3OK;
}
