/* A counter that ends the run: y = rate * t and n = number of steps taken, until
 * t_end.  A step that would pass t_end stops there: the FMU sets fmi2Terminated,
 * its last successful time is t_end and it returns fmi2Discard.
 * Real value references: 0 y (output), 1 rate, 2 t_end (parameters).
 * Integer value references: 0 n (output). */
#include "../model.h"

enum { Y, RATE, T_END, N_REAL };
enum { N, N_INTEGER };

static void start(Instance *m) {
    m->r[Y] = 0.0;
    m->r[RATE] = 1.0;
    m->r[T_END] = 1.0;
    m->i[N] = 0;
}

static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) m->r[Y] = m->r[RATE] * m->time;
}

static fmi2Status step(Instance *m, double h) {
    double t_end = m->r[T_END];
    m->i[N] += 1;
    if (m->time + h > t_end * (1 + 1e-12)) {
        m->r[Y] = m->r[RATE] * t_end;
        m->last_successful_time = t_end;
        m->terminated = 1;
        cfmu_log(m, fmi2Discard, "logStatusDiscard", "t_end reached: the counter ends the run");
        return fmi2Discard;
    }
    m->r[Y] = m->r[RATE] * (m->time + h);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .n_integer = N_INTEGER,
    .start = start,
    .step = step,
    .outputs = outputs,
};
