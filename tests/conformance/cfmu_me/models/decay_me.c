/* Dahlquist's test equation with an input:  dx/dt = -k (x - u),  y = x.
 * With u = 0: x(t) = x0 exp(-k t).  A step event: after the first completed integrator step
 * that ends with x below x_low the model asks for Event Mode, where low becomes 1.
 * Real value references: 0 u (input), 1 x (state), 2 der(x), 3 y (output), 4 k, 5 x0, 6 x_low
 * (parameters); Integer: 0 low (output). */
#include "../model.h"

enum { U, X, DER_X, Y, K, X0, X_LOW, N_REAL };
enum { LOW, N_INTEGER };
static const int STATES[] = {X}, DERIVATIVES[] = {DER_X};

static void start(Instance *m) {
    m->r[K] = 1.0;
    m->r[X0] = 1.0;
    m->r[X_LOW] = -1.0;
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
    (void)update;
    if (m->r[X] < m->r[X_LOW]) m->i[LOW] = 1;
}

static int step_event(Instance *m) {
    return !m->i[LOW] && m->r[X] < m->r[X_LOW];
}

const Model MODEL = {
    .n_real = N_REAL, .n_integer = N_INTEGER, .n_states = 1, .state = STATES, .derivative = DERIVATIVES,
    .start = start, .exit_initialization = exit_initialization, .evaluate = evaluate, .event = event,
    .step_event = step_event,
};
