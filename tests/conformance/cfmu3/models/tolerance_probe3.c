/* Reports the tolerance its master gave it: tolerance is the relative tolerance of
 * fmi3EnterInitializationMode, 0 when none was defined.  Its DefaultExperiment
 * states tolerance="1e-07".  Value references: 0 time, 1 tolerance (output). */
#include "model.h"

enum { VR_TIME, VR_TOLERANCE, N_VARS };
enum { TOLERANCE, N_FLOAT64 };

static const Variable VARS[N_VARS] = {TIME_VARIABLE, SCALAR(T_FLOAT64, TOLERANCE)};

static void start(Instance *m) { F64(m)[TOLERANCE] = 0.0; }

static void outputs(Instance *m) { F64(m)[TOLERANCE] = m->tolerance_defined ? m->tolerance : 0.0; }

static fmi3Status step(Instance *m, double h, StepResult *res) {
    (void)m; (void)h; (void)res;
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT64] = N_FLOAT64},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .outputs = outputs,
    .step = step,
};
