/* Enumeration ports: a gear selector.
 * Integer value references (Enumeration variables are Integers in FMI 2.0):
 * 0 demand (Enumeration input Gear: 1 low, 2 mid, 3 high), 1 gear (Enumeration
 * output, follows demand directly), 2 cycle (Enumeration output, steps through
 * low, mid, high: (k mod 3) + 1 after k steps).  Real value reference 0: ratio
 * (output, the gear's ratio 3 / gear, directly from demand). */
#include "../model.h"

enum { DEMAND, GEAR, CYCLE, N_INTEGER };
enum { RATIO, N_REAL };

static void start(Instance *m) {
    m->i[DEMAND] = 1;
    m->i[CYCLE] = 1;
}

static void outputs(Instance *m) {
    m->i[GEAR] = m->i[DEMAND];
    m->r[RATIO] = 3.0 / m->i[DEMAND];
}

static fmi2Status exit_initialization(Instance *m) {
    if (m->i[DEMAND] < 1 || m->i[DEMAND] > 3) {
        cfmu_log(m, fmi2Error, "logStatusError", "demand must be 1 (low), 2 (mid) or 3 (high)");
        return fmi2Error;
    }
    return fmi2OK;
}

static fmi2Status step(Instance *m, double h) {
    (void)h;
    m->i[CYCLE] = m->i[CYCLE] % 3 + 1;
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
