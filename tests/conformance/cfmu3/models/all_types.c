/* Every FMI 3 type as an input that feeds directly through to an output, and array ports.
 *
 *   <T>_output = <T>_input for T in Float32, Float64, Int8 ... UInt64, Boolean,
 *   String, Binary, Enumeration (an Int64 in the API);
 *   fixed_output[3] = fixed_input[3];  sized_output[n] = sized_input[n];
 *   sized_sum = sum of sized_input[0 .. n-1]
 *
 * n (UInt64, start 4, at most 8) is a structural parameter: settable only in
 * Configuration Mode.  The outputs are recomputed before every get, so they
 * follow the inputs without a doStep.
 * Value references: 0 time, then input 2k-1 and output 2k for the k-th type of
 * the list above (1, 2: Float32 ... 27, 28: Enumeration), 29 n, 30 fixed_input,
 * 31 fixed_output, 32 sized_input, 33 sized_output, 34 sized_sum. */
#include <string.h>

#include "model.h"

enum { CAPACITY = 8 };
/* Float64 elements */
enum { F64_IN, F64_OUT, FIXED_IN, FIXED_OUT = FIXED_IN + 3, SIZED_IN = FIXED_OUT + 3,
       SIZED_OUT = SIZED_IN + CAPACITY, SIZED_SUM = SIZED_OUT + CAPACITY, N_FLOAT64 };
/* Int64 elements: the Int64 pair, then the Enumeration pair */
enum { I64_IN, I64_OUT, ENUM_IN, ENUM_OUT, N_INT64 };
/* UInt64 elements: the UInt64 pair, then n */
enum { U64_IN, U64_OUT, N_SIZE, N_UINT64 };
enum { VR_N = 29, N_VARS = 35 };

static const Variable VARS[N_VARS] = {
    TIME_VARIABLE,
    SCALAR(T_FLOAT32, 0), SCALAR(T_FLOAT32, 1),
    SCALAR(T_FLOAT64, F64_IN), SCALAR(T_FLOAT64, F64_OUT),
    SCALAR(T_INT8, 0), SCALAR(T_INT8, 1),
    SCALAR(T_UINT8, 0), SCALAR(T_UINT8, 1),
    SCALAR(T_INT16, 0), SCALAR(T_INT16, 1),
    SCALAR(T_UINT16, 0), SCALAR(T_UINT16, 1),
    SCALAR(T_INT32, 0), SCALAR(T_INT32, 1),
    SCALAR(T_UINT32, 0), SCALAR(T_UINT32, 1),
    SCALAR(T_INT64, I64_IN), SCALAR(T_INT64, I64_OUT),
    SCALAR(T_UINT64, U64_IN), SCALAR(T_UINT64, U64_OUT),
    SCALAR(T_BOOLEAN, 0), SCALAR(T_BOOLEAN, 1),
    SCALAR(T_STRING, 0), SCALAR(T_STRING, 1),
    SCALAR(T_BINARY, 0), SCALAR(T_BINARY, 1),
    SCALAR(T_INT64, ENUM_IN), SCALAR(T_INT64, ENUM_OUT),
    STRUCTURAL(N_SIZE),
    ARRAY(T_FLOAT64, FIXED_IN, 3), ARRAY(T_FLOAT64, FIXED_OUT, 3),
    SIZED(T_FLOAT64, SIZED_IN, CAPACITY, VR_N), SIZED(T_FLOAT64, SIZED_OUT, CAPACITY, VR_N),
    SCALAR(T_FLOAT64, SIZED_SUM),
};

static void start(Instance *m) {
    for (int k = 0; k < 3; k++) F64(m)[FIXED_IN + k] = k + 1.0;
    I64(m)[ENUM_IN] = 1;
    U64(m)[N_SIZE] = 4;
    cfmu3_set_string(m, 0, "Set me!");
    cfmu3_set_binary(m, 0, (const fmi3Byte *)"foo", 3);
}

static void outputs(Instance *m) {
    F32(m)[1] = F32(m)[0];
    F64(m)[F64_OUT] = F64(m)[F64_IN];
    I8(m)[1] = I8(m)[0];
    U8(m)[1] = U8(m)[0];
    I16(m)[1] = I16(m)[0];
    U16(m)[1] = U16(m)[0];
    I32(m)[1] = I32(m)[0];
    U32(m)[1] = U32(m)[0];
    I64(m)[I64_OUT] = I64(m)[I64_IN];
    I64(m)[ENUM_OUT] = I64(m)[ENUM_IN];
    U64(m)[U64_OUT] = U64(m)[U64_IN];
    BOOL(m)[1] = BOOL(m)[0];
    if (!STR(m)[1] || strcmp(STR(m)[1], STR(m)[0]) != 0) cfmu3_set_string(m, 1, STR(m)[0]);
    cfmu3_set_binary(m, 1, BIN(m)[0].data, BIN(m)[0].size);
    for (int k = 0; k < 3; k++) F64(m)[FIXED_OUT + k] = F64(m)[FIXED_IN + k];
    double sum = 0.0;
    for (size_t k = 0; k < U64(m)[N_SIZE]; k++) {
        F64(m)[SIZED_OUT + k] = F64(m)[SIZED_IN + k];
        sum += F64(m)[SIZED_IN + k];
    }
    F64(m)[SIZED_SUM] = sum;
}

static fmi3Status step(Instance *m, double h, StepResult *r) {
    (void)h; (void)r;
    outputs(m);
    return fmi3OK;
}

const Model MODEL = {
    .count = {[T_FLOAT32] = 2, [T_FLOAT64] = N_FLOAT64, [T_INT8] = 2, [T_UINT8] = 2, [T_INT16] = 2,
              [T_UINT16] = 2, [T_INT32] = 2, [T_UINT32] = 2, [T_INT64] = N_INT64, [T_UINT64] = N_UINT64,
              [T_BOOLEAN] = 2, [T_STRING] = 2, [T_BINARY] = 2},
    .n_vars = N_VARS,
    .vars = VARS,
    .can_get_and_set_state = 1,
    .start = start,
    .outputs = outputs,
    .step = step,
};
