/* The Co-Simulation twin of ../../cfmu_me/models/decay_me.c, with the same variables:
 * dx/dt = -k (x - u), y = x, integrated exactly over a step with u held:
 * x(t + h) = u + (x(t) - u) exp(-k h); low becomes 1 after the first step that ends below x_low.
 * Real value references: 0 u (input), 1 x (state), 2 der(x), 3 y (output), 4 k, 5 x0, 6 x_low
 * (parameters); Integer: 0 low (output). */
#include <math.h>

#include "../model.h"

enum { U, X, DER_X, Y, K, X0, X_LOW, N_REAL };
enum { LOW, N_INTEGER };

static void start(Instance *m) {
    m->r[K] = 1.0;
    m->r[X0] = 1.0;
    m->r[X_LOW] = -1.0;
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
    if (m->r[X] < m->r[X_LOW]) m->i[LOW] = 1;
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .n_integer = N_INTEGER,
    .start = start,
    .step = step,
    .outputs = outputs,
    .exit_initialization = exit_initialization,
};
