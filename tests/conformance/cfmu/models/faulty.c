/* A clock that fails on purpose: y = t; a step that ends after t_warn returns fmi2Warning,
 * one that ends after t_fail returns fmi2Error, each with a message.
 * Real value references: 0 y (output), 1 t_warn, 2 t_fail (parameters). */
#include "../model.h"

enum { Y, T_WARN, T_FAIL, N_REAL };

static void start(Instance *m) {
    m->r[Y] = 0.0;
    m->r[T_WARN] = 1e300;
    m->r[T_FAIL] = 1e300;
}

static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) m->r[Y] = m->time;
}

static fmi2Status step(Instance *m, double h) {
    double end = m->time + h;
    if (end > m->r[T_FAIL]) {
        cfmu_log(m, fmi2Error, "logStatusError", "t_fail passed: the clock fails");
        return fmi2Error;
    }
    m->r[Y] = end;
    if (end > m->r[T_WARN]) {
        cfmu_log(m, fmi2Warning, "logStatusWarning", "t_warn passed: the clock warns");
        return fmi2Warning;
    }
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
};
