/* One mass of the two-mass oscillator benchmark of co-simulation, with its coupling spring.
 *
 *   m x'' = -c x - d v + F_in - F_out,   F_out = c_k (x - x_in) + d_k (v - v_in)
 *
 * Mass 1 (c_k = d_k = 0) takes the coupling force F_in; mass 2 takes the
 * displacement x_in, v_in of mass 1 and returns the coupling force F_out, which
 * depends directly on x_in and v_in.  Within a step the inputs are held and the
 * mass is integrated by classical Runge-Kutta on SUBSTEPS sub-steps (error far
 * below the coupling error of any master), so the co-simulation error is the
 * coupling error.
 * Real value references: 0 F_in, 1 x_in, 2 v_in (inputs), 3 x, 4 v, 5 F_out (outputs),
 * 6 m, 7 c, 8 d, 9 c_k, 10 d_k, 11 x0, 12 v0 (parameters). */
#include "../model.h"

enum { F_IN, X_IN, V_IN, X, V, F_OUT, M, C, D, C_K, D_K, X0, V0, N_REAL };
enum { SUBSTEPS = 200 };

static void start(Instance *m) {
    for (int k = 0; k < N_REAL; k++) m->r[k] = 0.0;
    m->r[M] = 1.0;
    m->r[C] = 1.0;
}

static void outputs(Instance *m) {
    if (m->mode == INSTANTIATED || m->mode == INITIALIZATION) {
        m->r[X] = m->r[X0];
        m->r[V] = m->r[V0];
    }
    m->r[F_OUT] = m->r[C_K] * (m->r[X] - m->r[X_IN]) + m->r[D_K] * (m->r[V] - m->r[V_IN]);
}

static fmi2Status exit_initialization(Instance *m) {
    if (!(m->r[M] > 0)) {
        cfmu_log(m, fmi2Error, "logStatusError", "m must be > 0");
        return fmi2Error;
    }
    m->r[X] = m->r[X0];
    m->r[V] = m->r[V0];
    return fmi2OK;
}

static double acceleration(const Instance *m, double x, double v) {
    const double *r = m->r;
    double coupling = r[C_K] * (x - r[X_IN]) + r[D_K] * (v - r[V_IN]);
    return (-r[C] * x - r[D] * v + r[F_IN] - coupling) / r[M];
}

static fmi2Status step(Instance *m, double h) {
    double x = m->r[X], v = m->r[V], dt = h / SUBSTEPS;
    for (int k = 0; k < SUBSTEPS; k++) {
        double k1x = v, k1v = acceleration(m, x, v);
        double k2x = v + 0.5 * dt * k1v, k2v = acceleration(m, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
        double k3x = v + 0.5 * dt * k2v, k3v = acceleration(m, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
        double k4x = v + dt * k3v, k4v = acceleration(m, x + dt * k3x, v + dt * k3v);
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    m->r[X] = x;
    m->r[V] = v;
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .start = start,
    .step = step,
    .outputs = outputs,
    .exit_initialization = exit_initialization,
};
