/*
 * A minimal FMI 3.0 Co-Simulation host in C (no Python in the process): loads an FMU's
 * binary, runs it from 0 to STOP in steps of STEP and prints, at every communication
 * point, the time and the Float64 variables of the given value references (%.17g).
 *
 * usage: fmi3_host BINARY RESOURCES TOKEN STOP STEP VR...
 * Exit status: 0 if every call returned fmi3OK, 1 otherwise (the call is named on stderr).
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi3FunctionTypes.h"

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env;
    fprintf(stderr, "[%d] %s: %s\n", (int)status, category, message);
}

#define LOAD(name) name##TYPE *name = (name##TYPE *)dlsym(library, #name); \
    if (!name) { fprintf(stderr, "no %s\n", #name); return 1; }
#define CHECK(call) if ((call) != fmi3OK) { fprintf(stderr, "%s failed\n", #call); return 1; }

int main(int argc, char *argv[])
{
    if (argc < 7) { fprintf(stderr, "usage: fmi3_host BINARY RESOURCES TOKEN STOP STEP VR...\n"); return 2; }
    void *library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) { fprintf(stderr, "%s\n", dlerror()); return 1; }
    LOAD(fmi3InstantiateCoSimulation) LOAD(fmi3EnterInitializationMode) LOAD(fmi3ExitInitializationMode)
    LOAD(fmi3DoStep) LOAD(fmi3GetFloat64) LOAD(fmi3Terminate) LOAD(fmi3FreeInstance)
    double stop = atof(argv[4]), h = atof(argv[5]);
    size_t n = (size_t)(argc - 6);
    fmi3ValueReference vr[64];
    fmi3Float64 values[64];
    for (size_t i = 0; i < n && i < 64; i++) vr[i] = (fmi3ValueReference)atoi(argv[6 + i]);
    fmi3Instance instance = fmi3InstantiateCoSimulation("host", argv[3], argv[2], fmi3False, fmi3False,
                                                        fmi3False, fmi3False, NULL, 0, NULL, log_message, NULL);
    if (!instance) { fprintf(stderr, "fmi3InstantiateCoSimulation failed\n"); return 1; }
    CHECK(fmi3EnterInitializationMode(instance, fmi3False, 0.0, 0.0, fmi3True, stop))
    CHECK(fmi3ExitInitializationMode(instance))
    long steps = (long)(stop / h + 0.5);
    for (long k = 0; k <= steps; k++) {
        double t = k * h;
        CHECK(fmi3GetFloat64(instance, vr, n, values, n))
        printf("%.17g", t);
        for (size_t i = 0; i < n; i++) printf(",%.17g", values[i]);
        printf("\n");
        if (k == steps) break;
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        CHECK(fmi3DoStep(instance, t, (k + 1) * h - t, fmi3True, &event, &terminate, &early, &last))
        if (terminate) break;
    }
    CHECK(fmi3Terminate(instance))
    fmi3FreeInstance(instance);
    return 0;
}
