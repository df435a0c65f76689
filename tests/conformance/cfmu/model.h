/* What a conformance-suite model provides to the generic FMI 2.0 CS front end
 * (framework.c).  Every variable lives in one of four value arrays, indexed by
 * its value reference: r (Real), i (Integer), b (Boolean), s (String).  States
 * are ordinary (local) variables, so FMU state save/restore is a copy of the
 * arrays. */
#ifndef CFMU_MODEL_H
#define CFMU_MODEL_H

#include "fmi2_api.h"

typedef struct Instance Instance;

/* The FMI 2.0 CS states of an instance (Instance.mode). */
enum Mode { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED };

typedef struct {
    int n_real, n_integer, n_boolean, n_string;
    /* Start values of every variable (called at instantiation and fmi2Reset). */
    void (*start)(Instance *m);
    /* Advance the model from m->time by h with the inputs currently set.  Return
     * fmi2OK, or fmi2Discard after setting m->terminated (and m->last_successful_time)
     * to end the run, or fmi2Error after logging with cfmu_log. */
    fmi2Status (*step)(Instance *m, double h);
    /* Recompute outputs that depend directly on inputs (called before every get;
     * may be NULL when no output depends directly on an input). */
    void (*outputs)(Instance *m);
    /* Compute the initial state from parameters and start values at
     * fmi2ExitInitializationMode (may be NULL). */
    fmi2Status (*exit_initialization)(Instance *m);
} Model;

struct Instance {
    double *r;
    int *i;
    int *b;
    char **s;
    double time;                  /* current communication point */
    double start_time;
    int mode;                     /* enum Mode */
    int terminated;
    double last_successful_time;
    int tolerance_defined;        /* as fmi2SetupExperiment gave them */
    double tolerance;
    char *name;
    const fmi2CallbackFunctions *callbacks;
};

/* The model of this FMU, defined in models/<name>.c. */
extern const Model MODEL;

/* Send a message to the host's logger (status fmi2OK ... fmi2Fatal). */
void cfmu_log(Instance *m, fmi2Status status, const char *category, const char *message);

#endif
