/* A stair of time events:  counter steps by increment (a discrete input) at t = period,
 * 2 period, ...;
 * doubled = 2 counter is updated in a second pass of event iteration (it needs
 * newDiscreteStatesNeeded), and the model ends the run when counter reaches last.
 * No continuous states.  Real value references: 0 period (parameter);
 * Integer: 0 counter, 1 doubled (outputs), 2 last (parameter), 3 increment (input). */
#include <math.h>

#include "../model.h"

enum { PERIOD, N_REAL };
enum { COUNTER, DOUBLED, LAST, INCREMENT, N_INTEGER };

static void start(Instance *m) {
    m->r[PERIOD] = 1.0;
    m->i[LAST] = 1000;
    m->i[INCREMENT] = 1;
}

static fmi2Status exit_initialization(Instance *m) {
    if (!(m->r[PERIOD] > 0)) {
        cfmu_log(m, fmi2Error, "logStatusError", "period must be > 0");
        return fmi2Error;
    }
    m->time_event_defined = 1;
    m->next_event_time = m->time + m->r[PERIOD];
    return fmi2OK;
}

static void evaluate(Instance *m) {
    (void)m;
}

static void event(Instance *m, Update *update) {
    int due = m->time_event_defined && fabs(m->time - m->next_event_time) <= 1e-9 * (1 + fabs(m->time));
    if (m->passes == 1 && due) {
        m->i[COUNTER] += m->i[INCREMENT];
        m->next_event_time += m->r[PERIOD];
        update->again = 1;
    } else {
        m->i[DOUBLED] = 2 * m->i[COUNTER];
    }
    update->terminate = !update->again && m->i[COUNTER] >= m->i[LAST];
}

const Model MODEL = {
    .n_real = N_REAL, .n_integer = N_INTEGER, .start = start,
    .exit_initialization = exit_initialization, .evaluate = evaluate, .event = event,
};
