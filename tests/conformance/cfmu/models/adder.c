/* A weighted sum with direct feedthrough: y = k1 u1 + k2 u2 (no state).
 * Real value references: 0 u1, 1 u2 (inputs), 2 y (output), 3 k1, 4 k2 (parameters). */
#include "../model.h"

enum { U1, U2, Y, K1, K2, N_REAL };

static void start(Instance *m) {
    m->r[U1] = 0.0;
    m->r[U2] = 0.0;
    m->r[K1] = 1.0;
    m->r[K2] = 1.0;
}

static void outputs(Instance *m) { m->r[Y] = m->r[K1] * m->r[U1] + m->r[K2] * m->r[U2]; }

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
