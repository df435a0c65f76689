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
 * linear unit's fmi2DoStep is computed without Python, and so is a generator's
 * whose profile the front end knows (fast_steps.c, compiled into the same
 * library).  FMU_COURSE_PURE_PYTHONFMU=1 in the environment at fmi2Instantiate
 * turns this off for that instance.  The structs shared with Python are those of
 * layouts.h, generated from the runtime's ctypes declarations; the sizes and
 * offsets they have here are exported (fmu_course_layout) for Python to check.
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

#include "fast_steps.h" /* and layouts.h: the structs shared with Python */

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
 * The buffer one instance shares with its Python object is ``Shared`` of layouts.h
 * (generated from fmus/runtime/frontend_layout.py, which exchange.py reads).
 * ``kind[vr]`` says what C may do with a value reference (gets of outputs, inputs
 * and parameters are served, sets only of inputs): a role (low three bits) and a
 * type (next two bits).  An output that depends directly on an input is either
 * left to Python while that input is pending (ROLE_FEEDTHROUGH) or, where the unit
 * publishes it as an affine function of one input, ``base + gain * (input -
 * reference)``, computed here (ROLE_AFFINE) with the same three operations as the
 * unit's Python.  Python fills ``kind`` when it attaches, publishes every output
 * into ``real``/``integer`` and raises ``serving`` when the published values are
 * current, and raises ``accepting`` while inputs may be set.  C clears both flags
 * on every call that changes the mode (set-up, reset, terminate, a failed step),
 * so those calls and everything after them go to Python until it raises them again. */
#define KIND(role, type) ((unsigned char)((role) | ((type) << 3)))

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

/* 1 if w is a live instance (not freed): any call on a freed one is refused without touching it. */
static int is_live(const Wrapper *w)
{
    const Wrapper *p;
    lock_live();
    for (p = live; p && p != w; p = p->next) {}
    unlock_live();
    return p != NULL;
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

#define BEGIN(c) Wrapper *w = (Wrapper *)(c); if (!w || !is_live(w)) return fmi2Error; \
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

/* Release C's references to the unit's step and the fast steps' callables (takes the
 * interpreter lock). */
static void drop_step(Shared *s)
{
    void **slots[1 + FAST_STEP_CALLABLES];
    int n = 0, held = 0;
    if (s) {
        slots[n++] = &s->step;
        n += fast_step_callables(s, slots + n);
    }
    for (int i = 0; i < n; i++) held |= *slots[i] != NULL;
    const CPython *api = held ? cpython() : NULL;
    if (api) {
        PyLockState lock = api->ensure();
        for (int i = 0; i < n; i++)
            if (*slots[i]) api->decref(*slots[i]);
        api->release(lock);
    }
    for (int i = 0; i < n; i++) *slots[i] = NULL;
}

int python_available(void) { return cpython() != NULL; }

static void log_exception(Wrapper *w, const CPython *api);

int call_python(Wrapper *w, void *callable, const double *argument, long *result, int report)
{
    const CPython *api = cpython();
    if (!api) return 0;
    w->python_entries++;
    PyLockState lock = api->ensure();
    void *number = argument ? api->from_double(*argument) : NULL;
    void *returned = NULL;
    if (!argument) returned = api->call(callable, NULL);
    else if (number) returned = api->call(callable, number, NULL);
    if (returned) {
        if (result) *result = api->as_long(returned);
        api->decref(returned);
    }
    if (number) api->decref(number);
    if (api->occurred()) {
        if (report) log_exception(w, api);
        else api->clear();
    }
    api->release(lock);
    return returned != NULL;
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
    clear_fast_steps(s);
    memset(s->kind, 0, (size_t)size);
    memset(s->dirty, 0, (size_t)size);
    return s;
}

/* How many calls of this instance entered Python (the core) so far. */
EXPORT unsigned long fmu_course_python_entries(fmi2Component c)
{
    return c ? ((Wrapper *)c)->python_entries : 0;
}

/* The buffer instance ``c`` shares with its Python object (NULL: none); for the FMI 3
 * interface compiled into the same library (fmi3_frontend.c). */
Shared *front_end_shared(fmi2Component c)
{
    Wrapper *w = (Wrapper *)c;
    return w && is_live(w) ? w->shared : NULL;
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

/* The sizes, offsets and constants of the shared structs as compiled here, by name (the
 * runtime attaches only if they are its own: fmus/runtime/frontend_layout.py). */
EXPORT const LayoutEntry *fmu_course_layout(void)
{
    static const LayoutEntry table[] = LAYOUT_TABLE;
    return table;
}

/* The mode changes: every value goes to Python until the unit raises the flags again. */
static void stop_serving(Wrapper *w)
{
    if (w->shared)
    {
        w->shared->serving = w->shared->accepting = 0;
        stop_fast_steps(w->shared);
    }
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

/* Before any call that Python answers (other than fmi2DoStep, which takes them
 * itself): hand the inputs set here over through the core's own set functions. */
static fmi2Status flush_inputs(Wrapper *w)
{
    typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
    typedef fmi2Status (*SetInteger)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[]);
    Shared *s = w->shared;
    fmi2Status worst = fmi2OK;
    catch_up(w, s);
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
/* The FMU state calls: a NULL state or pointer is refused here (pythonfmu would pass NULL to
 * Python: fmi2Fatal, and the instance lost), freeing a NULL state does nothing. */
#define REFUSE(cond, text) if (cond) { host_log(w, fmi2Error, text); return fmi2Error; }
#define STATE_CALL(name, params, args, check) FORWARD_AFTER(name, params, args, check; \
    fmi2Status handed = flush_inputs(w); if (handed >= fmi2Error) return handed)
STATE_CALL(fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate *s), (INNER, s),
    REFUSE(!s, "fmi2GetFMUstate: the FMUstate pointer is NULL"))
STATE_CALL(fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate s), (INNER, s),
    REFUSE(!s, "fmi2SetFMUstate: the FMUstate is NULL: pass one from fmi2GetFMUstate or "
               "fmi2DeSerializeFMUstate"))
STATE_CALL(fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate *s), (INNER, s),
    if (!s || !*s) return fmi2OK)
STATE_CALL(fmi2SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate s, size_t *size), (INNER, s, size),
    REFUSE(!s || !size, "fmi2SerializedFMUstateSize: the FMUstate or the size pointer is NULL"))
STATE_CALL(fmi2SerializeFMUstate, (fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t size), (INNER, s, b, size),
    REFUSE(!s || (!b && size), "fmi2SerializeFMUstate: the FMUstate or the buffer is NULL"))

/* A buffer that is not a state this unit serialized: the unit's ``_fmu_state_from_bytes``
 * returns {REFUSED_STATE: message} instead of raising (fmi2Fatal); refused here with it. */
#define REFUSED_STATE "fmu_course_refused_state"
static int refused_state(Wrapper *w, fmi2FMUstate state)
{
    const CPython *api = cpython();
    static void *(*item)(void *, const char *) = NULL;
    if (!api || !state) return 0;
    if (!item) item = (void *(*)(void *, const char *))dlsym(RTLD_DEFAULT, "PyDict_GetItemString");
    if (!item) return 0;
    PyLockState lock = api->ensure();
    void *message = item(state, REFUSED_STATE); /* borrowed; NULL if absent or not a dict */
    if (message) {
        const char *text = api->utf8(message);
        host_log(w, fmi2Error, text ? text : "fmi2DeSerializeFMUstate: not an FMU state of this unit");
        if (api->occurred()) api->clear();
        api->decref(state);
    }
    api->release(lock);
    return message != NULL;
}

EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t size, fmi2FMUstate *s)
{
    typedef fmi2Status (*F)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
    BEGIN(c); CORE(fmi2DeSerializeFMUstate, F);
    if (!core_fmi2DeSerializeFMUstate) MISSING(fmi2DeSerializeFMUstate);
    REFUSE(!s || (!b && size), "fmi2DeSerializeFMUstate: the buffer or the FMUstate pointer is NULL");
    fmi2Status handed = flush_inputs(w);
    if (handed >= fmi2Error) return handed;
    w->python_entries++;
    fmi2FMUstate state = NULL;
    fmi2Status status = checked(w, core_fmi2DeSerializeFMUstate(INNER, b ? b : (const fmi2Byte *)"", size, &state));
    if (status < fmi2Error && refused_state(w, state)) return fmi2Error;
    *s = state;
    return status;
}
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
    if (w->shared) {
        w->shared->accepting = 0;
        stop_fast_steps(w->shared);
    }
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
    if (fast_step(w, w->shared, t, h)) {
        w->c_steps++;
        w->last_successful = t + h;
        return fmi2OK;
    }
    catch_up(w, w->shared);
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
