/* Dahlquist's test equation with an input:  dx/dt = -k (x - u),  y = x.
 * With u = 0: x(t) = x0 exp(-k t).
 * Real value references: 0 u (input), 1 x (state), 2 der(x), 3 y (output), 4 k, 5 x0 (parameters). */
#include "../model.h"

enum { U, X, DER_X, Y, K, X0, N_REAL };
static const int STATES[] = {X}, DERIVATIVES[] = {DER_X};

static void start(Instance *m) {
    m->r[K] = 1.0;
    m->r[X0] = 1.0;
}

static fmi2Status exit_initialization(Instance *m) {
    m->r[X] = m->r[X0];
    return fmi2OK;
}

static void evaluate(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) m->r[X] = m->r[X0];
    m->r[DER_X] = -m->r[K] * (m->r[X] - m->r[U]);
    m->r[Y] = m->r[X];
}

static void event(Instance *m, Update *update) {
    (void)m; (void)update;
}

const Model MODEL = {
    .n_real = N_REAL, .n_states = 1, .state = STATES, .derivative = DERIVATIVES,
    .start = start, .exit_initialization = exit_initialization, .evaluate = evaluate, .event = event,
};
