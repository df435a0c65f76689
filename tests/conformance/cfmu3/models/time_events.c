/* A source of time events: a piecewise-constant output that changes at known times.
 *
 *   y(t) = LEVEL[k(t)],  n(t) = k(t),  k(t) = number of event times T[j] <= t
 *
 * with T = {0.3, 0.7, 1.5, 2.0} s and LEVEL = {0, 1.5, -2, 4.25, 0.5}.
 * With eventModeUsed the change happens in Event Mode: a doStep that reaches an
 * event time returns eventHandlingNeeded (and returns early at it, if allowed,
 * when it lies inside the step) with y and n unchanged; fmi3UpdateDiscreteStates
 * then applies every event due and publishes the next event time.  Without
 * Event Mode doStep applies the events itself (returning early at one inside
 * the step if allowed), so y and n at a communication point are always the
 * values just after its events.
 * Value references: 0 time, 1 y (Float64), 2 n (Int32). */
#include "model.h"

enum { VR_TIME, VR_Y, VR_N, N_VARS };
enum { N_EVENTS = 4 };
static const double T[N_EVENTS] = {0.3, 0.7, 1.5, 2.0};
static const double LEVEL[N_EVENTS + 1] = {0.0, 1.5, -2.0, 4.25, 0.5};
/* An event at t_e is due at time t when t_e <= t + EPS. */
static const double EPS = 1e-9;

static const Variable VARS[N_VARS] = {TIME_VARIABLE, SCALAR(T_FLOAT64, 0), SCALAR(T_INT32, 0)};

static void start(Instance *m) {
    F64(m)[0] = LEVEL[0];
    I32(m)[0] = 0;
}

/* Apply every event due at time t. */
static void apply_events(Instance *m, double t) {
    while (I32(m)[0] < N_EVENTS && T[I32(m)[0]] <= t + EPS) {
        I32(m)[0] += 1;
        F64(m)[0] = LEVEL[I32(m)[0]];
    }
}

static fmi3Status exit_initialization(Instance *m) {
    if (!m->event_mode_used) apply_events(m, m->time);
    return fmi3OK;
}

static fmi3Status step(Instance *m, double h, StepResult *r) {
    int k = I32(m)[0];
    double end = m->time + h;
    if (k >= N_EVENTS) return fmi3OK;
    double event = T[k];
    if (m->early_return_allowed && event > m->time + EPS && event < end - EPS) {
        r->early_return = true;
        r->end_time = end = event;
    }
    if (event <= end + EPS) {
        if (m->event_mode_used)
            r->event_handling_needed = true;
        else
            apply_events(m, end);
    }
    return fmi3OK;
}

static fmi3Status update_discrete_states(Instance *m, EventResult *e) {
    apply_events(m, m->time);
    int k = I32(m)[0];
    e->next_event_time_defined = k < N_EVENTS;
    if (k < N_EVENTS) e->next_event_time = T[k];
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT64] = 1, [T_INT32] = 1},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .exit_initialization = exit_initialization,
    .step = step,
    .update_discrete_states = update_discrete_states,
};
