/* A bouncing ball whose bounces are state events at analytic times.
 *
 *   h' = v, v' = -g;  at h = 0 falling: v := e |v|, or rest (h = v = 0 for good)
 *   when e |v| < v_min
 *
 * The flight is integrated exactly (h += v dt - g dt^2 / 2, v -= g dt) and the
 * impact time is the root of that parabola, so with g = 10, e = 0.5, h0 = 5,
 * v_min = 1 the ball lands at t = 1, 2, 2.5 and 2.75 s (speeds 10, 5, 2.5, 1.25)
 * and rests from 2.75 s.  An impact inside a step, with earlyReturnAllowed, ends
 * the step there (earlyReturn, lastSuccessfulTime = impact time, h = 0); in
 * Event Mode the step (early or not, also when the impact is the step's end)
 * returns eventHandlingNeeded with v the impact velocity (< 0), and
 * fmi3UpdateDiscreteStates makes the bounce; otherwise doStep bounces itself.
 * Without early return a bounce inside a step is handled inside it.
 * Value references: 0 time, 1 h, 2 v (outputs), 3 g, 4 e, 5 h0, 6 v_min (parameters). */
#include <math.h>

#include "model.h"

enum { VR_TIME, VR_H, VR_V, VR_G, VR_E, VR_H0, VR_V_MIN, N_VARS };
enum { H, V, G, E, H0, V_MIN, N_FLOAT64 };
enum { RESTING, N_BOOLEAN };  /* hidden */
static const double EPS = 1e-9;

static const Variable VARS[N_VARS] = {
    TIME_VARIABLE, SCALAR(T_FLOAT64, H), SCALAR(T_FLOAT64, V), SCALAR(T_FLOAT64, G),
    SCALAR(T_FLOAT64, E), SCALAR(T_FLOAT64, H0), SCALAR(T_FLOAT64, V_MIN)};

static void start(Instance *m) {
    double *r = F64(m);
    r[H] = 5.0; r[V] = 0.0; r[G] = 10.0; r[E] = 0.5; r[H0] = 5.0; r[V_MIN] = 1.0;
    BOOL(m)[RESTING] = false;
}

static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) {
        F64(m)[H] = F64(m)[H0];
        F64(m)[V] = 0.0;
    }
}

static fmi3Status exit_initialization(Instance *m) {
    if (!(F64(m)[G] > 0) || !(F64(m)[H0] >= 0)) {
        cfmu3_log(m, fmi3Error, "logStatusError", "g must be > 0 and h0 >= 0");
        return fmi3Error;
    }
    F64(m)[H] = F64(m)[H0];
    F64(m)[V] = 0.0;
    return fmi3OK;
}

/* The bounce at h = 0 with impact velocity v < 0. */
static void bounce(Instance *m) {
    double *r = F64(m), speed = -r[V];
    r[H] = 0.0;
    if (r[E] * speed < r[V_MIN]) {
        r[V] = 0.0;
        BOOL(m)[RESTING] = true;
    } else {
        r[V] = r[E] * speed;
    }
}

static void fly(double *r, double dt) {
    r[H] += r[V] * dt - 0.5 * r[G] * dt * dt;
    r[V] -= r[G] * dt;
}

static fmi3Status step(Instance *m, double h, StepResult *res) {
    double *r = F64(m), done = 0.0;
    if (r[H] <= 0.0 && r[V] < 0.0 && !BOOL(m)[RESTING]) bounce(m);  /* an impact left to Event Mode */
    while (!BOOL(m)[RESTING]) {
        double remaining = h - done;
        double impact = (r[V] + sqrt(r[V] * r[V] + 2.0 * r[G] * r[H])) / r[G];
        if (impact > remaining + EPS) {
            fly(r, remaining);
            return fmi3OK;
        }
        int at_end = impact >= remaining - EPS;
        fly(r, at_end ? remaining : impact);
        r[H] = 0.0;
        if (!at_end && m->early_return_allowed) {
            res->early_return = true;
            res->end_time = m->time + done + impact;
        }
        if ((at_end || m->early_return_allowed) && m->event_mode_used) {
            res->event_handling_needed = true;
            return fmi3OK;
        }
        bounce(m);
        if (at_end || m->early_return_allowed) return fmi3OK;
        done += impact;
    }
    return fmi3OK;
}

static fmi3Status update_discrete_states(Instance *m, EventResult *e) {
    (void)e;
    if (F64(m)[H] <= 0.0 && F64(m)[V] < 0.0 && !BOOL(m)[RESTING]) bounce(m);
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT64] = N_FLOAT64, [T_BOOLEAN] = N_BOOLEAN},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .exit_initialization = exit_initialization,
    .outputs = outputs,
    .step = step,
    .update_discrete_states = update_discrete_states,
};
