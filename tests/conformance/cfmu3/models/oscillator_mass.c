/* One mass of the two-mass oscillator benchmark, one source for FMI 3.0 and FMI 2.0.
 *
 *   m x'' = -c x - d v + F_in - F_out,   F_out = c_k (x - x_in) + d_k (v - v_in)
 *
 * The physics and its arithmetic are those of ../../cfmu/models/oscillator_mass.c
 * (classical Runge-Kutta on SUBSTEPS sub-steps with the inputs held), so the
 * FMI 3.0 build (oscillator_mass3, over ../framework.c) and the FMI 2.0 build
 * (oscillator_mass2, over ../../cfmu/framework.c, -DCFMU_FMI=2) compute the
 * same numbers bit for bit for the same communication steps.
 * Float64 elements (FMI 2 Real value references; FMI 3 value references are
 * one more, 0 being time): 0 F_in, 1 x_in, 2 v_in (inputs), 3 x, 4 v, 5 F_out
 * (outputs), 6 m, 7 c, 8 d, 9 c_k, 10 d_k, 11 x0, 12 v0 (parameters). */
#include "model.h"

#if defined(CFMU_FMI) && CFMU_FMI == 2
typedef fmi2Status Status;
#define STATUS_OK fmi2OK
#define STATUS_ERROR fmi2Error
#define VALUES(m) ((m)->r)
#define LOG_ERROR(m, text) cfmu_log(m, fmi2Error, "logStatusError", text)
#else
typedef fmi3Status Status;
#define STATUS_OK fmi3OK
#define STATUS_ERROR fmi3Error
#define VALUES(m) F64(m)
#define LOG_ERROR(m, text) cfmu3_log(m, fmi3Error, "logStatusError", text)
#endif

enum { F_IN, X_IN, V_IN, X, V, F_OUT, M, C, D, C_K, D_K, X0, V0, N_REAL };
enum { SUBSTEPS = 200 };

static void start(Instance *m) {
    double *r = VALUES(m);
    for (int k = 0; k < N_REAL; k++) r[k] = 0.0;
    r[M] = 1.0;
    r[C] = 1.0;
}

static void outputs(Instance *m) {
    double *r = VALUES(m);
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) {
        r[X] = r[X0];
        r[V] = r[V0];
    }
    r[F_OUT] = r[C_K] * (r[X] - r[X_IN]) + r[D_K] * (r[V] - r[V_IN]);
}

static Status exit_initialization(Instance *m) {
    double *r = VALUES(m);
    if (!(r[M] > 0)) {
        LOG_ERROR(m, "m must be > 0");
        return STATUS_ERROR;
    }
    r[X] = r[X0];
    r[V] = r[V0];
    return STATUS_OK;
}

static double acceleration(const double *r, double x, double v) {
    double coupling = r[C_K] * (x - r[X_IN]) + r[D_K] * (v - r[V_IN]);
    return (-r[C] * x - r[D] * v + r[F_IN] - coupling) / r[M];
}

/* Advance x, v by h with the inputs held. */
static void advance(double *r, double h) {
    double x = r[X], v = r[V], dt = h / SUBSTEPS;
    for (int k = 0; k < SUBSTEPS; k++) {
        double k1x = v, k1v = acceleration(r, x, v);
        double k2x = v + 0.5 * dt * k1v, k2v = acceleration(r, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
        double k3x = v + 0.5 * dt * k2v, k3v = acceleration(r, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
        double k4x = v + dt * k3v, k4v = acceleration(r, x + dt * k3x, v + dt * k3v);
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    r[X] = x;
    r[V] = v;
}

#if defined(CFMU_FMI) && CFMU_FMI == 2
static fmi2Status step(Instance *m, double h) {
    advance(m->r, h);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
    .exit_initialization = exit_initialization,
};
#else
static fmi3Status step(Instance *m, double h, StepResult *result) {
    (void)result;
    advance(F64(m), h);
    return fmi3OK;
}

static const Variable VARS[N_REAL + 1] = {
    TIME_VARIABLE,
    SCALAR(T_FLOAT64, F_IN), SCALAR(T_FLOAT64, X_IN), SCALAR(T_FLOAT64, V_IN), SCALAR(T_FLOAT64, X),
    SCALAR(T_FLOAT64, V), SCALAR(T_FLOAT64, F_OUT), SCALAR(T_FLOAT64, M), SCALAR(T_FLOAT64, C),
    SCALAR(T_FLOAT64, D), SCALAR(T_FLOAT64, C_K), SCALAR(T_FLOAT64, D_K), SCALAR(T_FLOAT64, X0),
    SCALAR(T_FLOAT64, V0)};

const Model MODEL = {
    .count = {[T_FLOAT64] = N_REAL},
    .n_vars = N_REAL + 1,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .exit_initialization = exit_initialization,
    .outputs = outputs,
    .step = step,
};
#endif
