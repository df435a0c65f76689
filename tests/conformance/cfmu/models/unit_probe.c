/* Outputs in units other than SI, each a known function of time, and SI inputs
 * echoed to outputs (direct feedthrough): connect one instance's outputs to
 * another's inputs and the echoes show what the connections delivered.
 * Real value references:
 *   outputs 0 length = 250 t + 12.5 [mm], 1 temperature = 20 + 10 t [degC],
 *           2 speed = 3000 t [rpm], 3 plain = t (no unit);
 *   inputs  4 length_in [m], 5 temperature_in [K], 6 speed_in [rad/s], 7 duration_in [s];
 *   outputs 8..11 their echoes length_seen, temperature_seen, speed_seen, duration_seen. */
#include "../model.h"

enum { LENGTH, TEMPERATURE, SPEED, PLAIN, INPUTS, N_INPUTS = 4, SEEN = INPUTS + N_INPUTS,
       N_REAL = SEEN + N_INPUTS };

static void start(Instance *m) { (void)m; }

static void outputs(Instance *m) {
    double t = m->time;
    m->r[LENGTH] = 250.0 * t + 12.5;
    m->r[TEMPERATURE] = 20.0 + 10.0 * t;
    m->r[SPEED] = 3000.0 * t;
    m->r[PLAIN] = t;
    for (int k = 0; k < N_INPUTS; k++) m->r[SEEN + k] = m->r[INPUTS + k];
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
