/* What a conformance-suite model provides to the generic FMI 3.0 CS front end
 * (framework.c).
 *
 * Values live in one array per FMI 3 type (Instance.data[T_FLOAT64] etc.,
 * read and written through the macros F64(m), I32(m), ...).  The model's
 * table of Variables, indexed by value reference, says for each variable its
 * type, the index of its first element in that type's array and its number of
 * elements: fixed (1 for a scalar) or the current value of a UInt64
 * structural parameter (arrays whose size is a structural parameter reserve
 * their capacity).  Value reference 0 is the independent variable time.
 * Hidden states are further elements of the arrays beyond the variables', so
 * FMU state save/restore is a copy of the arrays. */
#ifndef CFMU3_MODEL_H
#define CFMU3_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "fmi3Functions.h"

enum Type { T_FLOAT32, T_FLOAT64, T_INT8, T_UINT8, T_INT16, T_UINT16, T_INT32, T_UINT32, T_INT64,
            T_UINT64, T_BOOLEAN, T_STRING, T_BINARY, N_TYPES };

/* One Binary value: its bytes (owned by the instance) and their number. */
typedef struct {
    fmi3Byte *data;
    size_t size;
} Bytes;

typedef struct {
    int type;        /* enum Type */
    int first;       /* index of the first element in the type's array; TIME for time */
    int size;        /* number of elements, or the capacity when size_vr >= 0 */
    int size_vr;     /* value reference of the UInt64 structural parameter giving the size, or -1 */
    int structural;  /* 1: a structural parameter, settable only in Configuration Mode */
} Variable;

#define TIME (-1)
#define TIME_VARIABLE {T_FLOAT64, TIME, 1, -1, 0}
#define SCALAR(type, first) {type, first, 1, -1, 0}
#define ARRAY(type, first, n) {type, first, n, -1, 0}
#define SIZED(type, first, capacity, vr) {type, first, capacity, vr, 0}
#define STRUCTURAL(first) {T_UINT64, first, 1, -1, 1}

/* The FMI 3.0 CS states of an instance (Instance.mode). */
enum Mode { INSTANTIATED, CONFIGURATION, INITIALIZATION, EVENT, STEPPING, TERMINATED };

/* What a step reports; the framework presets end_time = t + h and the flags false. */
typedef struct {
    bool event_handling_needed;
    bool terminate;
    bool early_return;   /* only when Instance.early_return_allowed; set end_time */
    double end_time;     /* where the step stopped (lastSuccessfulTime) */
} StepResult;

/* What fmi3UpdateDiscreteStates reports (preset false). */
typedef struct {
    bool discrete_states_need_update;
    bool terminate;
    bool next_event_time_defined;
    double next_event_time;
} EventResult;

typedef struct Instance Instance;

typedef struct {
    int count[N_TYPES];          /* elements of each type's array */
    int n_vars;                  /* value references are 0 .. n_vars - 1 */
    const Variable *vars;        /* indexed by value reference */
    int can_get_and_set_state;   /* as declared in the modelDescription */
    /* NULL-terminated names of API functions that only log an error and return
     * fmi3Error (e.g. "fmi3GetInt32"); may be NULL. */
    const char *const *refused;
    /* Start values (at instantiation and fmi3Reset). */
    void (*start)(Instance *m);
    /* Initial state from parameters at fmi3ExitInitializationMode (may be NULL). */
    fmi3Status (*exit_initialization)(Instance *m);
    /* Recompute outputs that depend directly on inputs, before every get (may be NULL). */
    void (*outputs)(Instance *m);
    /* Advance from m->time by h with the inputs as set; fill r (see StepResult). */
    fmi3Status (*step)(Instance *m, double h, StepResult *r);
    /* Event Mode: one event iteration at m->time (may be NULL: nothing happens). */
    fmi3Status (*update_discrete_states)(Instance *m, EventResult *e);
} Model;

struct Instance {
    void *data[N_TYPES];
    double time;
    double start_time;
    int mode;                    /* enum Mode */
    bool event_mode_used;
    bool early_return_allowed;
    bool terminated;
    bool tolerance_defined;      /* as fmi3EnterInitializationMode gave them */
    double tolerance;
    char *name;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback logger;
};

#define F32(m) ((fmi3Float32 *)(m)->data[T_FLOAT32])
#define F64(m) ((fmi3Float64 *)(m)->data[T_FLOAT64])
#define I8(m) ((fmi3Int8 *)(m)->data[T_INT8])
#define U8(m) ((fmi3UInt8 *)(m)->data[T_UINT8])
#define I16(m) ((fmi3Int16 *)(m)->data[T_INT16])
#define U16(m) ((fmi3UInt16 *)(m)->data[T_UINT16])
#define I32(m) ((fmi3Int32 *)(m)->data[T_INT32])
#define U32(m) ((fmi3UInt32 *)(m)->data[T_UINT32])
#define I64(m) ((fmi3Int64 *)(m)->data[T_INT64])
#define U64(m) ((fmi3UInt64 *)(m)->data[T_UINT64])
#define BOOL(m) ((fmi3Boolean *)(m)->data[T_BOOLEAN])
#define STR(m) ((char **)(m)->data[T_STRING])
#define BIN(m) ((Bytes *)(m)->data[T_BINARY])

/* The model of this FMU, defined in models/<name>.c. */
extern const Model MODEL;

/* Send a message to the importer's logger. */
void cfmu3_log(Instance *m, fmi3Status status, const char *category, const char *message);

/* Replace string element k by a copy of text. */
void cfmu3_set_string(Instance *m, int k, const char *text);

/* Replace binary element k by a copy of size bytes. */
void cfmu3_set_binary(Instance *m, int k, const fmi3Byte *bytes, size_t size);

/* Current number of elements of the variable with value reference vr. */
size_t cfmu3_size(const Instance *m, int vr);

#endif
