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
 *     then left allocated instead: a small leak, no crash of the host.
 *  4. Exit.  pythonfmu releases a static interpreter state twice at process
 *     exit (a use after free).  An atexit handler registered after the core is
 *     loaded releases it once, before the two faulty releases run.
 *  5. Freeing twice.  A second fmi2FreeInstance of an instance (a host error)
 *     would free it again (a crash); live instances are listed, so it does nothing.
 *
 * And a host that has no libpython loaded (a C or C++ tool) gets one: when the
 * core cannot be loaded for undefined symbols, the library named by the
 * environment variable PYTHONFMU_LIBPYTHON, else the libpython of the Python
 * that built the FMU (by path, then by name), is loaded globally first.
 */

#define _GNU_SOURCE
#include <dlfcn.h>
#include <libgen.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* One instance: the core's component, the host's callbacks and ours. */
typedef struct Wrapper {
    fmi2Component inner;
    fmi2CallbackFunctions host;
    fmi2CallbackFunctions own;
    fmi2Status worst;       /* worst status logged since the current call began */
    int fatal;              /* the core returned fmi2Fatal once */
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
    w->inner = core_fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, &w->own,
                                    visible, 1 /* the core always logs, to us */);
    if (!w->inner) {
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
    if (w->fatal) return; /* the core already released its objects: freeing again would crash */
    CORE(fmi2FreeInstance, F);
    if (core_fmi2FreeInstance) core_fmi2FreeInstance(w->inner);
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

/* Forward a call whose first argument is the component, and check its status. */
#define FORWARD(name, params, args) \
    EXPORT fmi2Status name params { \
        typedef fmi2Status (*F) params; BEGIN(c); CORE(name, F); \
        if (!core_##name) MISSING(name); \
        return checked(w, core_##name args); }

#define INNER w->inner
FORWARD(fmi2SetupExperiment, (fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd, fmi2Real stop),
        (INNER, td, tol, start, sd, stop))
FORWARD(fmi2EnterInitializationMode, (fmi2Component c), (INNER))
FORWARD(fmi2ExitInitializationMode, (fmi2Component c), (INNER))
FORWARD(fmi2Terminate, (fmi2Component c), (INNER))
FORWARD(fmi2Reset, (fmi2Component c), (INNER))
FORWARD(fmi2GetReal, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]), (INNER, vr, n, v))
FORWARD(fmi2GetInteger, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]), (INNER, vr, n, v))
FORWARD(fmi2GetBoolean, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]), (INNER, vr, n, v))
FORWARD(fmi2GetString, (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]), (INNER, vr, n, v))
FORWARD(fmi2SetReal, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]), (INNER, vr, n, v))
FORWARD(fmi2SetInteger, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]), (INNER, vr, n, v))
FORWARD(fmi2SetBoolean, (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]), (INNER, vr, n, v))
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
FORWARD(fmi2DoStep, (fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior), (INNER, t, h, noSetPrior))
FORWARD(fmi2CancelStep, (fmi2Component c), (INNER))
FORWARD(fmi2GetStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Status *v), (INNER, s, v))
FORWARD(fmi2GetRealStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Real *v), (INNER, s, v))
FORWARD(fmi2GetIntegerStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Integer *v), (INNER, s, v))
FORWARD(fmi2GetBooleanStatus, (fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v), (INNER, s, v))
FORWARD(fmi2GetStringStatus, (fmi2Component c, const fmi2StatusKind s, fmi2String *v), (INNER, s, v))
