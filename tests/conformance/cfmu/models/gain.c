/* A static gain with direct feedthrough: y = k u + b (no state).
 * Real value references: 0 u (input), 1 y (output), 2 k, 3 b (parameters). */
#include "../model.h"

enum { U, Y, K, B, N_REAL };

static void start(Instance *m) {
    m->r[U] = 0.0;
    m->r[K] = 1.0;
    m->r[B] = 0.0;
}

static void outputs(Instance *m) { m->r[Y] = m->r[K] * m->r[U] + m->r[B]; }

static fmi2Status step(Instance *m, double h) {
    (void)h;
    outputs(m);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
};
