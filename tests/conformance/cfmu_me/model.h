/* What a Model Exchange test model provides to the generic ME front ends, FMI 2.0
 * (framework.c) and FMI 3.0 (framework3.c).  Variables live in three value arrays indexed by value reference:
 * r (Real), i (Integer), b (Boolean).  The continuous states are r[state[k]], their
 * derivatives r[derivative[k]]; the FMU state is a copy of the arrays. */
#ifndef CFMU_ME_MODEL_H
#define CFMU_ME_MODEL_H

#include "fmi2Functions.h"

typedef struct Instance Instance;

/* The ME modes of an instance (Instance.mode). */
enum Mode { INSTANTIATED, INITIALIZATION, EVENT, CONTINUOUS_TIME, TERMINATED };

/* What a pass of event iteration tells the master (fmi2EventInfo, set by the model's event). */
typedef struct {
    int again;           /* newDiscreteStatesNeeded */
    int terminate;       /* terminateSimulation */
    int states_changed;  /* valuesOfContinuousStatesChanged */
} Update;

typedef struct {
    int n_real, n_integer, n_boolean;
    int n_states, n_indicators;
    const int *state, *derivative;   /* value references of the states and of their derivatives */
    /* Start values of every variable (at instantiation and fmi2Reset). */
    void (*start)(Instance *m);
    /* The initial state from parameters, at fmi2ExitInitializationMode (may be NULL). */
    fmi2Status (*exit_initialization)(Instance *m);
    /* Derivatives and outputs from m->time, the states and the inputs. */
    void (*evaluate)(Instance *m);
    /* The event indicators z[0..n_indicators) (may be NULL without indicators). */
    void (*indicators)(Instance *m, double z[]);
    /* One pass of event iteration at m->time: discrete updates, m->next_event_time (or
     * m->time_event_defined = 0), and the flags of the pass. */
    void (*event)(Instance *m, Update *update);
    /* After a completed integrator step: nonzero to ask for Event Mode (may be NULL). */
    int (*step_event)(Instance *m);
} Model;

struct Instance {
    double *r;
    int *i;
    int *b;
    double time;
    int mode;                  /* enum Mode */
    int time_event_defined;
    double next_event_time;
    int passes;                /* event-iteration passes at the current event */
    fmi2String name;
    const void *host;          /* FMI 2: the callback functions; FMI 3: the instance environment */
    void *logger;              /* FMI 3: the log message callback */
};

/* The model of this FMU, defined in models/<name>.c. */
extern const Model MODEL;

/* Send a message to the host's logger (defined by each front end). */
void cfmu_log(Instance *m, fmi2Status status, const char *category, const char *message);

#endif
