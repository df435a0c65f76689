/* Reports the tolerance its master gave it: tolerance is the relative tolerance of
 * fmi2SetupExperiment, tolerance_defined its toleranceDefined (tolerance is 0 when
 * none was defined).  Its DefaultExperiment states tolerance="1e-07".
 * Real value references: 0 tolerance (output).  Boolean: 0 tolerance_defined (output). */
#include "../model.h"

enum { TOLERANCE, N_REAL };
enum { TOLERANCE_DEFINED, N_BOOLEAN };

static void start(Instance *m) { (void)m; }

static void outputs(Instance *m) {
    m->b[TOLERANCE_DEFINED] = m->tolerance_defined ? 1 : 0;
    m->r[TOLERANCE] = m->tolerance_defined ? m->tolerance : 0.0;
}

static fmi2Status step(Instance *m, double h) {
    (void)m; (void)h;
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .n_boolean = N_BOOLEAN,
    .start = start,
    .step = step,
    .outputs = outputs,
};
