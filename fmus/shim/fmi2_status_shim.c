/*
 * FMI 2.0 Co-Simulation front end of a pythonfmu binary (Linux).
 *
 * build_fmus.py installs this library as binaries/linux64/<modelIdentifier>.so
 * and the pythonfmu binary beside it as <modelIdentifier>_pythonfmu.so.  Every
 * FMI call is forwarded; five behaviours of pythonfmu 0.7 are corrected:
 *
 *  1. Status.  pythonfmu returns fmi2OK from fmi2ExitInitializationMode and
 *     fmi2Discard from fmi2DoStep whatever went wrong in Python.  A call during
 *     which the unit logged a message of status fmi2Error returns fmi2Error.
 *  2. Logging.  pythonfmu passes each message as the printf format of the
 *     logger (a '%' in a message would read arguments that do not exist) and
 *     drops every message, errors included, unless debug logging is on.  Here
 *     the core always logs to this library, which passes messages on with each
 *     '%' doubled; warnings and errors always, the others when the host turned
 *     logging on.
 *  3. Fatal.  After fmi2Fatal pythonfmu has released its Python objects, and
 *     fmi2FreeInstance would release them again (a crash).  The instance is
 *     then left allocated instead: a small leak, no crash of the host.  (A
 *     fatal error in the unit's step called directly leaves them intact: that
 *     instance is freed.)
 *  4. Exit.  pythonfmu releases a static interpreter state twice at process
 *     exit (a use after free).  An atexit handler registered after the core is
 *     loaded releases it once, before the two faulty releases run.
 *  5. Freeing twice.  A second fmi2FreeInstance of an instance (a host error)
 *     would free it again (a crash); live instances are listed, so it does nothing.
 *
 * And values cross without Python where they can (see "values in C" below):
 * fmi2GetReal/Integer/Boolean of outputs are served from values the unit
 * publishes into a buffer shared with this library, and fmi2SetReal/Integer/
 * Boolean of inputs are kept there until the unit's next fmi2DoStep.  Only
 * fmi2DoStep and set-up calls enter Python, and fmi2DoStep calls the unit's own
 * step function directly through the CPython C API (see "the step in C"); a
 * linear unit's fmi2DoStep is computed here without Python (see "the linear step
 * in C"), and so is a generator's whose profile the front end knows (see "the
 * generator step in C").  FMU_COURSE_PURE_PYTHONFMU=1 in the environment at fmi2Instantiate
 * turns this off for that instance.
 *
 * And a host that has no libpython loaded (a C or C++ tool) gets one: when the
 * core cannot be loaded for undefined symbols, the library named by the
 * environment variable PYTHONFMU_LIBPYTHON, else the libpython of the Python
 * that built the FMU (by path, then by name), is loaded globally first.
 */

#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdint.h>
#include <libgen.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#ifndef CORE_LIBRARY
#error "compile with -DCORE_LIBRARY=\"<modelIdentifier>_pythonfmu.so\""
#endif
#ifndef LIBPYTHON_PATH /* the libpython of the Python that built the FMU */
#define LIBPYTHON_PATH ""
#endif
#ifndef LIBPYTHON_NAME /* its file name, found on the loader's search path */
#define LIBPYTHON_NAME ""
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))

/* -- values in C ----------------------------------------------------------------
 * The buffer one instance shares with its Python object (fmus/runtime/exchange.py
 * reads the same layout).  ``kind[vr]`` says what C may do with a value reference
 * (gets of outputs, inputs and parameters are served, sets only of inputs):
 * a role (low three bits) and a type (next two bits).  An output that depends
 * directly on an input is either left to Python while that input is pending
 * (ROLE_FEEDTHROUGH) or, where the unit publishes it as an affine function of
 * one input, ``base + gain * (input - reference)``, computed here (ROLE_AFFINE)
 * with the same three operations as the unit's Python.  Python fills ``kind`` when it
 * attaches, publishes every output into ``real``/``integer`` and raises ``serving``
 * when the published values are current, and raises ``accepting`` while inputs
 * may be set.  C clears both flags on every call that changes the mode (set-up,
 * reset, terminate, a failed step), so those calls and everything after them go
 * to Python until it raises them again. */
enum { ROLE_PYTHON = 0, ROLE_OUTPUT = 1, ROLE_INPUT = 2, ROLE_FEEDTHROUGH = 3, ROLE_AFFINE = 4,
       ROLE_PARAMETER = 5 };
enum { TYPE_REAL = 0, TYPE_INTEGER = 1, TYPE_BOOLEAN = 2 };
#define KIND(role, type) ((unsigned char)((role) | ((type) << 3)))

/* -- the linear step in C --------------------------------------------------------------
 * A linear unit (fmus/runtime/linear_step.py) publishes its state x, the
 * discretization x' = Phi x + gamma0 u + gamma1 du for the step sizes in use and
 * its outputs as forms of the state; fmi2DoStep then advances it here, with the
 * operations of the Python step in its order (compiled with -ffp-contract=off:
 * the same bits).  Python's copy of the state is brought up to date (``pull``)
 * before any call that enters Python. */
#define LINEAR_STATES 8
#define LINEAR_FORMS 16
#define LINEAR_SLOTS 4   /* discretizations kept (a grid's step sizes round to two or three) */
/* Values beyond this bound, or not finite, are left to the Python step, which
 * makes the same step and applies its own checks (and names what went wrong). */
#define LINEAR_BOUND 1e290
enum { INTO_REAL = 0, INTO_REFERENCE = 1 };

/* One output: [-](term0 [+ term1]) [/ divisor], term k = [gain[k] *](x[minuend[k]] [- x[subtrahend[k]]]),
 * the operand index n standing for 0.0 (see linear_step.py Form.at). */
typedef struct {
    int32_t target;         /* value reference written */
    int32_t into;           /* INTO_REAL: real[target]; INTO_REFERENCE: reference[target] */
    int32_t terms;          /* 1 or 2 */
    int32_t negate;
    int32_t scaled[2];      /* term k is multiplied by gain[k] */
    int32_t minuend[2];
    int32_t subtrahend[2];  /* -1: none */
    int32_t divided;        /* divided by divisor */
    double gain[2];
    double divisor;
} Form;

typedef struct {
    int32_t n;              /* number of states; 0: the unit steps in Python */
    int32_t stepping;       /* set by Python: the unit would accept a step from ``time`` */
    int32_t ahead;          /* C stepped since Python last saw the state */
    int32_t input, rate;    /* value references of u and du */
    int32_t forms;          /* number of ``form`` */
    int32_t clock;          /* value reference of the unit's time variable, served from real[]; -1: none */
    int32_t sized[LINEAR_SLOTS]; /* slot k holds the matrices of the step sizes from
                             * shortest[k] to longest[k] (step sizes between two that
                             * share matrices share them too); written by Python */
    double shortest[LINEAR_SLOTS], longest[LINEAR_SLOTS];
    double time;            /* the unit's time */
    double tolerance;       /* a step from t is accepted if |t - time| <= tolerance * max(|t|, |time|, |h|, 1) */
    double x[LINEAR_STATES];
    double phi[LINEAR_SLOTS][LINEAR_STATES * LINEAR_STATES]; /* row-major */
    double gamma0[LINEAR_SLOTS][LINEAR_STATES];
    double gamma1[LINEAR_SLOTS][LINEAR_STATES];
    Form form[LINEAR_FORMS];
    void *discretize;       /* Python callable discretize(h) -> the slot it put h in, -1: cannot */
    void *pull;             /* Python callable pull(): the state and time from here */
} Linear;

/* -- the generator step in C -----------------------------------------------------------
 * A generator (fmus/runtime/signal_step.py) whose profile is a step, a sine or a bump
 * publishes the shape, its parameters and its breakpoints; fmi2DoStep then computes
 * the new time, the value, the slope and the next breakpoint here, with the
 * operations of the Python step in its order (sin and cos are the C library's, as
 * Python's math.sin and math.cos).  Python's time is brought up to date (``pull``)
 * before any call that enters Python. */
#define SIGNAL_BREAKPOINTS 8
enum { SHAPE_NONE = 0, SHAPE_STEP = 1, SHAPE_SINE = 2, SHAPE_HALF_SINE = 3, SHAPE_HAVERSINE = 4 };

typedef struct {
    int32_t shape;          /* SHAPE_*; SHAPE_NONE: the unit steps in Python */
    int32_t stepping;       /* set by Python: the unit would accept a step from ``time`` */
    int32_t ahead;          /* C stepped since Python last saw the time */
    int32_t value, slope, next; /* value references of the outputs: value, its rate, next breakpoint */
    int32_t clock;          /* value reference of the unit's time variable; -1: none */
    int32_t breakpoints;    /* number of ``breakpoint`` */
    double time;            /* the unit's time */
    double tolerance;       /* of the step's start, as Linear.tolerance */
    double snap;            /* t is at breakpoint b if t >= b - snap * max(1, |b|) (signals.py reached) */
    double none;            /* the next breakpoint when none follows */
    double offset, amplitude, start, end, omega; /* see signal_step.py SHAPES */
    double breakpoint[SIGNAL_BREAKPOINTS]; /* increasing */
    void *pull;             /* Python callable pull(): the time from here */
} Signal;

typedef struct {
    int32_t size;           /* number of value references, 0 .. size - 1 */
    int32_t serving;        /* outputs may be read from the buffer */
    int32_t accepting;      /* inputs may be written into the buffer */
    int32_t pending;        /* some input was set here and not yet taken by Python */
    unsigned char *kind;    /* [size] KIND(role, type) */
    unsigned char *dirty;   /* [size] 1: input set here, not yet taken */
    double *real;           /* [size] values of Real variables */
    int32_t *integer;       /* [size] values of Integer and Boolean variables */
    int32_t *source;        /* [size] ROLE_AFFINE: value reference of the input */
    double *base;           /* [size] ROLE_AFFINE: base + gain * (input - reference) */
    double *gain;
    double *reference;
    void *owner;            /* the Wrapper (set by C): fmu_course_log's first argument */
    void *step;             /* a Python callable step(t, h) -> int status, or NULL: set by Python
                             * with one reference for C, released by drop_step (see "the step in C") */
    Linear linear;          /* its callables are released by drop_step too */
    Signal signal;          /* its callable too */
} Shared;

/* One instance: the core's component, the host's callbacks and ours. */
typedef struct Wrapper {
    fmi2Component inner;
    Shared *shared;         /* NULL: every call goes to Python (no unit attached, or switched off) */
    int offer_shared;       /* fmi2Instantiate found FMU_COURSE_PURE_PYTHONFMU unset */
    unsigned long python_entries; /* calls into Python: forwarded to the core, or to the unit's callables */
    unsigned long direct_steps; /* fmi2DoStep calls that went past the core to the unit's step */
    unsigned long c_steps;  /* fmi2DoStep calls computed here, without Python */
    double last_successful; /* fmi2LastSuccessfulTime, as the core keeps it */
    int wants_to_terminate; /* fmi2Terminated, as the core keeps it */
    fmi2CallbackFunctions host;
    fmi2CallbackFunctions own;
    fmi2Status worst;       /* worst status logged since the current call began */
    int fatal;              /* the core (or the unit's step called directly) returned fmi2Fatal */
    int fatal_in_step;      /* ... in the unit's step called directly: the core is intact */
    int host_logging;       /* the host asked for debug logging */
    char name[256];
    struct Wrapper *next;   /* the next live instance */
} Wrapper;

/* Live instances, so that freeing one twice (a host error) does nothing instead of crashing. */
static Wrapper *live = NULL;
static char live_lock = 0;
static void lock_live(void) { while (__atomic_test_and_set(&live_lock, __ATOMIC_ACQUIRE)) {} }
static void unlock_live(void) { __atomic_clear(&live_lock, __ATOMIC_RELEASE); }
static void add_live(Wrapper *w) { lock_live(); w->next = live; live = w; unlock_live(); }
static int remove_live(Wrapper *w) /* 1 if w was live */
{
    Wrapper **p;
    int found = 0;
    lock_live();
    for (p = &live; *p; p = &(*p)->next)
        if (*p == w) { *p = w->next; found = 1; break; }
    unlock_live();
    return found;
}

/* -- the core library ------------------------------------------------------------- */
static void *core = NULL;

static void release_core_state(void)
{
    void (*finalize)(void) = core ? (void (*)(void))dlsym(core, "finalizePythonInterpreter") : NULL;
    if (finalize) finalize();
}

static void *core_function(const char *name)
{
    if (!core) {
        Dl_info info;
        char path[8192];
        if (!dladdr((void *)&core_function, &info) || !info.dli_fname) return NULL;
        snprintf(path, sizeof path, "%s", info.dli_fname);
        char folder[4096];
        snprintf(folder, sizeof folder, "%s", dirname(path));
        snprintf(path, sizeof path, "%s/%s", folder, CORE_LIBRARY);
        core = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (!core && strstr(dlerror(), "undefined symbol")) {
            /* A host without libpython: load one globally, then the core again. */
            const char *candidates[] = {getenv("PYTHONFMU_LIBPYTHON"), LIBPYTHON_PATH, LIBPYTHON_NAME};
            for (size_t i = 0; !core && i < sizeof candidates / sizeof *candidates; i++) {
                if (candidates[i] && *candidates[i] && dlopen(candidates[i], RTLD_NOW | RTLD_GLOBAL))
                    core = dlopen(path, RTLD_NOW | RTLD_LOCAL);
            }
            if (!core) dlopen(path, RTLD_NOW | RTLD_LOCAL); /* leave its error for the message */
        }
        if (!core) return NULL;
        atexit(release_core_state); /* after the core's own exit handlers: runs before them */
    }
    return dlsym(core, name);
}

#define CORE(name, type) static type core_##name = NULL; \
    if (!core_##name) core_##name = (type)core_function(#name)

/* -- logging --------------------------------------------------------------------------- */
/* ``message`` as a printf format that prints it as it is: every '%' doubled.  Hosts
 * that format (C hosts, fmpy's proxy) print the text; hosts that do not see it whole. */
static void as_format(char *out, size_t size, const char *message)
{
    size_t j = 0;
    for (size_t i = 0; message[i] && j + 2 < size; i++) {
        out[j++] = message[i];
        if (message[i] == '%') out[j++] = '%';
    }
    out[j] = '\0';
}

static void host_log_as(Wrapper *w, fmi2String instance, fmi2Status status, fmi2String category,
                        const char *message)
{
    char format[8192];
    if (!w->host.logger) return;
    as_format(format, sizeof format, message ? message : "");
    w->host.logger(w->host.componentEnvironment, instance ? instance : w->name, status,
                   category ? category : "logAll", format);
}

static void shim_logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                        fmi2String category, fmi2String message, ...)
{
    /* pythonfmu passes the finished text as ``message``, with no arguments */
    Wrapper *w = (Wrapper *)env;
    if (!w) return;
    if (status > w->worst && status != fmi2Pending) w->worst = status;
    if (status >= fmi2Warning || w->host_logging) host_log_as(w, instance, status, category, message);
}

static void host_log(Wrapper *w, fmi2Status status, const char *message)
{
    host_log_as(w, w->name, status, "logStatusError", message);
}

/* The status of a call: fmi2Error if the unit logged an error during it. */
static fmi2Status checked(Wrapper *w, fmi2Status status)
{
    if (status == fmi2Fatal) w->fatal = 1;
    if (status < fmi2Error && w->worst >= fmi2Error) return fmi2Error;
    return status;
}

#define BEGIN(c) Wrapper *w = (Wrapper *)(c); if (!w) return fmi2Error; \
    if (w->fatal) return fmi2Fatal; /* the core has no Python objects left to call */ \
    w->worst = fmi2OK
#define MISSING(name) do { host_log(w, fmi2Error, "pythonfmu core has no " #name); return fmi2Error; } while (0)

/* -- the step in C -------------------------------------------------------------------
 * pythonfmu's fmi2DoStep takes the interpreter lock, calls the method "do_step" by
 * name with new Python objects, converts the result back and then fetches the unit's
 * log queue with another call by name.  A unit that offers ``Shared.step`` (a
 * callable step(t, h) -> FMI status as an int, which forwards its own log messages
 * through fmu_course_log) is stepped here instead: one call with the lock taken
 * once.  The CPython functions are those of the libpython the process has loaded
 * (the core needs it too); without them every step goes through the core. */
typedef int PyLockState;
typedef struct {
    PyLockState (*ensure)(void);
    void (*release)(PyLockState);
    void *(*from_double)(double);
    void *(*call)(void *callable, ...); /* PyObject_CallFunctionObjArgs, NULL-terminated */
    long (*as_long)(void *);
    void *(*occurred)(void);
    void (*clear)(void);
    void (*decref)(void *);
    void (*fetch)(void **type, void **value, void **traceback);
    void *(*text)(void *);              /* PyObject_Str */
    const char *(*utf8)(void *);        /* PyUnicode_AsUTF8 */
} CPython;

static const CPython *cpython(void)
{
    static CPython api;
    static int state = 0; /* 0: not looked up, 1: found, -1: missing */
    if (state == 0) {
        api.ensure = (PyLockState (*)(void))dlsym(RTLD_DEFAULT, "PyGILState_Ensure");
        api.release = (void (*)(PyLockState))dlsym(RTLD_DEFAULT, "PyGILState_Release");
        api.from_double = (void *(*)(double))dlsym(RTLD_DEFAULT, "PyFloat_FromDouble");
        api.call = (void *(*)(void *, ...))dlsym(RTLD_DEFAULT, "PyObject_CallFunctionObjArgs");
        api.as_long = (long (*)(void *))dlsym(RTLD_DEFAULT, "PyLong_AsLong");
        api.occurred = (void *(*)(void))dlsym(RTLD_DEFAULT, "PyErr_Occurred");
        api.clear = (void (*)(void))dlsym(RTLD_DEFAULT, "PyErr_Clear");
        api.decref = (void (*)(void *))dlsym(RTLD_DEFAULT, "Py_DecRef");
        api.fetch = (void (*)(void **, void **, void **))dlsym(RTLD_DEFAULT, "PyErr_Fetch");
        api.text = (void *(*)(void *))dlsym(RTLD_DEFAULT, "PyObject_Str");
        api.utf8 = (const char *(*)(void *))dlsym(RTLD_DEFAULT, "PyUnicode_AsUTF8");
        state = api.ensure && api.release && api.from_double && api.call && api.as_long
                && api.occurred && api.clear && api.decref && api.fetch && api.text && api.utf8
                ? 1 : -1;
    }
    return state == 1 ? &api : NULL;
}

/* Release C's reference to the unit's step callable (takes the interpreter lock). */
static void drop_step(Shared *s)
{
    const CPython *api = s && (s->step || s->linear.discretize || s->linear.pull || s->signal.pull)
                         ? cpython() : NULL;
    if (api) {
        PyLockState lock = api->ensure();
        if (s->step) api->decref(s->step);
        if (s->linear.discretize) api->decref(s->linear.discretize);
        if (s->linear.pull) api->decref(s->linear.pull);
        if (s->signal.pull) api->decref(s->signal.pull);
        api->release(lock);
    }
    if (s) s->step = s->linear.discretize = s->linear.pull = s->signal.pull = NULL;
}

/* -- values in C: attaching, serving, accepting, handing inputs over ------------------- */
static __thread Wrapper *attaching = NULL; /* the instance whose Python object is being made */

static void release_shared(Shared *s)
{
    if (!s) return;
    free(s->kind); free(s->dirty); free(s->real); free(s->integer);
    free(s->source); free(s->base); free(s->gain); free(s->reference); free(s);
}

/* Called by the unit's Python object while it is created (in fmi2Instantiate or
 * fmi2Reset): the buffer of the instance being made, zeroed, or NULL when this
 * instance keeps every call in Python. */
EXPORT Shared *fmu_course_attach(int32_t size)
{
    Wrapper *w = attaching;
    if (!w || !w->offer_shared || size <= 0) return NULL;
    if (w->shared && w->shared->size != size) {
        release_shared(w->shared);
        w->shared = NULL;
    }
    if (!w->shared) {
        Shared *s = (Shared *)calloc(1, sizeof(Shared));
        if (!s) return NULL;
        s->size = size;
        s->kind = (unsigned char *)calloc((size_t)size, 1);
        s->dirty = (unsigned char *)calloc((size_t)size, 1);
        s->real = (double *)calloc((size_t)size, sizeof(double));
        s->integer = (int32_t *)calloc((size_t)size, sizeof(int32_t));
        s->source = (int32_t *)calloc((size_t)size, sizeof(int32_t));
        s->base = (double *)calloc((size_t)size, sizeof(double));
        s->gain = (double *)calloc((size_t)size, sizeof(double));
        s->reference = (double *)calloc((size_t)size, sizeof(double));
        if (!s->kind || !s->dirty || !s->real || !s->integer || !s->source || !s->base
            || !s->gain || !s->reference) {
            release_shared(s);
            return NULL;
        }
        w->shared = s;
    }
    Shared *s = w->shared;
    s->owner = w;
    drop_step(s); /* the object that offered it is being replaced */
    s->serving = s->accepting = s->pending = 0;
    memset(&s->linear, 0, sizeof s->linear);
    memset(&s->signal, 0, sizeof s->signal);
    memset(s->kind, 0, (size_t)size);
    memset(s->dirty, 0, (size_t)size);
    return s;
}

/* How many calls of this instance entered Python (the core) so far. */
EXPORT unsigned long fmu_course_python_entries(fmi2Component c)
{
    return c ? ((Wrapper *)c)->python_entries : 0;
}

/* How many fmi2DoStep calls of this instance called the unit's step directly so far. */
EXPORT unsigned long fmu_course_direct_steps(fmi2Component c)
{
    return c ? ((Wrapper *)c)->direct_steps : 0;
}

/* How many fmi2DoStep calls of this instance were computed in C, without Python, so far. */
EXPORT unsigned long fmu_course_c_steps(fmi2Component c)
{
    return c ? ((Wrapper *)c)->c_steps : 0;
}

/* The mode changes: every value goes to Python until the unit raises the flags again. */
static void stop_serving(Wrapper *w)
{
    if (w->shared)
        w->shared->serving = w->shared->accepting = w->shared->linear.stepping = w->shared->signal.stepping = 0;
}

/* All of vr[0..n) are variables of ``type`` in ``role`` (a feedthrough output
 * counts as an output while no input is pending). */
static int all_in_role(const Shared *s, const fmi2ValueReference vr[], size_t n, int role, int type)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= (fmi2ValueReference)s->size) return 0;
        unsigned char kind = s->kind[vr[i]];
        if (kind == KIND(role, type)) continue;
        if (role == ROLE_OUTPUT && kind == KIND(ROLE_FEEDTHROUGH, type) && !s->pending) continue;
        if (role == ROLE_OUTPUT && kind == KIND(ROLE_AFFINE, type) && type == TYPE_REAL) continue;
        /* the published parameters, and the inputs as last set (here or in Python) */
        if (role == ROLE_OUTPUT && (kind == KIND(ROLE_PARAMETER, type) || kind == KIND(ROLE_INPUT, type)))
            continue;
        return 0;
    }
    return 1;
}

static int can_serve(const Wrapper *w, const fmi2ValueReference vr[], size_t n, int type)
{
    return w->shared && w->shared->serving && all_in_role(w->shared, vr, n, ROLE_OUTPUT, type);
}

static int can_accept(const Wrapper *w, const fmi2ValueReference vr[], size_t n, int type)
{
    return w->shared && w->shared->accepting && all_in_role(w->shared, vr, n, ROLE_INPUT, type);
}

static void mark_set(Shared *s, const fmi2ValueReference vr[], size_t n)
{
    for (size_t i = 0; i < n; i++) s->dirty[vr[i]] = 1;
    if (n) s->pending = 1;
}

static void log_exception(Wrapper *w, const CPython *api);

/* Call ``pull`` if C stepped ahead of Python (``*ahead``). */
static void pull_if_ahead(Wrapper *w, int32_t *ahead, void *pull)
{
    const CPython *api = *ahead && pull ? cpython() : NULL;
    if (!api) return;
    *ahead = 0;
    w->python_entries++;
    PyLockState lock = api->ensure();
    void *result = api->call(pull, NULL);
    if (result) api->decref(result);
    if (api->occurred()) log_exception(w, api);
    api->release(lock);
}

/* Python's state and time after steps made in C (before anything enters Python). */
static void bring_python_up_to_date(Wrapper *w)
{
    if (!w->shared) return;
    pull_if_ahead(w, &w->shared->linear.ahead, w->shared->linear.pull);
    pull_if_ahead(w, &w->shared->signal.ahead, w->shared->signal.pull);
}

/* The slot of the matrices of step size h, or -1. */
static int slot_of(const Linear *l, double h)
{
    for (int k = 0; k < LINEAR_SLOTS; k++)
        if (l->sized[k] && h >= l->shortest[k] && h <= l->longest[k]) return k;
    return -1;
}

/* Python publishes the matrices of step size h (one entry into Python per new h):
 * the slot they are in, or -1 if the Python step is to make this step. */
static int ask_discretization(Wrapper *w, const CPython *api, double h)
{
    Linear *l = &w->shared->linear;
    long answer = -1;
    w->python_entries++;
    PyLockState lock = api->ensure();
    void *size = api->from_double(h);
    void *result = size ? api->call(l->discretize, size, NULL) : NULL;
    if (result) {
        answer = api->as_long(result);
        api->decref(result);
    }
    if (size) api->decref(size);
    if (api->occurred()) api->clear(); /* the Python step meets the same problem and reports it */
    api->release(lock);
    return answer >= 0 && answer < LINEAR_SLOTS ? (int)answer : -1;
}

static double term_at(const Form *f, int k, const double operands[])
{
    double value = operands[f->minuend[k]];
    if (f->subtrahend[k] >= 0) value = value - operands[f->subtrahend[k]];
    if (f->scaled[k]) value = f->gain[k] * value;
    return value;
}

static double form_at(const Form *f, const double operands[])
{
    double total = term_at(f, 0, operands);
    if (f->terms > 1) total = total + term_at(f, 1, operands);
    if (f->negate) total = -total;
    if (f->divided) total = total / f->divisor;
    return total;
}

static int bounded(double value) { return value >= -LINEAR_BOUND && value <= LINEAR_BOUND; }

/* The step from t over h starts at the unit's time, as the unit's Python decides it
 * (lifecycle.py Lifecycle.do_step: the same operations). */
static int from_the_units_time(double time, double tolerance, double t, double h)
{
    if (t == time) return 1;
    double largest = fabs(t) > fabs(time) ? fabs(t) : fabs(time);
    if (fabs(h) > largest) largest = fabs(h);
    if (1.0 > largest) largest = 1.0;
    return fabs(t - time) <= tolerance * largest;
}

/* The unit would accept a step from t over h made here: its flags, finite bounded
 * times, from its time (else Python makes the step, and refuses it or names the problem). */
static int may_step_here(const Shared *s, int32_t stepping, double time, double tolerance,
                         double t, double h)
{
    return stepping && s->serving && s->accepting && h >= 0.0 && bounded(h) && bounded(t)
           && from_the_units_time(time, tolerance, t, h);
}

/* fmi2DoStep made here: 1 if done (state, outputs and time updated), 0 if Python is to make it.
 * Only from the unit's time, with the flags Python raised when it would accept the step. */
static int linear_step(Wrapper *w, fmi2Real t, fmi2Real h)
{
    Shared *s = w->shared;
    Linear *l = s ? &s->linear : NULL;
    if (!l || !l->n || !may_step_here(s, l->stepping, l->time, l->tolerance, t, h))
        return 0;
    const CPython *api = cpython();
    if (!api || !l->pull || !l->discretize) return 0;
    int slot = slot_of(l, h);
    if (slot < 0 && (slot = ask_discretization(w, api, h)) < 0) return 0;
    int32_t n = l->n;
    const double *phi = l->phi[slot], *gamma0 = l->gamma0[slot], *gamma1 = l->gamma1[slot];
    double u = s->real[l->input], du = s->real[l->rate];
    double operands[LINEAR_STATES + 1], values[LINEAR_FORMS];
    if (!bounded(u) || !bounded(du)) return 0;
    for (int32_t i = 0; i < n; i++) {
        double sum = 0.0; /* Python's sum(map(operator.mul, row, x)): from 0, in order */
        for (int32_t j = 0; j < n; j++) sum += phi[i * n + j] * l->x[j];
        operands[i] = sum + gamma0[i] * u + gamma1[i] * du;
        if (!bounded(operands[i])) return 0;
    }
    operands[n] = 0.0;
    for (int32_t k = 0; k < l->forms; k++) {
        values[k] = form_at(&l->form[k], operands);
        if (!bounded(values[k])) return 0;
    }
    for (int32_t k = 0; k < l->forms; k++) {
        const Form *f = &l->form[k];
        if (f->into == INTO_REFERENCE) {
            double output = s->base[f->target] + s->gain[f->target] * (s->real[s->source[f->target]] - values[k]);
            if (!bounded(output)) return 0;
        }
    }
    memcpy(l->x, operands, (size_t)n * sizeof(double));
    for (int32_t k = 0; k < l->forms; k++) {
        const Form *f = &l->form[k];
        (f->into == INTO_REFERENCE ? s->reference : s->real)[f->target] = values[k];
    }
    l->time = t + h;
    if (l->clock >= 0) s->real[l->clock] = l->time;
    l->ahead = 1;
    return 1;
}

/* signals.py reached: t is at or after breakpoint b, within the tolerance. */
static int reached(const Signal *g, double t, double b)
{
    return t >= b - g->snap * (fabs(b) > 1.0 ? fabs(b) : 1.0);
}

/* signals.py next_breakpoint: the first breakpoint after t + snap(t) (bisect_right), or none. */
static double next_breakpoint(const Signal *g, double t)
{
    double x = t + g->snap * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    int32_t lo = 0, hi = g->breakpoints;
    while (lo < hi) {
        int32_t mid = (lo + hi) / 2;
        if (x < g->breakpoint[mid]) hi = mid; else lo = mid + 1;
    }
    return lo < g->breakpoints ? g->breakpoint[lo] : g->none;
}

/* The C library's sin and cos, called as Python's math module calls them (through a
 * pointer): the compiler may not merge a sin and a cos of one angle into sincos. */
static double (*volatile c_sin)(double) = sin;
static double (*volatile c_cos)(double) = cos;

/* road_profile.py RoadProfileModel._profile at t, for the shapes of signal_step.py:
 * 1 if done, 0 if an argument of sin or cos is not finite (Python's math raises: its step
 * reports it). */
static int profile(const Signal *g, double t, double *value, double *slope)
{
    double tau = t - g->start;
    *value = *slope = 0.0;
    if (!reached(g, t, g->start)) return 1;
    if (g->shape != SHAPE_STEP && !isfinite(g->omega * tau)) return 0;
    switch (g->shape) {
    case SHAPE_STEP:
        if (!reached(g, t, g->end)) *value = g->amplitude;
        break;
    case SHAPE_SINE: {
        double phase = g->omega * tau;
        *value = g->amplitude * c_sin(phase);
        *slope = g->amplitude * g->omega * c_cos(phase);
        break;
    }
    case SHAPE_HALF_SINE:
        if (reached(g, t, g->end)) break;
        *value = g->amplitude * c_sin(g->omega * tau);
        *slope = g->amplitude * g->omega * c_cos(g->omega * tau);
        break;
    case SHAPE_HAVERSINE:
        if (reached(g, t, g->end)) break;
        *value = 0.5 * g->amplitude * (1.0 - c_cos(g->omega * tau));
        *slope = 0.5 * g->amplitude * g->omega * c_sin(g->omega * tau);
        break;
    }
    return 1;
}

/* fmi2DoStep of a generator made here: 1 if done (outputs and time updated), 0 if Python is
 * to make it.  Only from the unit's time, with the flags Python raised when it would accept it. */
static int signal_step(Wrapper *w, fmi2Real t, fmi2Real h)
{
    Shared *s = w->shared;
    Signal *g = s ? &s->signal : NULL;
    if (!g || g->shape == SHAPE_NONE || !may_step_here(s, g->stepping, g->time, g->tolerance, t, h)
        || !g->pull || !cpython())
        return 0;
    double time = t + h, value, slope;
    if (!profile(g, time, &value, &slope)) return 0;
    s->real[g->value] = g->offset + value;
    s->real[g->slope] = slope;
    s->real[g->next] = next_breakpoint(g, time);
    g->time = time;
    if (g->clock >= 0) s->real[g->clock] = time;
    g->ahead = 1;
    return 1;
}

/* Before any call that Python answers (other than fmi2DoStep, which takes them
 * itself): hand the inputs set here over through the core's own set functions. */
static fmi2Status flush_inputs(Wrapper *w)
{
    typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
    typedef fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[]);
    Shared *s = w->shared;
    fmi2Status worst = fmi2OK;
    bring_python_up_to_date(w);
    if (!s || !s->pending) return fmi2OK;
    CORE(fmi2SetReal, SetReal);
    CORE(fmi2SetInteger, SetInteger);
    CORE(fmi2SetBoolean, SetInteger);
    /* The values set here, copied first: each set that reaches Python republishes
     * the buffer, inputs included, from Python's values (the others' old values). */
    int32_t *refs = (int32_t *)malloc((size_t)s->size * sizeof(int32_t));
    double *reals = (double *)malloc((size_t)s->size * sizeof(double));
    int32_t *integers = (int32_t *)malloc((size_t)s->size * sizeof(int32_t));
    size_t count = 0;
    if (!refs || !reals || !integers) {
        free(refs); free(reals); free(integers);
        host_log(w, fmi2Error, "out of memory handing the inputs set over to the unit");
        return fmi2Error;
    }
    s->pending = 0;
    for (int32_t vr = 0; vr < s->size; vr++) {
        if (!s->dirty[vr]) continue;
        s->dirty[vr] = 0;
        refs[count] = vr; reals[count] = s->real[vr]; integers[count] = s->integer[vr];
        count++;
    }
    for (size_t i = 0; i < count; i++) {
        fmi2ValueReference ref = (fmi2ValueReference)refs[i];
        fmi2Status status = fmi2Error;
        w->python_entries++;
        if (s->kind[ref] == KIND(ROLE_INPUT, TYPE_REAL) && core_fmi2SetReal)
            status = core_fmi2SetReal(w->inner, &ref, 1, &reals[i]);
        else if (s->kind[ref] == KIND(ROLE_INPUT, TYPE_INTEGER) && core_fmi2SetInteger)
            status = core_fmi2SetInteger(w->inner, &ref, 1, &integers[i]);
        else if (s->kind[ref] == KIND(ROLE_INPUT, TYPE_BOOLEAN) && core_fmi2SetBoolean)
            status = core_fmi2SetBoolean(w->inner, &ref, 1, &integers[i]);
        if (status > worst) worst = status;
    }
    free(refs); free(reals); free(integers);
    return checked(w, worst);
}

/* -- FMI 2.0 functions --------------------------------------------------------------------- */
EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                     fmi2String fmuResourceLocation,
                                     const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                     fmi2Boolean loggingOn)
{
    typedef fmi2Component (*F)(fmi2String, fmi2Type, fmi2String, fmi2String,
                               const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    Wrapper *w = (Wrapper *)calloc(1, sizeof(Wrapper));
    if (!w) return NULL;
    if (functions) w->host = *functions;
    snprintf(w->name, sizeof w->name, "%s", instanceName ? instanceName : "");
    w->host_logging = loggingOn;
    w->own = w->host;
    w->own.logger = shim_logger;
    w->own.componentEnvironment = w;
    CORE(fmi2Instantiate, F);
    if (!core_fmi2Instantiate) {
        char message[4200];
        snprintf(message, sizeof message, "cannot load the pythonfmu binary %s: %s "
                 "(is libpython loaded globally? see `orchestrate host-env`)", CORE_LIBRARY, dlerror());
        host_log(w, fmi2Fatal, message);
        free(w);
        return NULL;
    }
    const char *pure = getenv("FMU_COURSE_PURE_PYTHONFMU");
    w->offer_shared = !(pure && *pure && strcmp(pure, "0") != 0);
    attaching = w;
    w->inner = core_fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, &w->own,
                                    visible, 1 /* the core always logs, to us */);
    attaching = NULL;
    w->python_entries++;
    if (!w->inner) {
        drop_step(w->shared);
        release_shared(w->shared);
        free(w);
        return NULL;
    }
    add_live(w);
    return w;
}

EXPORT void fmi2FreeInstance(fmi2Component c)
{
    typedef void (*F)(fmi2Component);
    Wrapper *w = (Wrapper *)c;
    if (!w || !remove_live(w)) return; /* freed already, or not an instance of this library */
    /* the core already released its objects: freeing again would crash */
    if (w->fatal && !w->fatal_in_step) return;
    CORE(fmi2FreeInstance, F);
    if (core_fmi2FreeInstance) core_fmi2FreeInstance(w->inner);
    drop_step(w->shared); /* the last reference to the Python object, when it offered its step */
    release_shared(w->shared); /* after the core: its Python object is gone, nothing reads it */
    free(w);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t n,
                                      const fmi2String categories[])
{
    BEGIN(c);
    (void)n; (void)categories;
    w->host_logging = loggingOn; /* the core keeps logging everything to us */
    return fmi2OK;
}

/* Forward a call whose first argument is the component, and check its status.
 * ``before`` runs first: it hands pending inputs over, or changes the mode. */
#define FORWARD_AFTER(name, params, args, before) \
    EXPORT fmi2Status name params { \
        typedef fmi2Status (*F) params; BEGIN(c); CORE(name, F); \
        if (!core_##name) MISSING(name); \
        before; \
        w->python_entries++; \
        return checked(w, core_##name args); }
#define FORWARD(name, params, args) FORWARD_AFTER(name, params, args, \
    fmi2Status handed = flush_inputs(w); if (handed >= fmi2Error) return handed)
#define FORWARD_MODE(name, params, args) FORWARD_AFTER(name, params, args, \
    fmi2Status handed = flush_inputs(w); stop_serving(w); if (handed >= fmi2Error) return handed)

#define INNER w->inner
FORWARD_MODE(fmi2SetupExperiment, (fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd, fmi2Real stop),
        (INNER, td, tol, start, sd, stop))
FORWARD_MODE(fmi2EnterInitializationMode, (fmi2Component c), (INNER))
FORWARD(fmi2GetString, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]), (INNER, vr, n, v))
FORWARD(fmi2SetString, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]), (INNER, vr, n, v))
FORWARD(fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate *s), (INNER, s))
FORWARD(fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate s), (INNER, s))
FORWARD(fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate *s), (INNER, s))
FORWARD(fmi2SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate s, size_t *size), (INNER, s, size))
FORWARD(fmi2SerializeFMUstate, (fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t size), (INNER, s, b, size))
FORWARD(fmi2DeSerializeFMUstate, (fmi2Component c, const fmi2Byte b[], size_t size, fmi2FMUstate *s), (INNER, b, size, s))
FORWARD(fmi2GetDirectionalDerivative, (fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz, const fmi2Real dz[], fmi2Real du[]),
        (INNER, u, nu, z, nz, dz, du))
FORWARD(fmi2SetRealInputDerivatives, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], const fmi2Real v[]),
        (INNER, vr, n, order, v))
FORWARD(fmi2GetRealOutputDerivatives, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], fmi2Real v[]),
        (INNER, vr, n, order, v))
FORWARD(fmi2CancelStep, (fmi2Component c), (INNER))
FORWARD(fmi2GetStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Status *v), (INNER, s, v))
FORWARD(fmi2GetIntegerStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Integer *v), (INNER, s, v))
FORWARD(fmi2GetStringStatus, (fmi2Component c, const fmi2StatusKind s, fmi2String *v), (INNER, s, v))

/* The unit raises the flags itself when it has left initialization and published. */
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    typedef fmi2Status (*F)(fmi2Component);
    BEGIN(c); CORE(fmi2ExitInitializationMode, F);
    if (!core_fmi2ExitInitializationMode) MISSING(fmi2ExitInitializationMode);
    fmi2Status handed = flush_inputs(w);
    stop_serving(w);
    if (handed >= fmi2Error) return handed;
    w->python_entries++;
    fmi2Status status = checked(w, core_fmi2ExitInitializationMode(INNER));
    if (status >= fmi2Error) stop_serving(w);
    return status;
}

/* Inputs may no longer be set; outputs keep their last values and are still served. */
EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    typedef fmi2Status (*F)(fmi2Component);
    BEGIN(c); CORE(fmi2Terminate, F);
    if (!core_fmi2Terminate) MISSING(fmi2Terminate);
    fmi2Status handed = flush_inputs(w);
    if (w->shared) w->shared->accepting = w->shared->linear.stepping = w->shared->signal.stepping = 0;
    if (handed >= fmi2Error) return handed;
    w->python_entries++;
    return checked(w, core_fmi2Terminate(INNER));
}

/* pythonfmu makes a new Python object, which attaches again; inputs set before are dropped. */
EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    typedef fmi2Status (*F)(fmi2Component);
    BEGIN(c); CORE(fmi2Reset, F);
    if (!core_fmi2Reset) MISSING(fmi2Reset);
    if (w->shared) {
        stop_serving(w);
        w->shared->pending = 0;
        memset(w->shared->dirty, 0, (size_t)w->shared->size);
    }
    drop_step(w->shared); /* the old Python object goes away */
    attaching = w;
    w->python_entries++;
    fmi2Status status = checked(w, core_fmi2Reset(INNER));
    attaching = NULL;
    return status;
}

/* Called by the unit's step (holding the interpreter lock) for each message it logged. */
EXPORT void fmu_course_log(void *owner, int status, const char *category, const char *message)
{
    Wrapper *w = (Wrapper *)owner;
    if (w) shim_logger(w, w->name, (fmi2Status)status, category, message);
}

/* Log the pending Python exception (fmi2Fatal, as pythonfmu reports one) and clear it. */
static void log_exception(Wrapper *w, const CPython *api)
{
    void *type = NULL, *value = NULL, *traceback = NULL;
    char message[1200];
    api->fetch(&type, &value, &traceback);
    void *text = value ? api->text(value) : NULL;
    const char *utf8 = text ? api->utf8(text) : NULL;
    snprintf(message, sizeof message, "the unit's step raised an exception: %s",
             utf8 ? utf8 : "(no message)");
    if (api->occurred()) api->clear(); /* from formatting it */
    if (text) api->decref(text);
    if (type) api->decref(type);
    if (value) api->decref(value);
    if (traceback) api->decref(traceback);
    host_log(w, fmi2Fatal, message);
}

/* The unit's own step, called directly: the status it returns, fmi2Fatal if it raised. */
static fmi2Status direct_step(Wrapper *w, const CPython *api, fmi2Real t, fmi2Real h)
{
    fmi2Status status = fmi2Fatal;
    PyLockState lock = api->ensure();
    void *time = api->from_double(t), *size = api->from_double(h);
    void *result = time && size ? api->call(w->shared->step, time, size, NULL) : NULL;
    if (result) {
        long value = api->as_long(result);
        if (value >= fmi2OK && value <= fmi2Fatal) status = (fmi2Status)value;
        api->decref(result);
    }
    if (time) api->decref(time);
    if (size) api->decref(size);
    if (api->occurred()) log_exception(w, api);
    api->release(lock);
    if (status == fmi2Fatal) w->fatal_in_step = 1; /* pythonfmu's objects are all still there */
    return status;
}

/* Python takes the pending inputs itself at the start of the step. */
EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior)
{
    typedef fmi2Status (*F)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    BEGIN(c); CORE(fmi2DoStep, F);
    if (!core_fmi2DoStep) MISSING(fmi2DoStep);
    if (linear_step(w, t, h) || signal_step(w, t, h)) {
        w->c_steps++;
        w->last_successful = t + h;
        return fmi2OK;
    }
    bring_python_up_to_date(w);
    w->python_entries++;
    const CPython *api = w->shared && w->shared->step ? cpython() : NULL;
    fmi2Status raw = api ? direct_step(w, api, t, h) : core_fmi2DoStep(INNER, t, h, noSetPrior);
    /* the core's step statuses: the end of a step that went well, else its start */
    if (raw == fmi2OK) w->last_successful = t + h;
    if (raw == fmi2Discard) { w->last_successful = t; w->wants_to_terminate = 1; }
    if (api) w->direct_steps++;
    fmi2Status status = checked(w, raw);
    if (status >= fmi2Error) stop_serving(w);
    return status;
}

/* The step statuses: kept here once a step went past the core, else the core's. */
#define STEP_STATUS(name, ctype, asked, value) \
    EXPORT fmi2Status name(fmi2Component c, const fmi2StatusKind s, ctype *v) { \
        typedef fmi2Status (*F)(fmi2Component, const fmi2StatusKind, ctype *); \
        BEGIN(c); \
        if ((w->direct_steps || w->c_steps) && s == (asked) && v) { *v = (ctype)(value); return fmi2OK; } \
        CORE(name, F); \
        if (!core_##name) MISSING(name); \
        w->python_entries++; \
        return checked(w, core_##name(INNER, s, v)); }
STEP_STATUS(fmi2GetRealStatus, fmi2Real, fmi2LastSuccessfulTime, w->last_successful)
STEP_STATUS(fmi2GetBooleanStatus, fmi2Boolean, fmi2Terminated, w->wants_to_terminate)

/* The rest of a get or set that Python answers: pending inputs first, then the call. */
#define TO_PYTHON(name, F, args) \
    CORE(name, F); \
    if (!core_##name) MISSING(name); \
    fmi2Status handed = flush_inputs(w); \
    if (handed >= fmi2Error) return handed; \
    w->python_entries++; \
    return checked(w, core_##name args)

/* Get: outputs from the buffer; anything else from Python, after the pending inputs. */
#define GET(name, ctype, type, value) \
    EXPORT fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, ctype v[]) { \
        typedef fmi2Status (*F)(fmi2Component, const fmi2ValueReference[], size_t, ctype[]); \
        BEGIN(c); \
        if (can_serve(w, vr, n, type)) { \
            for (size_t i = 0; i < n; i++) v[i] = (ctype)value(w->shared, vr[i]); \
            return fmi2OK; \
        } \
        TO_PYTHON(name, F, (INNER, vr, n, v)); }

/* Set: inputs into the buffer while the unit accepts them; anything else to Python. */
#define SET(name, ctype, type, field) \
    EXPORT fmi2Status name(fmi2Component c, const fmi2ValueReference vr[], size_t n, const ctype v[]) { \
        typedef fmi2Status (*F)(fmi2Component, const fmi2ValueReference[], size_t, const ctype[]); \
        BEGIN(c); \
        if (can_accept(w, vr, n, type)) { \
            for (size_t i = 0; i < n; i++) w->shared->field[vr[i]] = v[i]; \
            mark_set(w->shared, vr, n); \
            return fmi2OK; \
        } \
        TO_PYTHON(name, F, (INNER, vr, n, v)); }

/* The served value of a Real output: published, or computed from its input. */
static double real_output(const Shared *s, fmi2ValueReference vr)
{
    if (s->kind[vr] != KIND(ROLE_AFFINE, TYPE_REAL)) return s->real[vr];
    return s->base[vr] + s->gain[vr] * (s->real[s->source[vr]] - s->reference[vr]);
}
#define REAL_OUTPUT(s, vr) real_output(s, vr)

GET(fmi2GetReal, fmi2Real, TYPE_REAL, REAL_OUTPUT)
#define INTEGER_OUTPUT(s, vr) ((s)->integer[vr])
GET(fmi2GetInteger, fmi2Integer, TYPE_INTEGER, INTEGER_OUTPUT)
GET(fmi2GetBoolean, fmi2Boolean, TYPE_BOOLEAN, INTEGER_OUTPUT)
SET(fmi2SetReal, fmi2Real, TYPE_REAL, real)
SET(fmi2SetInteger, fmi2Integer, TYPE_INTEGER, integer)
SET(fmi2SetBoolean, fmi2Boolean, TYPE_BOOLEAN, integer)
