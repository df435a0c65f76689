/* The Co-Simulation twin of ../../cfmu_me/models/decay_me.c, with the same variables:
 * dx/dt = -k (x - u), y = x, integrated exactly over a step with u held:
 * x(t + h) = u + (x(t) - u) exp(-k h).
 * Real value references: 0 u (input), 1 x (state), 2 der(x), 3 y (output), 4 k, 5 x0 (parameters). */
#include <math.h>

#include "../model.h"

enum { U, X, DER_X, Y, K, X0, N_REAL };

static void start(Instance *m) {
    m->r[K] = 1.0;
    m->r[X0] = 1.0;
}

static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) m->r[X] = m->r[X0];
    m->r[Y] = m->r[X];
    m->r[DER_X] = -m->r[K] * (m->r[X] - m->r[U]);
}

static fmi2Status exit_initialization(Instance *m) {
    m->r[X] = m->r[X0];
    return fmi2OK;
}

static fmi2Status step(Instance *m, double h) {
    m->r[X] = m->r[U] + (m->r[X] - m->r[U]) * exp(-m->r[K] * h);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
    .exit_initialization = exit_initialization,
};
