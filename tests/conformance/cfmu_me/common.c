/* The instance, its modes and its equations, shared by the FMI 2.0 (framework.c) and
 * FMI 3.0 (framework3.c) Model Exchange front ends, which include this file and map
 * their API onto it.  Each front end defines cfmu_log.
 *
 * The standard's modes: continuous states are set only in continuous-time mode, discrete
 * (Integer, Boolean) inputs only in initialization and event mode, time moves only up to
 * the next time event; a call out of its mode is an error with a message.  The FMU state
 * is a copy of the value arrays and the event bookkeeping. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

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

static Instance *new_instance(const char *name, const void *host, void *logger) {
    Instance *m = calloc(1, sizeof(Instance));
    m->r = calloc(MODEL.n_real + 1, sizeof(double));
    m->i = calloc(MODEL.n_integer + 1, sizeof(int));
    m->b = calloc(MODEL.n_boolean + 1, sizeof(int));
    char *copy = malloc(strlen(name) + 1);
    strcpy(copy, name);
    m->name = copy;
    m->host = host;
    m->logger = logger;
    m->mode = INSTANTIATED;
    start_values(m);
    return m;
}

static void free_instance(Instance *m) {
    if (!m) return;
    free(m->b); free(m->i); free(m->r); free((char *)m->name);
    free(m);
}

/* -- life cycle ------------------------------------------------------------------ */
static fmi2Status enter_initialization(Instance *m, const char *call, double start) {
    if (m->mode != INSTANTIATED) return refuse(m, call, "only allowed once, after instantiation");
    m->time = start;
    m->mode = INITIALIZATION;
    return fmi2OK;
}

static fmi2Status exit_initialization(Instance *m, const char *call) {
    if (m->mode != INITIALIZATION) return refuse(m, call, "not in initialization mode");
    fmi2Status status = MODEL.exit_initialization ? MODEL.exit_initialization(m) : fmi2OK;
    if (status <= fmi2Warning) m->mode = EVENT;
    return status;
}

static void reset(Instance *m) {
    m->mode = INSTANTIATED;
    start_values(m);
}

/* -- values ------------------------------------------------------------------------ */
static int bad_refs(Instance *m, const char *call, const unsigned int vr[], size_t n, int count) {
    for (size_t k = 0; k < n; k++) {
        if ((int)vr[k] >= count) {
            char why[96];
            snprintf(why, sizeof why, "value reference %u does not exist", vr[k]);
            refuse(m, call, why);
            return 1;
        }
    }
    return 0;
}

static int discrete_settable(const Instance *m) {
    return m->mode == INSTANTIATED || m->mode == INITIALIZATION || m->mode == EVENT;
}

/* -- FMU state: a copy of the instance ------------------------------------------------ */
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

static void restore(Instance *m, const Instance *s) {
    memcpy(m->r, s->r, sizeof(double) * (MODEL.n_real + 1));
    memcpy(m->i, s->i, sizeof(int) * (MODEL.n_integer + 1));
    memcpy(m->b, s->b, sizeof(int) * (MODEL.n_boolean + 1));
    m->time = s->time;
    m->mode = s->mode;
    m->time_event_defined = s->time_event_defined;
    m->next_event_time = s->next_event_time;
    m->passes = s->passes;
}

static void free_snapshot(Instance *s) {
    if (!s) return;
    free(s->b); free(s->i); free(s->r);
    free(s);
}

/* -- model exchange ------------------------------------------------------------------- */
static fmi2Status enter_event_mode(Instance *m, const char *call) {
    if (m->mode != CONTINUOUS_TIME && m->mode != EVENT) return refuse(m, call, "not in continuous-time mode");
    m->mode = EVENT;
    m->passes = 0;
    return fmi2OK;
}

static fmi2Status update_discrete_states(Instance *m, const char *call, Update *update) {
    if (m->mode != EVENT) return refuse(m, call, "only allowed in event mode");
    update->again = update->terminate = update->states_changed = 0;
    m->passes++;
    MODEL.event(m, update);
    return fmi2OK;
}

static fmi2Status enter_continuous_time_mode(Instance *m, const char *call) {
    if (m->mode != EVENT) return refuse(m, call, "only allowed in event mode");
    m->mode = CONTINUOUS_TIME;
    return fmi2OK;
}

static fmi2Status completed_integrator_step(Instance *m, const char *call, int *enter_event_mode) {
    if (m->mode != CONTINUOUS_TIME) return refuse(m, call, "only allowed in continuous-time mode");
    *enter_event_mode = MODEL.step_event ? MODEL.step_event(m) : 0;
    return fmi2OK;
}

static fmi2Status set_time(Instance *m, const char *call, double time) {
    if (m->mode != CONTINUOUS_TIME && m->mode != EVENT) return refuse(m, call, "only allowed in event and continuous-time mode");
    if (m->time_event_defined && time > m->next_event_time + 1e-9 * (1 + fabs(time)))
        return refuse(m, call, "time passed the next time event");
    m->time = time;
    return fmi2OK;
}

static fmi2Status set_states(Instance *m, const char *call, const double x[], size_t nx) {
    if (m->mode != CONTINUOUS_TIME) return refuse(m, call, "only allowed in continuous-time mode");
    if ((int)nx != MODEL.n_states) return refuse(m, call, "wrong number of states");
    for (int k = 0; k < MODEL.n_states; k++) m->r[MODEL.state[k]] = x[k];
    return fmi2OK;
}

static fmi2Status get_states(Instance *m, const char *call, double x[], size_t nx) {
    if ((int)nx != MODEL.n_states) return refuse(m, call, "wrong number of states");
    for (int k = 0; k < MODEL.n_states; k++) x[k] = m->r[MODEL.state[k]];
    return fmi2OK;
}

static fmi2Status get_derivatives(Instance *m, const char *call, double dx[], size_t nx) {
    if ((int)nx != MODEL.n_states) return refuse(m, call, "wrong number of states");
    MODEL.evaluate(m);
    for (int k = 0; k < MODEL.n_states; k++) dx[k] = m->r[MODEL.derivative[k]];
    return fmi2OK;
}

static fmi2Status get_indicators(Instance *m, const char *call, double z[], size_t nz) {
    if ((int)nz != MODEL.n_indicators) return refuse(m, call, "wrong number of event indicators");
    if (MODEL.indicators) MODEL.indicators(m, z);
    return fmi2OK;
}

static fmi2Status get_nominals(double x_nominal[], size_t nx) {
    for (size_t k = 0; k < nx; k++) x_nominal[k] = 1.0;
    return fmi2OK;
}
