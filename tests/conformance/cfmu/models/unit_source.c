/* Outputs in units other than SI, each a known function of time:
 * length = 250 t + 12.5 [mm], temperature = 20 + 10 t [degC], speed = 3000 t [rpm],
 * plain = t (no unit).
 * Real value references: 0 length, 1 temperature, 2 speed, 3 plain. */
#include "../model.h"

enum { LENGTH, TEMPERATURE, SPEED, PLAIN, N_REAL };

static void start(Instance *m) { (void)m; }

static void outputs(Instance *m) {
    double t = m->time;
    m->r[LENGTH] = 250.0 * t + 12.5;
    m->r[TEMPERATURE] = 20.0 + 10.0 * t;
    m->r[SPEED] = 3000.0 * t;
    m->r[PLAIN] = t;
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
