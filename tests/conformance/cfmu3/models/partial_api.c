/* An FMU that implements only part of the API.
 *
 *   y = 2 u (Float64),  z = u as Float32,  k = number of doSteps (Int32)
 *
 * fmi3GetInt32 and fmi3SetInt32 log "not implemented by this FMU" and return
 * fmi3Error, as do the FMU-state functions (canGetAndSetFMUState=false).  The
 * build partial_api_no_get_float32 of this source has no fmi3GetFloat32
 * symbol at all.
 * Value references: 0 time, 1 u (input), 2 y, 3 z, 4 k (outputs). */
#include "model.h"

enum { VR_TIME, VR_U, VR_Y, VR_Z, VR_K, N_VARS };
enum { U, Y, N_FLOAT64 };

static const Variable VARS[N_VARS] = {TIME_VARIABLE, SCALAR(T_FLOAT64, U), SCALAR(T_FLOAT64, Y),
                                      SCALAR(T_FLOAT32, 0), SCALAR(T_INT32, 0)};
static const char *const REFUSED[] = {"fmi3GetInt32", "fmi3SetInt32", NULL};

static void start(Instance *m) {
    F64(m)[U] = 1.0;
}

static void outputs(Instance *m) {
    F64(m)[Y] = 2.0 * F64(m)[U];
    F32(m)[0] = (fmi3Float32)F64(m)[U];
}

static fmi3Status step(Instance *m, double h, StepResult *r) {
    (void)h; (void)r;
    I32(m)[0] += 1;
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT32] = 1, [T_FLOAT64] = N_FLOAT64, [T_INT32] = 1},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 0,
    .refused = REFUSED,
    .start = start,
    .outputs = outputs,
    .step = step,
};
