/*
 * FMI 3.0 Co-Simulation interface of a unit, over its FMI 2.0 front end (Linux).
 *
 * The FMI 3 build of a unit carries the same library as the FMI 2 build
 * (fmi2_frontend.c, fast_steps.c: the corrections of pythonfmu, the get/set
 * buffers and the steps made in C) with this file compiled into it.  Each FMI 3
 * call is checked here against the FMI 3.0 state machine and the unit's
 * variables (unit3.h, generated from the unit's UnitSpec), then made as the
 * FMI 2 call of the same library, so both builds run the one runtime the same way.
 *
 * What FMI 3 adds is done here:
 *  - Event Mode (eventModeUsed): a generator announces its next breakpoint (the
 *    output EVENT_TIME_VR) as nextEventTime, and a step that reaches it says
 *    eventHandlingNeeded;
 *  - early return (earlyReturnAllowed, RETURNS_EARLY): the unit's step stops at
 *    an event it locates (Shared.return_early), and fmi3DoStep returns early at
 *    that time, the time the unit reached;
 *  - terminateSimulation: a step the unit refused with fmi2Discard (the end of
 *    the run, its message logged) is terminateSimulation at the step's start;
 *  - every function this unit does not need returns fmi3Error with a message.
 */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "layouts.h" /* Shared: generated from fmus/runtime/frontend_layout.py */
#include "unit3.h"   /* the unit's variables: generated from its UnitSpec */

/* Of fmi2_frontend.c: the buffer one FMI 2 instance shares with Python (NULL: none). */
Shared *front_end_shared(fmi2Component component);

typedef enum { INSTANTIATED, INITIALIZATION_MODE, STEP_MODE, EVENT_MODE, TERMINATED } Mode;
static const char *const MODE_NAME[] = {"Instantiated", "Initialization Mode", "Step Mode",
                                        "Event Mode", "Terminated"};
/* The modes as bits, for the modes a call is allowed in. */
#define IN(mode) (1u << (mode))
#define ANY_MODE (IN(INSTANTIATED) | IN(INITIALIZATION_MODE) | IN(STEP_MODE) | IN(EVENT_MODE) | IN(TERMINATED))

typedef struct {
    fmi2Component inner;            /* the FMI 2 instance of the same library */
    Mode mode;
    fmi3Boolean event_mode_used;
    fmi3Boolean early_return_allowed;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
    char name[256];
} Instance;

/* An FMU state: the FMI 2 instance's and the mode it was taken in. */
typedef struct {
    fmi2FMUstate inner;
    Mode mode;
} State;

/* A serialized state: SERIAL_MAGIC, the mode as 4 bytes, then the FMI 2 instance's. */
#define SERIAL_MAGIC "fmc3"
#define SERIAL_HEADER 8

/* -- messages ----------------------------------------------------------------------- */
static void say(const Instance *inst, fmi3Status status, const char *format, ...)
{
    char text[2048];
    va_list args;
    if (!inst->log) return;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    inst->log(inst->environment, status, status >= fmi3Error ? "logStatusError" : "logAll", text);
}

/* The FMI 2 names in the runtime's messages, as the FMI 3 calls a host made. */
static const char *const RENAMED[][2] = {
    {"fmi2SetupExperiment", "fmi3EnterInitializationMode"},
    {"fmi2EnterInitializationMode", "fmi3EnterInitializationMode"},
    {"fmi2ExitInitializationMode", "fmi3ExitInitializationMode"},
    {"fmi2DoStep", "fmi3DoStep"}, {"fmi2Terminate", "fmi3Terminate"}, {"fmi2Reset", "fmi3Reset"},
    {"fmi2GetReal", "fmi3GetFloat64"}, {"fmi2SetReal", "fmi3SetFloat64"},
    {"fmi2GetInteger", "fmi3GetInt32"}, {"fmi2SetInteger", "fmi3SetInt32"},
    {"fmi2GetBoolean", "fmi3GetBoolean"}, {"fmi2SetBoolean", "fmi3SetBoolean"},
    {"fmi2GetString", "fmi3GetString"}, {"fmi2SetString", "fmi3SetString"},
    {"fmi2GetFMUstate", "fmi3GetFMUState"}, {"fmi2SetFMUstate", "fmi3SetFMUState"},
    {"fmi2FreeFMUstate", "fmi3FreeFMUState"}, {"fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"},
    {"fmi2SerializeFMUstate", "fmi3SerializeFMUState"}, {"fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"},
};

static void rename_calls(char *out, size_t size, const char *text)
{
    size_t j = 0;
    while (*text && j + 1 < size) {
        size_t k, n = sizeof RENAMED / sizeof *RENAMED;
        for (k = 0; k < n; k++)
            if (strncmp(text, RENAMED[k][0], strlen(RENAMED[k][0])) == 0) break;
        if (k < n) {
            int written = snprintf(out + j, size - j, "%s", RENAMED[k][1]);
            j = written < 0 ? j : (j + (size_t)written < size ? j + (size_t)written : size - 1);
            text += strlen(RENAMED[k][0]);
        } else {
            out[j++] = *text++;
        }
    }
    out[j] = '\0';
}

/* The FMI 2 instance's logger: its messages (a printf format, see fmi2_frontend.c) to the host. */
static void forward_log(fmi2ComponentEnvironment environment, fmi2String instance, fmi2Status status,
                        fmi2String category, fmi2String message, ...)
{
    Instance *inst = (Instance *)environment;
    char text[8192], renamed[8192];
    va_list args;
    (void)instance;
    if (!inst || !inst->log) return;
    va_start(args, message);
    vsnprintf(text, sizeof text, message ? message : "", args);
    va_end(args);
    rename_calls(renamed, sizeof renamed, text);
    inst->log(inst->environment, status > fmi2Fatal ? fmi3Error : (fmi3Status)status,
              category ? category : "logAll", renamed);
}

static void *allocate(size_t n, size_t size) { return calloc(n, size); }

/* The status of an FMI 2 call as FMI 3 names it (fmi2Pending does not occur: no asynchronous step). */
static fmi3Status status3(fmi2Status status)
{
    return status > fmi2Fatal ? fmi3Error : (fmi3Status)status;
}

/* -- checks --------------------------------------------------------------------------- */
#define BEGIN(allowed, call, when) \
    Instance *inst = (Instance *)instance; \
    if (!inst) return fmi3Error; \
    if (!(IN(inst->mode) & (allowed))) { \
        say(inst, fmi3Error, call " is not allowed in %s: call it " when, MODE_NAME[inst->mode]); \
        return fmi3Error; \
    }

static const char *type_name(char code)
{
    switch (code) {
    case 'R': return "Float64";
    case 'I': return "Int32";
    case 'B': return "Boolean";
    case 'S': return "String";
    default: return "unknown";
    }
}

/* 1 if every value reference is a variable of type ``code``, one value each; else logs why. */
static int typed(const Instance *inst, const char *call, const fmi3ValueReference vr[], size_t n,
                 size_t n_values, char code)
{
    if (n && !vr) { say(inst, fmi3Error, "%s: the value references are NULL", call); return 0; }
    if (n_values != n) {
        say(inst, fmi3Error, "%s: %zu values for %zu value references: every variable of %s is a "
            "scalar (one value each)", call, n_values, n, UNIT_NAME);
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= VARIABLE_COUNT) {
            say(inst, fmi3Error, "%s: value reference %u is not a variable of %s (its value references "
                "are 0 to %d)", call, (unsigned)vr[i], UNIT_NAME, VARIABLE_COUNT - 1);
            return 0;
        }
        if (VARIABLE_TYPE[vr[i]] != code) {
            say(inst, fmi3Error, "%s: %s (value reference %u) is a %s variable: use fmi3Get%s or "
                "fmi3Set%s", call, VARIABLE_NAME[vr[i]], (unsigned)vr[i],
                type_name(VARIABLE_TYPE[vr[i]]), type_name(VARIABLE_TYPE[vr[i]]),
                type_name(VARIABLE_TYPE[vr[i]]));
            return 0;
        }
    }
    return 1;
}

/* 1 if every variable may be set in the current mode; else logs why. */
static int settable(const Instance *inst, const char *call, const fmi3ValueReference vr[], size_t n)
{
    for (size_t i = 0; i < n; i++) {
        char causality = VARIABLE_CAUSALITY[vr[i]];
        const char *name = VARIABLE_NAME[vr[i]];
        if (causality != 'p' && causality != 'i') {
            say(inst, fmi3Error, "%s: %s is %s: only parameters and inputs can be set", call, name,
                causality == 't' ? "the independent variable" : "an output");
            return 0;
        }
        if (inst->mode == TERMINATED) {
            say(inst, fmi3Error, "%s: cannot set %s in Terminated: call fmi3Reset first", call, name);
            return 0;
        }
        if (causality == 'p' && inst->mode != INSTANTIATED && inst->mode != INITIALIZATION_MODE) {
            say(inst, fmi3Error, "%s: cannot set parameter %s in %s: parameters are fixed after "
                "fmi3ExitInitializationMode: set them before it, or call fmi3Reset first", call, name,
                MODE_NAME[inst->mode]);
            return 0;
        }
    }
    return 1;
}

/* A Float64 output of the FMI 2 instance (from the buffer: no Python entry while it serves). */
static double real_value(Instance *inst, int vr)
{
    fmi2ValueReference ref = (fmi2ValueReference)vr;
    fmi2Real value = NAN;
    if (vr < 0 || fmi2GetReal(inst->inner, &ref, 1, &value) > fmi2Warning) return NAN;
    return value;
}

/* Tell the unit's step whether to stop at an event it locates (again after a reset). */
static void offer_early_return(Instance *inst)
{
    Shared *shared = front_end_shared(inst->inner);
    if (shared) shared->return_early = RETURNS_EARLY && inst->early_return_allowed;
}

/* -- inquiry, instantiation ------------------------------------------------------------ */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible,
                                         fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)requiredIntermediateVariables; (void)intermediateUpdate;
    Instance *inst = (Instance *)calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    inst->environment = instanceEnvironment;
    inst->log = logMessage;
    inst->event_mode_used = eventModeUsed && HAS_EVENT_MODE;
    inst->early_return_allowed = earlyReturnAllowed;
    snprintf(inst->name, sizeof inst->name, "%s", instanceName ? instanceName : "");
    if (nRequiredIntermediateVariables) {
        say(inst, fmi3Error, "fmi3InstantiateCoSimulation: %s provides no intermediate update: "
            "pass no requiredIntermediateVariables", UNIT_NAME);
        free(inst);
        return NULL;
    }
    if (!resourcePath || !*resourcePath) {
        say(inst, fmi3Error, "fmi3InstantiateCoSimulation: no resourcePath: %s needs its resources "
            "folder (the runtime is there)", UNIT_NAME);
        free(inst);
        return NULL;
    }
    /* the FMI 2 instance takes a file URI of the resources folder */
    size_t size = strlen(resourcePath) + 16;
    char *location = (char *)malloc(size);
    if (!location) { free(inst); return NULL; }
    snprintf(location, size, "file://%s", resourcePath);
    fmi2CallbackFunctions callbacks = {forward_log, allocate, free, NULL, inst};
    inst->inner = fmi2Instantiate(inst->name, fmi2CoSimulation, instantiationToken, location, &callbacks,
                                  visible, loggingOn);
    free(location);
    if (!inst->inner) { free(inst); return NULL; }
    offer_early_return(inst);
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "fmi3InstantiateModelExchange: "
                   UNIT_NAME " is a Co-Simulation FMU only: use fmi3InstantiateCoSimulation");
    (void)instanceName;
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "fmi3InstantiateScheduledExecution: "
                   UNIT_NAME " is a Co-Simulation FMU only: use fmi3InstantiateCoSimulation");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    Instance *inst = (Instance *)instance;
    if (!inst) return;
    fmi2FreeInstance(inst->inner);
    free(inst);
}

/* The FMI 2 instance of an FMI 3 one: the front end's counters (fmu_course_python_entries, ...)
 * take it. */
__attribute__((visibility("default"))) void *fmu_course_fmi2_component(fmi3Instance instance)
{
    return instance ? ((Instance *)instance)->inner : NULL;
}

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    BEGIN(ANY_MODE, "fmi3SetDebugLogging", "");
    return status3(fmi2SetDebugLogging(inst->inner, loggingOn, nCategories, categories));
}

/* -- the state machine ------------------------------------------------------------------- */
fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    BEGIN(IN(INSTANTIATED), "fmi3EnterInitializationMode", "once after instantiation (or after fmi3Reset)");
    fmi3Status status = status3(fmi2SetupExperiment(inst->inner, toleranceDefined, tolerance, startTime,
                                                    stopTimeDefined, stopTime));
    if (status >= fmi3Error) return status;
    fmi3Status entered = status3(fmi2EnterInitializationMode(inst->inner));
    if (entered < fmi3Error) inst->mode = INITIALIZATION_MODE;
    return entered > status ? entered : status;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    BEGIN(IN(INITIALIZATION_MODE), "fmi3ExitInitializationMode", "after fmi3EnterInitializationMode");
    fmi3Status status = status3(fmi2ExitInitializationMode(inst->inner));
    if (status < fmi3Error) inst->mode = inst->event_mode_used ? EVENT_MODE : STEP_MODE;
    return status;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    BEGIN(IN(STEP_MODE), "fmi3EnterEventMode", "in Step Mode");
    if (!inst->event_mode_used) {
        say(inst, fmi3Error, "fmi3EnterEventMode: %s was instantiated with eventModeUsed = false%s",
            inst->name, HAS_EVENT_MODE ? ": instantiate it with eventModeUsed = true"
                                       : " (" UNIT_NAME " has no events: hasEventMode is false)");
        return fmi3Error;
    }
    inst->mode = EVENT_MODE;
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    BEGIN(IN(EVENT_MODE), "fmi3EnterStepMode", "in Event Mode");
    inst->mode = STEP_MODE;
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
{
    BEGIN(IN(EVENT_MODE), "fmi3UpdateDiscreteStates", "in Event Mode");
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged
        || !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime) {
        say(inst, fmi3Error, "fmi3UpdateDiscreteStates: an out-argument is NULL");
        return fmi3Error;
    }
    *discreteStatesNeedUpdate = *terminateSimulation = fmi3False;
    *nominalsOfContinuousStatesChanged = *valuesOfContinuousStatesChanged = fmi3False;
    double next = real_value(inst, EVENT_TIME_VR);
    *nextEventTimeDefined = isfinite(next) && next < DBL_MAX && next > real_value(inst, TIME_VR);
    *nextEventTime = *nextEventTimeDefined ? next : 0.0;
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    BEGIN(IN(STEP_MODE), "fmi3DoStep", "in Step Mode (after fmi3ExitInitializationMode, or "
          "fmi3EnterStepMode after an event)");
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        say(inst, fmi3Error, "fmi3DoStep: an out-argument is NULL");
        return fmi3Error;
    }
    double t = currentCommunicationPoint, end = t + communicationStepSize;
    /* the breakpoint ahead, known before the step (a generator: from the buffer) */
    double breakpoint = inst->event_mode_used ? real_value(inst, EVENT_TIME_VR) : NAN;
    *eventHandlingNeeded = *terminateSimulation = *earlyReturn = fmi3False;
    *lastSuccessfulTime = t;
    fmi2Status status = fmi2DoStep(inst->inner, t, communicationStepSize, noSetFMUStatePriorToCurrentPoint);
    if (status == fmi2Discard) { /* the unit ended the run (its message says why) at the step's start */
        *terminateSimulation = fmi3True;
        return fmi3OK;
    }
    if (status > fmi2Warning) return status3(status);
    *lastSuccessfulTime = end;
    Shared *shared = RETURNS_EARLY && inst->early_return_allowed ? front_end_shared(inst->inner) : NULL;
    if (shared && shared->located) { /* the unit's step ended at an event it located */
        double reached = real_value(inst, TIME_VR);
        if (reached < end) {
            *lastSuccessfulTime = reached;
            *earlyReturn = fmi3True;
        }
        *eventHandlingNeeded = inst->event_mode_used;
    }
    if (isfinite(breakpoint) && breakpoint < DBL_MAX
        && end >= breakpoint - 1e-12 * fmax(1.0, fabs(breakpoint)))
        *eventHandlingNeeded = fmi3True;
    return status3(status);
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    BEGIN(IN(STEP_MODE) | IN(EVENT_MODE), "fmi3Terminate", "in Step Mode or Event Mode");
    fmi3Status status = status3(fmi2Terminate(inst->inner));
    if (status < fmi3Error) inst->mode = TERMINATED;
    return status;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    BEGIN(ANY_MODE, "fmi3Reset", "");
    fmi3Status status = status3(fmi2Reset(inst->inner));
    if (status < fmi3Error) inst->mode = INSTANTIATED;
    offer_early_return(inst);
    return status;
}

/* -- values ----------------------------------------------------------------------------- */
#define GETTABLE (IN(INITIALIZATION_MODE) | IN(STEP_MODE) | IN(EVENT_MODE) | IN(TERMINATED))
#define SETTABLE (IN(INSTANTIATED) | IN(INITIALIZATION_MODE) | IN(STEP_MODE) | IN(EVENT_MODE) | IN(TERMINATED))
#define GET_WHEN "after fmi3EnterInitializationMode"

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          fmi3Float64 values[], size_t nValues)
{
    BEGIN(GETTABLE, "fmi3GetFloat64", GET_WHEN);
    if (!typed(inst, "fmi3GetFloat64", vr, n, nValues, 'R')) return fmi3Error;
    return status3(fmi2GetReal(inst->inner, vr, n, values));
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          const fmi3Float64 values[], size_t nValues)
{
    BEGIN(SETTABLE, "fmi3SetFloat64", "");
    if (!typed(inst, "fmi3SetFloat64", vr, n, nValues, 'R') || !settable(inst, "fmi3SetFloat64", vr, n))
        return fmi3Error;
    return status3(fmi2SetReal(inst->inner, vr, n, values));
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        fmi3Int32 values[], size_t nValues)
{
    BEGIN(GETTABLE, "fmi3GetInt32", GET_WHEN);
    if (!typed(inst, "fmi3GetInt32", vr, n, nValues, 'I')) return fmi3Error;
    return status3(fmi2GetInteger(inst->inner, vr, n, values));
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                        const fmi3Int32 values[], size_t nValues)
{
    BEGIN(SETTABLE, "fmi3SetInt32", "");
    if (!typed(inst, "fmi3SetInt32", vr, n, nValues, 'I') || !settable(inst, "fmi3SetInt32", vr, n))
        return fmi3Error;
    return status3(fmi2SetInteger(inst->inner, vr, n, values));
}

/* Booleans are bytes in FMI 3, ints in FMI 2: converted in blocks. */
#define BLOCK 64

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          fmi3Boolean values[], size_t nValues)
{
    BEGIN(GETTABLE, "fmi3GetBoolean", GET_WHEN);
    if (!typed(inst, "fmi3GetBoolean", vr, n, nValues, 'B')) return fmi3Error;
    fmi2Status worst = fmi2OK;
    for (size_t done = 0; done < n; done += BLOCK) {
        size_t k = n - done < BLOCK ? n - done : BLOCK;
        fmi2Boolean block[BLOCK];
        fmi2Status status = fmi2GetBoolean(inst->inner, vr + done, k, block);
        if (status > worst) worst = status;
        if (status > fmi2Warning) break;
        for (size_t i = 0; i < k; i++) values[done + i] = block[i] != 0;
    }
    return status3(worst);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                          const fmi3Boolean values[], size_t nValues)
{
    BEGIN(SETTABLE, "fmi3SetBoolean", "");
    if (!typed(inst, "fmi3SetBoolean", vr, n, nValues, 'B') || !settable(inst, "fmi3SetBoolean", vr, n))
        return fmi3Error;
    fmi2Status worst = fmi2OK;
    for (size_t done = 0; done < n; done += BLOCK) {
        size_t k = n - done < BLOCK ? n - done : BLOCK;
        fmi2Boolean block[BLOCK];
        for (size_t i = 0; i < k; i++) block[i] = values[done + i] ? fmi2True : fmi2False;
        fmi2Status status = fmi2SetBoolean(inst->inner, vr + done, k, block);
        if (status > worst) worst = status;
        if (status > fmi2Warning) break;
    }
    return status3(worst);
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                         fmi3String values[], size_t nValues)
{
    BEGIN(GETTABLE, "fmi3GetString", GET_WHEN);
    if (!typed(inst, "fmi3GetString", vr, n, nValues, 'S')) return fmi3Error;
    return status3(fmi2GetString(inst->inner, vr, n, values));
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                         const fmi3String values[], size_t nValues)
{
    BEGIN(SETTABLE, "fmi3SetString", "");
    if (!typed(inst, "fmi3SetString", vr, n, nValues, 'S') || !settable(inst, "fmi3SetString", vr, n))
        return fmi3Error;
    return status3(fmi2SetString(inst->inner, vr, n, values));
}

/* -- FMU state ----------------------------------------------------------------------------- */
#define STATE_MODES (IN(INITIALIZATION_MODE) | IN(STEP_MODE) | IN(EVENT_MODE) | IN(TERMINATED))

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    BEGIN(STATE_MODES, "fmi3GetFMUState", GET_WHEN);
    if (!FMUState) { say(inst, fmi3Error, "fmi3GetFMUState: the FMUState pointer is NULL"); return fmi3Error; }
    State *state = (State *)*FMUState;
    fmi2FMUstate taken = NULL;
    fmi3Status status = status3(fmi2GetFMUstate(inst->inner, &taken));
    if (status >= fmi3Error) return status;
    if (state) { /* a state of this instance, overwritten */
        fmi2FreeFMUstate(inst->inner, &state->inner);
    } else if (!(state = (State *)calloc(1, sizeof(State)))) {
        fmi2FreeFMUstate(inst->inner, &taken);
        say(inst, fmi3Error, "fmi3GetFMUState: out of memory");
        return fmi3Error;
    }
    state->inner = taken;
    state->mode = inst->mode;
    *FMUState = state;
    return status;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    BEGIN(STATE_MODES, "fmi3SetFMUState", GET_WHEN);
    State *state = (State *)FMUState;
    if (!state) {
        say(inst, fmi3Error, "fmi3SetFMUState: the FMUState is NULL: pass one from fmi3GetFMUState "
            "or fmi3DeserializeFMUState");
        return fmi3Error;
    }
    fmi3Status status = status3(fmi2SetFMUstate(inst->inner, state->inner));
    if (status < fmi3Error) inst->mode = state->mode;
    return status;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    BEGIN(ANY_MODE, "fmi3FreeFMUState", "");
    if (!FMUState || !*FMUState) return fmi3OK;
    State *state = (State *)*FMUState;
    fmi3Status status = status3(fmi2FreeFMUstate(inst->inner, &state->inner));
    free(state);
    *FMUState = NULL;
    return status;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    BEGIN(ANY_MODE, "fmi3SerializedFMUStateSize", "");
    if (!FMUState || !size) {
        say(inst, fmi3Error, "fmi3SerializedFMUStateSize: the FMUState or the size pointer is NULL");
        return fmi3Error;
    }
    size_t inner = 0;
    fmi3Status status = status3(fmi2SerializedFMUstateSize(inst->inner, ((State *)FMUState)->inner, &inner));
    *size = inner + SERIAL_HEADER;
    return status;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    BEGIN(ANY_MODE, "fmi3SerializeFMUState", "");
    if (!FMUState || !serializedState || size < SERIAL_HEADER) {
        say(inst, fmi3Error, "fmi3SerializeFMUState: the FMUState or the buffer is NULL, or the buffer is "
            "shorter than fmi3SerializedFMUStateSize says");
        return fmi3Error;
    }
    const State *state = (const State *)FMUState;
    int32_t mode = (int32_t)state->mode;
    memcpy(serializedState, SERIAL_MAGIC, 4);
    memcpy(serializedState + 4, &mode, 4);
    return status3(fmi2SerializeFMUstate(inst->inner, state->inner, (fmi2Byte *)serializedState + SERIAL_HEADER,
                                         size - SERIAL_HEADER));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    BEGIN(ANY_MODE, "fmi3DeserializeFMUState", "");
    int32_t mode = -1;
    if (!FMUState) { say(inst, fmi3Error, "fmi3DeserializeFMUState: the FMUState pointer is NULL"); return fmi3Error; }
    if (serializedState && size >= SERIAL_HEADER) memcpy(&mode, serializedState + 4, 4);
    if (!serializedState || size < SERIAL_HEADER || memcmp(serializedState, SERIAL_MAGIC, 4) != 0
        || mode < INITIALIZATION_MODE || mode > TERMINATED) {
        say(inst, fmi3Error, "fmi3DeserializeFMUState: the %zu bytes are not an FMU state serialized by "
            "the FMI 3 build of %s", serializedState ? size : (size_t)0, UNIT_NAME);
        return fmi3Error;
    }
    fmi2FMUstate inner = NULL;
    fmi3Status status = status3(fmi2DeSerializeFMUstate(inst->inner, (const fmi2Byte *)serializedState + SERIAL_HEADER,
                                                        size - SERIAL_HEADER, &inner));
    if (status >= fmi3Error) return status;
    State *state = (State *)calloc(1, sizeof(State));
    if (!state) { fmi2FreeFMUstate(inst->inner, &inner); return fmi3Error; }
    state->inner = inner;
    state->mode = (Mode)mode;
    *FMUState = state;
    return status;
}

/* -- what this unit does not need: fmi3Error with a message, never an abort ---------------- */
#define NOT_NEEDED(name, params, text) \
    fmi3Status name params { \
        Instance *inst = (Instance *)instance; \
        if (inst) say(inst, fmi3Error, #name ": " text); \
        return fmi3Error; }
#define NO_TYPE(name, type, params) NOT_NEEDED(name, params, UNIT_NAME " has no " type " variables " \
    "(its types are Float64, Int32, Boolean and String)")

#define GET_PARAMS(ctype) (fmi3Instance instance, const fmi3ValueReference vr[], size_t n, ctype values[], size_t nValues)
#define SET_PARAMS(ctype) (fmi3Instance instance, const fmi3ValueReference vr[], size_t n, const ctype values[], size_t nValues)
NO_TYPE(fmi3GetFloat32, "Float32", GET_PARAMS(fmi3Float32))
NO_TYPE(fmi3SetFloat32, "Float32", SET_PARAMS(fmi3Float32))
NO_TYPE(fmi3GetInt8, "Int8", GET_PARAMS(fmi3Int8))
NO_TYPE(fmi3SetInt8, "Int8", SET_PARAMS(fmi3Int8))
NO_TYPE(fmi3GetUInt8, "UInt8", GET_PARAMS(fmi3UInt8))
NO_TYPE(fmi3SetUInt8, "UInt8", SET_PARAMS(fmi3UInt8))
NO_TYPE(fmi3GetInt16, "Int16", GET_PARAMS(fmi3Int16))
NO_TYPE(fmi3SetInt16, "Int16", SET_PARAMS(fmi3Int16))
NO_TYPE(fmi3GetUInt16, "UInt16", GET_PARAMS(fmi3UInt16))
NO_TYPE(fmi3SetUInt16, "UInt16", SET_PARAMS(fmi3UInt16))
NO_TYPE(fmi3GetUInt32, "UInt32", GET_PARAMS(fmi3UInt32))
NO_TYPE(fmi3SetUInt32, "UInt32", SET_PARAMS(fmi3UInt32))
NO_TYPE(fmi3GetInt64, "Int64", GET_PARAMS(fmi3Int64))
NO_TYPE(fmi3SetInt64, "Int64", SET_PARAMS(fmi3Int64))
NO_TYPE(fmi3GetUInt64, "UInt64", GET_PARAMS(fmi3UInt64))
NO_TYPE(fmi3SetUInt64, "UInt64", SET_PARAMS(fmi3UInt64))
NO_TYPE(fmi3GetBinary, "Binary", (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                  size_t valueSizes[], fmi3Binary values[], size_t nValues))
NO_TYPE(fmi3SetBinary, "Binary", (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                  const size_t valueSizes[], const fmi3Binary values[], size_t nValues))
NO_TYPE(fmi3GetClock, "Clock", (fmi3Instance instance, const fmi3ValueReference vr[], size_t n, fmi3Clock values[]))
NO_TYPE(fmi3SetClock, "Clock", (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
                                const fmi3Clock values[]))
#define NO_CLOCKS "this unit has no clocks"
NOT_NEEDED(fmi3GetIntervalDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]), NO_CLOCKS)
NOT_NEEDED(fmi3GetIntervalFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]), NO_CLOCKS)
NOT_NEEDED(fmi3GetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           fmi3Float64 shifts[]), NO_CLOCKS)
NOT_NEEDED(fmi3GetShiftFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           fmi3UInt64 counters[], fmi3UInt64 resolutions[]), NO_CLOCKS)
NOT_NEEDED(fmi3SetIntervalDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           const fmi3Float64 intervals[]), NO_CLOCKS)
NOT_NEEDED(fmi3SetIntervalFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]), NO_CLOCKS)
NOT_NEEDED(fmi3SetShiftDecimal, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           const fmi3Float64 shifts[]), NO_CLOCKS)
NOT_NEEDED(fmi3SetShiftFraction, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]), NO_CLOCKS)
NOT_NEEDED(fmi3EvaluateDiscreteStates, (fmi3Instance instance), NO_CLOCKS)
NOT_NEEDED(fmi3ActivateModelPartition, (fmi3Instance instance, fmi3ValueReference clockReference,
           fmi3Float64 activationTime), "this is a Co-Simulation FMU, not Scheduled Execution")
#define DEPENDENCIES "the dependencies are those of the modelDescription.xml (ModelStructure)"
NOT_NEEDED(fmi3GetNumberOfVariableDependencies, (fmi3Instance instance, fmi3ValueReference valueReference,
           size_t *nDependencies), DEPENDENCIES)
NOT_NEEDED(fmi3GetVariableDependencies, (fmi3Instance instance, fmi3ValueReference dependent,
           size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
           size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[], size_t nDependencies),
           DEPENDENCIES)
#define NO_DERIVATIVES "this unit provides no partial derivatives (providesDirectionalDerivatives " \
    "and providesAdjointDerivatives are false)"
NOT_NEEDED(fmi3GetDirectionalDerivative, (fmi3Instance instance, const fmi3ValueReference unknowns[],
           size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
           size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity), NO_DERIVATIVES)
NOT_NEEDED(fmi3GetAdjointDerivative, (fmi3Instance instance, const fmi3ValueReference unknowns[],
           size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
           size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity), NO_DERIVATIVES)
NOT_NEEDED(fmi3GetOutputDerivatives, (fmi3Instance instance, const fmi3ValueReference vr[], size_t n,
           const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues),
           "this unit provides no output derivatives (maxOutputDerivativeOrder is 0)")
#define NO_CONFIGURATION "this unit has no structural parameters"
NOT_NEEDED(fmi3EnterConfigurationMode, (fmi3Instance instance), NO_CONFIGURATION)
NOT_NEEDED(fmi3ExitConfigurationMode, (fmi3Instance instance), NO_CONFIGURATION)
#define NOT_ME "this is a Co-Simulation FMU, not Model Exchange"
NOT_NEEDED(fmi3EnterContinuousTimeMode, (fmi3Instance instance), NOT_ME)
NOT_NEEDED(fmi3CompletedIntegratorStep, (fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
           fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation), NOT_ME)
NOT_NEEDED(fmi3SetTime, (fmi3Instance instance, fmi3Float64 time), NOT_ME)
NOT_NEEDED(fmi3SetContinuousStates, (fmi3Instance instance, const fmi3Float64 continuousStates[],
           size_t nContinuousStates), NOT_ME)
NOT_NEEDED(fmi3GetContinuousStateDerivatives, (fmi3Instance instance, fmi3Float64 derivatives[],
           size_t nContinuousStates), NOT_ME)
NOT_NEEDED(fmi3GetEventIndicators, (fmi3Instance instance, fmi3Float64 eventIndicators[],
           size_t nEventIndicators), NOT_ME)
NOT_NEEDED(fmi3GetContinuousStates, (fmi3Instance instance, fmi3Float64 continuousStates[],
           size_t nContinuousStates), NOT_ME)
NOT_NEEDED(fmi3GetNominalsOfContinuousStates, (fmi3Instance instance, fmi3Float64 nominals[],
           size_t nContinuousStates), NOT_ME)
NOT_NEEDED(fmi3GetNumberOfEventIndicators, (fmi3Instance instance, size_t *nEventIndicators), NOT_ME)
NOT_NEEDED(fmi3GetNumberOfContinuousStates, (fmi3Instance instance, size_t *nContinuousStates), NOT_ME)
