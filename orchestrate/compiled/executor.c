/* The compiled executor of orchestrate: runs a prepared plan of FMI calls for many
 * communication points in one call (see orchestrate/plan.py, which builds the plan and
 * is the only caller).
 *
 * Plain C over the FMUs' own function pointers; no Python API.  Every number is
 * computed by the same double operations, in the same order, as the Python executor
 * (orchestrate.algorithms, orchestrate.exchange, orchestrate.observers.Recorder,
 * orchestrate.timegrid.next_grid_time), so both give the same bits; the file is
 * compiled without floating-point contraction (no fused multiply-add).
 */
#include <math.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdlib.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef int (*do_step_function)(void *component, double t, double h, int no_prior_state);
typedef int (*transfer_function)(void *component, const void *vrs, size_t n, void *values);
typedef int (*do_step3_function)(void *component, double t, double h, bool no_prior_state,
                                 void *event_needed, void *terminate, void *early_return,
                                 void *last_successful_time);
typedef int (*transfer3_function)(void *component, const void *vrs, size_t n, void *values,
                                  size_t n_values);

/* What an operation of the plan does. */
enum {
    OP_STEP = 0,       /* status = function(component, t, h, 1) */
    OP_TRANSFER = 1,   /* status = function(component, vrs, n, values): a get or a set */
    OP_COPY = 2,       /* the n bytes of a value at source to target (a feed of the same type) */
    OP_SCALE = 4,      /* *(double *)target = factor * *(double *)source + offset */
    OP_CHECK = 5,      /* every one of the n doubles at target is finite */
    OP_STEP3 = 6,      /* status = function(component, t, h, n, arguments[0..3]): fmi3DoStep */
    OP_TRANSFER3 = 7,  /* status = function(component, vrs, n, values, n): an FMI 3 get or set */
};

typedef struct {
    int32_t kind;
    int32_t unused;
    void *function;
    void *component;
    const void *vrs;
    size_t n;
    void *target;
    const void *source;
    double factor, offset;
    void *arguments[4];   /* OP_STEP3: its out-arguments */
    const void *flags;    /* OP_STEP3: flag_size bytes that, when not all zero, hand the step back */
    int64_t flag_size;
} operation;

/* The communication grid and where it lands (orchestrate.timegrid, MasterAlgorithm.advance). */
typedef struct {
    double start, step, tolerance, stop, end;
    int32_t lands;   /* land on the published breakpoints (algorithm breakpoints) */
    int32_t watch;   /* hand back a step that passes over a published breakpoint */
    const double *const *breakpoints;
    int64_t n_breakpoints;
    /* FMI 3 Event Mode (orchestrate.events): each instance's nextEventTime (NaN: none) and
     * its eventHandlingNeeded byte */
    const double *next_event_times;
    const uint8_t *const *event_needed;
    int64_t n_events;
    /* the first n_steps operations are the steps; with a pool they are made on its threads */
    int64_t n_steps;
    struct step_pool *pool;
} grid;

/* The C types of recorded values (numpy's conversion to double is C's). */
enum { VALUE_DOUBLE = 0, VALUE_FLOAT, VALUE_INT8, VALUE_UINT8, VALUE_INT16, VALUE_UINT16,
       VALUE_INT32, VALUE_UINT32, VALUE_INT64, VALUE_UINT64, VALUE_BOOL };

/* One recorded block of columns: count values of type kind from source into the row at first. */
typedef struct {
    const void *source;
    int64_t first, count;
    int32_t kind;
    int32_t unused;
} column_copy;

/* The recorder's sampling rule and its current chunk (orchestrate.observers.Recorder). */
typedef struct {
    double interval;  /* 0: every communication point */
    double start, tolerance;
    int64_t k;
    double next;
    double *buffer;
    int64_t capacity, count, width;
    double last;
    const column_copy *copies;
    int64_t n_copies;
} recorder;

/* Why a call returned. */
enum {
    DONE = 0,         /* the points asked for were taken */
    END = 1,          /* the end of the run was reached */
    PYTHON_STEP = 2,  /* the next step is one the Python executor takes */
    BUFFER_FULL = 3,  /* the next point records into a full chunk */
    FAILED = 4,       /* operation op returned status (> warning) */
    NOT_FINITE = 5,   /* the check of operation op found a NaN or an infinity */
    EVENT = 6,        /* the point reached is an event: Python records it and handles the event */
};

typedef struct {
    double t;         /* in: the time reached; out: the time reached */
    int64_t points;   /* communication points completed by the call */
    int32_t reason, op, status, unused;
    double t_step, h; /* the last step begun */
} outcome;

/* The layout of the structures above; orchestrate.compiled.ABI_VERSION must be the same. */
int orchestrate_abi_version(void)
{
    return 3;
}

/* orchestrate.timegrid.next_grid_time, operation for operation. */
static double next_grid_time(double t, double limit, double start, double step)
{
    double tol = 1e-9 * step;
    double reach = t + tol;
    int64_t n = (int64_t)((t - start) / step) + 1;
    while (n > 1 && start + (double)(n - 1) * step > reach)
        n -= 1;
    double t_next = start + (double)n * step;
    while (t_next <= reach) {
        n += 1;
        t_next = start + (double)n * step;
    }
    return t_next >= limit - tol ? limit : t_next;
}

static int finite_all(const double *values, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(values[i]))
            return 0;
    return 1;
}

static int all_zero(const void *bytes, int64_t n)
{
    static const uint8_t zeros[8];
    return n <= 0 || memcmp(bytes, zeros, (size_t)n) == 0;
}

/* EventHandler.pending: an instance asked for an event, or t is its nextEventTime. */
static int event_pending(const grid *g, double t)
{
    double tolerance = 1e-12 * fmax(1.0, fabs(t));
    for (int64_t i = 0; i < g->n_events; i++)
        if (*g->event_needed[i] || fabs(g->next_event_times[i] - t) <= tolerance)
            return 1;
    return 0;
}

static void record(recorder *r, double t)
{
    double *row = r->buffer + r->count * r->width;
    row[0] = r->last = t;
    for (int64_t c = 0; c < r->n_copies; c++) {
        const column_copy *copy = &r->copies[c];
        double *target = row + copy->first;
        switch (copy->kind) {
#define COPY_AS(KIND, TYPE) case KIND: \
            for (int64_t i = 0; i < copy->count; i++) target[i] = (double)((const TYPE *)copy->source)[i]; \
            break;
        COPY_AS(VALUE_DOUBLE, double)
        COPY_AS(VALUE_FLOAT, float)
        COPY_AS(VALUE_INT8, int8_t)
        COPY_AS(VALUE_UINT8, uint8_t)
        COPY_AS(VALUE_INT16, int16_t)
        COPY_AS(VALUE_UINT16, uint16_t)
        COPY_AS(VALUE_INT32, int32_t)
        COPY_AS(VALUE_UINT32, uint32_t)
        COPY_AS(VALUE_INT64, int64_t)
        COPY_AS(VALUE_UINT64, uint64_t)
        COPY_AS(VALUE_BOOL, bool)
#undef COPY_AS
        }
    }
    r->count += 1;
}

/* Make the step operation op from t over h; *flagged: a flag of fmi3DoStep was raised. */
static int step(const operation *op, double t, double h, int *flagged)
{
    *flagged = 0;
    if (op->kind == OP_STEP)
        return ((do_step_function)op->function)(op->component, t, h, 1);
    int status = ((do_step3_function)op->function)(op->component, t, h, op->n != 0,
                                                    op->arguments[0], op->arguments[1],
                                                    op->arguments[2], op->arguments[3]);
    *flagged = !all_zero(op->flags, op->flag_size);  /* the Python executor reads them */
    return status;
}

/* Threads that make the steps of one communication point: thread k (the caller is 0) makes
 * steps k, k + threads, ...; the caller waits for all of them. */
typedef struct step_pool {
    pthread_mutex_t lock;
    pthread_cond_t start, done;
    int threads, pending, stop;
    int64_t generation;
    const operation *ops;
    int64_t n_steps;
    double t, h;
    int *statuses, *flagged;
    pthread_t *workers;
} step_pool;

typedef struct {
    step_pool *pool;
    int index;
} worker_argument;

static void steps_of(step_pool *p, int index)
{
    for (int64_t k = index; k < p->n_steps; k += p->threads)
        p->statuses[k] = step(&p->ops[k], p->t, p->h, &p->flagged[k]);
}

/* A waiting thread first spins this many times (a few tens of microseconds) before it sleeps:
 * waking a sleeping thread costs more than a short step. */
enum { SPINS = 2000 };
#if defined(__x86_64__) || defined(__i386__)
#define RELAX() __builtin_ia32_pause()
#else
#define RELAX() ((void)0)
#endif

static void *worker(void *argument)
{
    worker_argument *w = argument;
    step_pool *p = w->pool;
    int64_t seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        pthread_mutex_unlock(&p->lock);
        for (int i = 0; i < SPINS && __atomic_load_n(&p->generation, __ATOMIC_ACQUIRE) == seen
                        && !__atomic_load_n(&p->stop, __ATOMIC_ACQUIRE); i++)
            RELAX();
        pthread_mutex_lock(&p->lock);
        while (p->generation == seen && !p->stop)
            pthread_cond_wait(&p->start, &p->lock);
        if (p->stop)
            break;
        seen = p->generation;
        pthread_mutex_unlock(&p->lock);
        steps_of(p, w->index);
        pthread_mutex_lock(&p->lock);
        if (__atomic_sub_fetch(&p->pending, 1, __ATOMIC_RELEASE) == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->lock);
    free(w);
    return NULL;
}

static void pool_step(step_pool *p, const operation *ops, double t, double h)
{
    pthread_mutex_lock(&p->lock);
    p->ops = ops;
    p->t = t;
    p->h = h;
    __atomic_store_n(&p->pending, p->threads - 1, __ATOMIC_RELAXED);
    __atomic_store_n(&p->generation, p->generation + 1, __ATOMIC_RELEASE);
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->lock);
    steps_of(p, 0);
    for (int i = 0; i < SPINS && __atomic_load_n(&p->pending, __ATOMIC_ACQUIRE); i++)
        RELAX();
    pthread_mutex_lock(&p->lock);
    while (p->pending)
        pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}

void orchestrate_pool_free(step_pool *p);

/* A pool of `threads` threads (the caller and threads - 1 more) for n_steps steps; NULL if
 * the system cannot start them. */
step_pool *orchestrate_pool_new(int threads, int64_t n_steps)
{
    step_pool *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->threads = threads;
    p->n_steps = n_steps;
    p->statuses = calloc((size_t)n_steps, sizeof(int));
    p->flagged = calloc((size_t)n_steps, sizeof(int));
    p->workers = calloc((size_t)threads, sizeof(pthread_t));
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->start, NULL);
    pthread_cond_init(&p->done, NULL);
    int started = 0;
    if (p->statuses && p->flagged && p->workers)
        for (; started < threads - 1; started++) {
            worker_argument *w = malloc(sizeof *w);
            if (!w)
                break;
            w->pool = p;
            w->index = started + 1;
            if (pthread_create(&p->workers[started], NULL, worker, w) != 0) {
                free(w);
                break;
            }
        }
    if (started < threads - 1) {  /* stop those that started */
        p->threads = started + 1;
        orchestrate_pool_free(p);
        return NULL;
    }
    return p;
}

void orchestrate_pool_free(step_pool *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    __atomic_store_n(&p->stop, 1, __ATOMIC_RELEASE);
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->lock);
    for (int k = 0; k < p->threads - 1; k++)
        pthread_join(p->workers[k], NULL);
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->start);
    pthread_cond_destroy(&p->done);
    free(p->statuses);
    free(p->flagged);
    free(p->workers);
    free(p);
}

/* Take up to max_points communication points from out->t; say why it stopped in out. */
int orchestrate_run(const operation *ops, int64_t n_ops, const grid *g, recorder *r,
                    int64_t max_points, outcome *out)
{
    double t = out->t;
    out->points = 0;
    out->op = -1;
    out->status = 0;
    for (int64_t point = 0; point < max_points; point++) {
        double t_new = next_grid_time(t, g->stop, g->start, g->step);
        if (g->lands) {
            double best = INFINITY;
            for (int64_t i = 0; i < g->n_breakpoints; i++) {
                double b = *g->breakpoints[i];
                if (t < b && b < best)
                    best = b;
            }
            if (best < t_new - g->tolerance)
                t_new = best;
        } else if (g->watch) {
            for (int64_t i = 0; i < g->n_breakpoints; i++) {
                double b = *g->breakpoints[i];
                if (t < b && b < t_new - g->tolerance) {
                    out->t = t;
                    out->reason = PYTHON_STEP;
                    return PYTHON_STEP;
                }
            }
        }
        if (g->n_events) {  /* EventHandler.land: min(t_new, the earliest event after t) */
            double best = INFINITY;
            for (int64_t i = 0; i < g->n_events; i++) {
                double e = g->next_event_times[i];
                if (t < e && e < best)
                    best = e;
            }
            if (best < t_new)
                t_new = best;
        }
        int records = r->interval == 0.0 || !(t_new < r->next - r->tolerance);
        if (records && r->count == r->capacity) {
            out->t = t;
            out->reason = BUFFER_FULL;
            return BUFFER_FULL;
        }
        double h = t_new - t;
        out->t_step = t;
        out->h = h;
        for (int64_t j = 0; j < n_ops; j++) {
            const operation *op = &ops[j];
            int status = 0, flagged = 0;
            switch (op->kind) {
            case OP_STEP:
            case OP_STEP3:
                if (g->pool) {  /* every step of the point, on the pool's threads */
                    if (j == 0) {
                        pool_step(g->pool, ops, t, h);
                        for (int64_t k = 0; k < g->n_steps; k++)
                            if (g->pool->statuses[k] > 1 || g->pool->flagged[k]) {
                                out->t = t;
                                out->op = (int32_t)k;
                                out->status = g->pool->statuses[k];
                                out->reason = FAILED;
                                return FAILED;
                            }
                    }
                    break;
                }
                status = step(op, t, h, &flagged);
                break;
            case OP_TRANSFER:
                status = ((transfer_function)op->function)(op->component, op->vrs, op->n, op->target);
                break;
            case OP_COPY:
                memcpy(op->target, op->source, op->n);
                break;
            case OP_SCALE:
                *(double *)op->target = op->factor * *(const double *)op->source + op->offset;
                break;
            case OP_TRANSFER3:
                status = ((transfer3_function)op->function)(op->component, op->vrs, op->n,
                                                            op->target, op->n);
                break;
            case OP_CHECK:
                if (!finite_all((const double *)op->target, op->n)) {
                    out->t = t;
                    out->op = (int32_t)j;
                    out->reason = NOT_FINITE;
                    return NOT_FINITE;
                }
                break;
            }
            if (status > 1 || flagged) {  /* worse than a warning, or a flag raised */
                out->t = t;
                out->op = (int32_t)j;
                out->status = status;
                out->reason = FAILED;
                return FAILED;
            }
        }
        t = t_new;
        out->points += 1;
        if (event_pending(g, t)) {
            out->t = t;
            out->reason = EVENT;
            return EVENT;
        }
        if (records) {
            record(r, t);
            if (r->interval != 0.0)
                while (!(r->next > t + r->tolerance)) {
                    r->k += 1;
                    r->next = r->start + (double)r->k * r->interval;
                }
        }
        if (!(t < g->end)) {
            out->t = t;
            out->reason = END;
            return END;
        }
    }
    out->t = t;
    out->reason = DONE;
    return DONE;
}
