/* The floor of a co-simulation step: the FMI 2 calls of a Jacobi step, written out in C.
 *
 * Every unit steps; then, unit after unit in the order given (sources first), a unit's
 * inputs are copied from their sources and set, and its outputs are read; every output is
 * recorded in one row per step.  No grid, no checks, no hand-backs: what a master written
 * in C for this one system would do, for benchmarks/c_loop.py.
 */
#include <stddef.h>

typedef int (*do_step_function)(void *component, double t, double h, int no_prior_state);
typedef int (*transfer_function)(void *component, const unsigned int *vrs, size_t n, double *values);

typedef struct {
    do_step_function step;
    transfer_function get, set;
    void *component;
    const unsigned int *output_vrs;
    size_t n_outputs;
    double *outputs;
    const unsigned int *input_vrs;
    size_t n_inputs;
    double *inputs;
    const double *const *sources;  /* where each input comes from */
} unit;

/* Take `steps` steps of h from 0; rows[k * width] = t, then every unit's outputs. Returns the
 * first status worse than a warning (0 when every call succeeded). */
int floor_loop(const unit *units, int n_units, int steps, double h, double *rows, int width)
{
    for (int k = 0; k < steps; k++) {
        double t = k * h;
        for (int u = 0; u < n_units; u++)
            if (units[u].step(units[u].component, t, h, 1) > 1)
                return 1;
        double *row = rows + (size_t)(k + 1) * width;
        int column = 1;
        row[0] = t + h;
        for (int u = 0; u < n_units; u++) {
            const unit *x = &units[u];
            if (x->n_inputs) {
                for (size_t i = 0; i < x->n_inputs; i++)
                    x->inputs[i] = *x->sources[i];
                if (x->set(x->component, x->input_vrs, x->n_inputs, x->inputs) > 1)
                    return 1;
            }
            if (x->get(x->component, x->output_vrs, x->n_outputs, x->outputs) > 1)
                return 1;
            for (size_t i = 0; i < x->n_outputs; i++)
                row[column++] = x->outputs[i];
        }
    }
    return 0;
}
