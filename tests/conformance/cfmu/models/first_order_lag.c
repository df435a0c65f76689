/* First-order lag  T dx/dt = u - x,  y = x, integrated exactly over a step with u held:
 * x(t + h) = u + (x(t) - u) exp(-h / T).
 * Real value references: 0 u (input), 1 y (output), 2 T (parameter), 3 x0 (parameter). */
#include <math.h>

#include "../model.h"

enum { U, Y, T, X0, N_REAL };

static void start(Instance *m) {
    m->r[U] = 1.0;
    m->r[T] = 1.0;
    m->r[X0] = 0.0;
}

/* Until stepping starts, the output is the initial state x0. */
static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) m->r[Y] = m->r[X0];
}

static fmi2Status exit_initialization(Instance *m) {
    if (!(m->r[T] > 0)) {
        cfmu_log(m, fmi2Error, "logStatusError", "T must be > 0");
        return fmi2Error;
    }
    m->r[Y] = m->r[X0];
    return fmi2OK;
}

static fmi2Status step(Instance *m, double h) {
    m->r[Y] = m->r[U] + (m->r[Y] - m->r[U]) * exp(-h / m->r[T]);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
    .exit_initialization = exit_initialization,
};
