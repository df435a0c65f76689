/*
 * The unit-specific steps the front end makes in C (fast_steps.c), and the two
 * services of the generic front end (fmi2_frontend.c) they use.  Both files are
 * compiled into the one library of a unit; nothing here is exported from it.
 */
#ifndef FMU_COURSE_FAST_STEPS_H
#define FMU_COURSE_FAST_STEPS_H

#include "layouts.h" /* Shared, Linear, Signal, Form: generated from fmus/runtime/frontend_layout.py */

typedef struct Wrapper Wrapper; /* one instance of the front end (fmi2_frontend.c) */

/* -- of fmi2_frontend.c --------------------------------------------------------------- */
/* 1 if the CPython functions the front end calls are there (the process's libpython). */
int python_available(void);
/* Call the Python ``callable`` with no argument (``argument`` NULL) or with the float
 * ``*argument``, holding the interpreter lock, as an entry into Python of instance ``w``.
 * Its result is stored as a long in ``*result`` unless ``result`` is NULL.  An exception
 * is logged as fmi2Fatal if ``report``, else cleared.  1 if the call returned a result. */
int call_python(Wrapper *w, void *callable, const double *argument, long *result, int report);

/* -- of fast_steps.c ------------------------------------------------------------------ */
/* fmi2DoStep from t over h made here, for a linear unit or a generator whose step Python
 * published: 1 if done (state, outputs and time updated), 0 if Python is to make it. */
int fast_step(Wrapper *w, Shared *s, double t, double h);
/* Python's state and time after the steps made here (before anything enters Python). */
void catch_up(Wrapper *w, Shared *s);
/* No step is made here until Python raises the flags again (the mode changes). */
void stop_fast_steps(Shared *s);
/* Forget what Python published (a new Python object attaches). */
void clear_fast_steps(Shared *s);
/* The fields of ``s`` that hold the fast steps' Python callables, one reference each, into
 * ``slots``: how many (at most FAST_STEP_CALLABLES). */
#define FAST_STEP_CALLABLES 3
int fast_step_callables(Shared *s, void **slots[]);

#endif
