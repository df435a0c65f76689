/* A bouncing ball:  dh/dt = v,  dv/dt = -g;  at impact (event indicator h crosses 0
 * downwards) v becomes -e v, and the ball rests once it would leave slower than v_min.
 * With h(0) = h0, v(0) = 0 the impacts are analytic: the first at sqrt(2 h0 / g) with
 * speed v1 = sqrt(2 g h0), the n-th after it 2 v1 / g (e + ... + e^(n-1)) later.
 * Real value references: 0 h, 1 v (states, outputs), 2 der(h), 3 der(v), 4 g, 5 e, 6 h0,
 * 7 v_min (parameters), 8 t_impact (output: the time of the last impact);
 * Integer: 0 impacts (output). */
#include <math.h>

#include "../model.h"

enum { H, V, DER_H, DER_V, G, E, H0, V_MIN, T_IMPACT, N_REAL };
enum { IMPACTS, RESTING, N_INTEGER };
static const int STATES[] = {H, V}, DERIVATIVES[] = {DER_H, DER_V};

static void start(Instance *m) {
    m->r[G] = 9.81;
    m->r[E] = 0.7;
    m->r[H0] = 1.0;
    m->r[V_MIN] = 0.1;
    m->r[T_IMPACT] = -1.0;
}

static fmi2Status exit_initialization(Instance *m) {
    m->r[H] = m->r[H0];
    m->r[V] = 0.0;
    return fmi2OK;
}

static void evaluate(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) {
        m->r[H] = m->r[H0];
        m->r[V] = 0.0;
    }
    m->r[DER_H] = m->r[V];
    m->r[DER_V] = m->i[RESTING] ? 0.0 : -m->r[G];
}

static void indicators(Instance *m, double z[]) {
    z[0] = m->i[RESTING] ? 1.0 : m->r[H];
}

static void event(Instance *m, Update *update) {
    if (!m->i[RESTING] && m->r[H] <= 0 && m->r[V] < 0) {
        m->r[H] = 0.0;
        m->r[V] = -m->r[E] * m->r[V];
        m->r[T_IMPACT] = m->time;
        m->i[IMPACTS]++;
        if (m->r[V] < m->r[V_MIN]) {
            m->r[V] = 0.0;
            m->i[RESTING] = 1;
        }
        update->states_changed = 1;
    }
}

const Model MODEL = {
    .n_real = N_REAL, .n_integer = N_INTEGER, .n_states = 2, .n_indicators = 1,
    .state = STATES, .derivative = DERIVATIVES, .start = start,
    .exit_initialization = exit_initialization, .evaluate = evaluate, .indicators = indicators,
    .event = event,
};
