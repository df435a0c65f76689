/* A ramp that ends the simulation at a known time, from doStep.
 *
 *   x(t) = r (t - t_start),  the run ends at t_stop
 *
 * A doStep whose end reaches t_stop (within 1e-9 s) returns
 * terminateSimulation = true with status fmi3OK; one whose end lies beyond it
 * stops at t_stop (lastSuccessfulTime = t_stop, x = r (t_stop - t_start)) and
 * says earlyReturn when earlyReturnAllowed.  Any later doStep is fmi3Error.
 * Value references: 0 time, 1 x (output), 2 r, 3 t_stop (parameters). */
#include "model.h"

enum { VR_TIME, VR_X, VR_R, VR_T_STOP, N_VARS };
enum { X, R, T_STOP, N_FLOAT64 };
static const double EPS = 1e-9;

static const Variable VARS[N_VARS] = {TIME_VARIABLE, SCALAR(T_FLOAT64, X), SCALAR(T_FLOAT64, R),
                                      SCALAR(T_FLOAT64, T_STOP)};

static void start(Instance *m) {
    F64(m)[X] = 0.0;
    F64(m)[R] = 2.0;
    F64(m)[T_STOP] = 0.75;
}

static fmi3Status step(Instance *m, double h, StepResult *res) {
    double *r = F64(m), end = m->time + h;
    if (end >= r[T_STOP] - EPS) {
        res->terminate = true;
        if (end > r[T_STOP] + EPS) {
            end = res->end_time = r[T_STOP];
            res->early_return = m->early_return_allowed;
        }
    }
    r[X] = r[R] * (end - m->start_time);
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT64] = N_FLOAT64},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .step = step,
};
