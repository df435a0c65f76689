/* A unit with real work per step: y follows u through `iterations` passes of a first-order
 * recurrence a step, x <- x + (u - x) / iterations (about 20 us a step with the default
 * 8000 passes); y = x.  For the stepping of many instances on several threads.
 * Real value references: 0 u (input), 1 y (output), 2 iterations (parameter). */
#include "../model.h"

enum { U, Y, ITERATIONS, N_REAL };

static void start(Instance *m) {
    m->r[U] = 0.0;
    m->r[Y] = 0.0;
    m->r[ITERATIONS] = 8000.0;
}

static fmi2Status step(Instance *m, double h) {
    (void)h;
    long n = (long)m->r[ITERATIONS];
    double x = m->r[Y], u = m->r[U], rate = 1.0 / (n > 0 ? n : 1);
    for (long k = 0; k < n; k++)
        x += (u - x) * rate;
    m->r[Y] = x;
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
};
