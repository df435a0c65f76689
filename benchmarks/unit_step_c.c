/*
 * The per-step cost of a unit's FMI 2.0 and FMI 3.0 builds called from C, in one process: no
 * argument conversion of a Python host, only what the FMUs themselves do.  One step is the
 * step call and one get of the given Float64 (Real) outputs.  Prints nanoseconds per step of
 * each build (best of ROUNDS interleaved rounds of STEPS steps) and their ratio.
 *
 * usage: unit_step_c FMI2_BINARY FMI2_RESOURCES FMI3_BINARY FMI3_RESOURCES TOKEN STEP STEPS ROUNDS VR...
 * (compiled and run by benchmarks/fmi3_unit_step.py --c)
 */
#define _POSIX_C_SOURCE 199309L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fmi2Functions.h"
#include "fmi3FunctionTypes.h"

static void log_fmi2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                 fmi2String message, ...) { (void)env; (void)name; (void)status; (void)category; (void)message; }
static void log_fmi3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{ (void)env; (void)status; (void)category; (void)message; }

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

#define LOAD(library, name) name##TYPE *name = (name##TYPE *)dlsym(library, #name); \
    if (!name) { fprintf(stderr, "no %s\n", #name); return 1; }

int main(int argc, char *argv[])
{
    if (argc < 10) { fprintf(stderr, "usage: see the source\n"); return 2; }
    void *two = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL), *three = dlopen(argv[3], RTLD_NOW | RTLD_LOCAL);
    if (!two || !three) { fprintf(stderr, "%s\n", dlerror()); return 1; }
    LOAD(two, fmi2Instantiate) LOAD(two, fmi2SetupExperiment) LOAD(two, fmi2EnterInitializationMode)
    LOAD(two, fmi2ExitInitializationMode) LOAD(two, fmi2DoStep) LOAD(two, fmi2GetReal)
    LOAD(three, fmi3InstantiateCoSimulation) LOAD(three, fmi3EnterInitializationMode)
    LOAD(three, fmi3ExitInitializationMode) LOAD(three, fmi3DoStep) LOAD(three, fmi3GetFloat64)
    double h = atof(argv[6]);
    long steps = atol(argv[7]), rounds = atol(argv[8]);
    size_t n = (size_t)(argc - 9);
    unsigned int vr[64];
    double values[64];
    for (size_t i = 0; i < n && i < 64; i++) vr[i] = (unsigned int)atoi(argv[9 + i]);
    char uri[4200];
    snprintf(uri, sizeof uri, "file://%s", argv[2]);
    fmi2CallbackFunctions callbacks = {log_fmi2, calloc, free, NULL, NULL};
    fmi2Component c2 = fmi2Instantiate("two", fmi2CoSimulation, argv[5], uri, &callbacks, fmi2False, fmi2False);
    fmi3Instance c3 = fmi3InstantiateCoSimulation("three", argv[5], argv[4], fmi3False, fmi3False, fmi3False,
                                                  fmi3False, NULL, 0, NULL, log_fmi3, NULL);
    if (!c2 || !c3) { fprintf(stderr, "instantiation failed\n"); return 1; }
    fmi2SetupExperiment(c2, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(c2);
    fmi2ExitInitializationMode(c2);
    fmi3EnterInitializationMode(c3, fmi3False, 0.0, 0.0, fmi3False, 0.0);
    fmi3ExitInitializationMode(c3);
    double best2 = 1e300, best3 = 1e300;
    long k2 = 0, k3 = 0;
    for (long r = 0; r < rounds; r++) {
        double start = now();
        for (long k = 0; k < steps; k++, k2++) {
            if (fmi2DoStep(c2, k2 * h, h, fmi2True) != fmi2OK || fmi2GetReal(c2, vr, n, values) != fmi2OK) return 1;
        }
        double spent = now() - start;
        if (spent < best2) best2 = spent;
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        start = now();
        for (long k = 0; k < steps; k++, k3++) {
            if (fmi3DoStep(c3, k3 * h, h, fmi3True, &event, &terminate, &early, &last) != fmi3OK
                || fmi3GetFloat64(c3, vr, n, values, n) != fmi3OK) return 1;
        }
        spent = now() - start;
        if (spent < best3) best3 = spent;
    }
    printf("%.1f %.1f %.3f\n", best2 / steps * 1e9, best3 / steps * 1e9, best3 / best2);
    return 0;
}
