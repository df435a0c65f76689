/* The FMI 1.0 Co-Simulation C interface, declared from the FMI 1.0 standard's type
 * definitions, for the conformance suite's FMI 1.0 test FMUs.  Every function of an
 * FMI 1.0 library carries the model identifier as a prefix (lag1_fmiDoStep):
 * FMI1_FUNCTION(fmiDoStep) names it, from -DMODEL_IDENTIFIER=lag1. */
#ifndef CFMU_FMI1_API_H
#define CFMU_FMI1_API_H

#include <stddef.h>

#define FMI1_EXPORT __attribute__((visibility("default")))
#define FMI1_PASTE(a, b) a##b
#define FMI1_JOIN(a, b) FMI1_PASTE(a, b)
#define FMI1_FUNCTION(name) FMI1_JOIN(MODEL_IDENTIFIER, FMI1_PASTE(_, name))

typedef void *fmiComponent;
typedef unsigned int fmiValueReference;
typedef double fmiReal;
typedef int fmiInteger;
typedef char fmiBoolean;
typedef const char *fmiString;

#define fmiTrue 1
#define fmiFalse 0

typedef enum { fmiOK, fmiWarning, fmiDiscard, fmiError, fmiFatal, fmiPending } fmiStatus;
typedef enum { fmiDoStepStatus, fmiPendingStatus, fmiLastSuccessfulTime } fmiStatusKind;

typedef void (*fmiCallbackLogger)(fmiComponent, fmiString, fmiStatus, fmiString, fmiString, ...);
typedef void *(*fmiCallbackAllocateMemory)(size_t, size_t);
typedef void (*fmiCallbackFreeMemory)(void *);
typedef void (*fmiStepFinished)(fmiComponent, fmiStatus);

typedef struct {
    fmiCallbackLogger logger;
    fmiCallbackAllocateMemory allocateMemory;
    fmiCallbackFreeMemory freeMemory;
    fmiStepFinished stepFinished;
} fmiCallbackFunctions;

#endif
