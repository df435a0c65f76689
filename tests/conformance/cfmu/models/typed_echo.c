/* Inputs of every FMI 2.0 type, echoed to outputs (direct feedthrough), and their
 * integrals over the run (each input held over a step, as a co-simulation sets it).
 * Real  0 r_in (input), 1 r_out = r_in, 2 r_sum += h r_in, 3 i_sum += h i_in, 4 b_sum += h b_in
 * Integer 0 i_in (input), 1 i_out = i_in, 2 s_length = strlen(s_in), 3 s_first = s_in[0],
 *         4 mode (Enumeration input), 5 mode_out = mode (an Integer output)
 * Boolean 0 b_in (input), 1 b_out = b_in
 * String 0 s_in (input), 1 s_out = s_in */
#include <stdlib.h>
#include <string.h>

#include "../model.h"

enum { R_IN, R_OUT, R_SUM, I_SUM, B_SUM, N_REAL };
enum { I_IN, I_OUT, S_LENGTH, S_FIRST, MODE, MODE_OUT, N_INTEGER };
enum { B_IN, B_OUT, N_BOOLEAN };
enum { S_IN, S_OUT, N_STRING };

static void start(Instance *m) { m->i[MODE] = 1; }

static void outputs(Instance *m) {
    m->r[R_OUT] = m->r[R_IN];
    m->i[I_OUT] = m->i[I_IN];
    m->i[MODE_OUT] = m->i[MODE];
    m->b[B_OUT] = m->b[B_IN];
    m->i[S_LENGTH] = (int)strlen(m->s[S_IN]);
    m->i[S_FIRST] = (unsigned char)m->s[S_IN][0];
    if (strcmp(m->s[S_OUT], m->s[S_IN]) != 0) { /* a new copy only when the text changed */
        char *copy = malloc(strlen(m->s[S_IN]) + 1);
        strcpy(copy, m->s[S_IN]);
        free(m->s[S_OUT]);
        m->s[S_OUT] = copy;
    }
}

static fmi2Status step(Instance *m, double h) {
    m->r[R_SUM] += h * m->r[R_IN];
    m->r[I_SUM] += h * m->i[I_IN];
    m->r[B_SUM] += h * (m->b[B_IN] ? 1.0 : 0.0);
    return fmi2OK;
}

const Model MODEL = {
    .n_real = N_REAL,
    .n_integer = N_INTEGER,
    .n_boolean = N_BOOLEAN,
    .n_string = N_STRING,
    .start = start,
    .step = step,
    .outputs = outputs,
};
