/* SI inputs echoed to outputs (direct feedthrough): what a connection delivered.
 * Real value references: inputs 0 length [m], 1 temperature [K], 2 speed [rad/s],
 * 3 duration [s]; outputs 4..7 the same values (length_seen, ...). */
#include "../model.h"

enum { LENGTH, TEMPERATURE, SPEED, DURATION, N_INPUTS, N_REAL = 2 * N_INPUTS };

static void start(Instance *m) { (void)m; }

static void outputs(Instance *m) {
    for (int k = 0; k < N_INPUTS; k++) m->r[N_INPUTS + k] = m->r[k];
}

static fmi2Status step(Instance *m, double h) {
    (void)m;
    (void)h;
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
};
