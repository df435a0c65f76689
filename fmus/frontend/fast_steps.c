/*
 * The unit-specific steps of the FMU's Linux front end (fmi2_frontend.c calls them from
 * fmi2DoStep): a linear unit's step (the quarter car) and a generator's (the road
 * profile's step, sine and bump), made in C with the operations of the Python steps
 * in their order, so that both give the same bits.  What Python publishes for them is
 * in layouts.h, generated from fmus/runtime/frontend_layout.py.
 */

#include <math.h>
#include <string.h>

#include "fast_steps.h"

/* Values beyond this bound, or not finite, are left to the Python step, which
 * makes the same step and applies its own checks (and names what went wrong). */
#define LINEAR_BOUND 1e290

/* -- both steps ---------------------------------------------------------------------- */
static int bounded(double value) { return value >= -LINEAR_BOUND && value <= LINEAR_BOUND; }

/* The step from t over h starts at the unit's time, as the unit's Python decides it
 * (lifecycle.py Lifecycle.do_step: the same operations). */
static int from_the_units_time(double time, double tolerance, double t, double h)
{
    if (t == time) return 1;
    double largest = fabs(t) > fabs(time) ? fabs(t) : fabs(time);
    if (fabs(h) > largest) largest = fabs(h);
    if (1.0 > largest) largest = 1.0;
    return fabs(t - time) <= tolerance * largest;
}

/* The unit would accept a step from t over h made here: its flags, finite bounded
 * times, from its time (else Python makes the step, and refuses it or names the problem). */
static int may_step_here(const Shared *s, int32_t stepping, double time, double tolerance,
                         double t, double h)
{
    return stepping && s->serving && s->accepting && h >= 0.0 && bounded(h) && bounded(t)
           && from_the_units_time(time, tolerance, t, h);
}

/* -- the linear step in C --------------------------------------------------------------
 * A linear unit (fmus/runtime/linear_step.py) publishes its state x, the
 * discretization x' = Phi x + gamma0 u + gamma1 du for the step sizes in use and
 * its outputs as forms of the state; fmi2DoStep then advances it here, with the
 * operations of the Python step in its order (compiled with -ffp-contract=off:
 * the same bits).  Python's copy of the state is brought up to date (``pull``)
 * before any call that enters Python. */

/* The slot of the matrices of step size h, or -1. */
static int slot_of(const Linear *l, double h)
{
    for (int k = 0; k < LINEAR_SLOTS; k++)
        if (l->sized[k] && h >= l->shortest[k] && h <= l->longest[k]) return k;
    return -1;
}

/* Python publishes the matrices of step size h (one entry into Python per new h):
 * the slot they are in, or -1 if the Python step is to make this step. */
static int ask_discretization(Wrapper *w, const Linear *l, double h)
{
    long answer = -1;
    /* an exception is cleared: the Python step meets the same problem and reports it */
    call_python(w, l->discretize, &h, &answer, 0);
    return answer >= 0 && answer < LINEAR_SLOTS ? (int)answer : -1;
}

static double term_at(const Form *f, int k, const double operands[])
{
    double value = operands[f->minuend[k]];
    if (f->subtrahend[k] >= 0) value = value - operands[f->subtrahend[k]];
    if (f->scaled[k]) value = f->gain[k] * value;
    return value;
}

static double form_at(const Form *f, const double operands[])
{
    double total = term_at(f, 0, operands);
    if (f->terms > 1) total = total + term_at(f, 1, operands);
    if (f->negate) total = -total;
    if (f->divided) total = total / f->divisor;
    return total;
}

/* fmi2DoStep made here: 1 if done (state, outputs and time updated), 0 if Python is to make it.
 * Only from the unit's time, with the flags Python raised when it would accept the step. */
static int linear_step(Wrapper *w, Shared *s, double t, double h)
{
    Linear *l = &s->linear;
    if (!l->n || !may_step_here(s, l->stepping, l->time, l->tolerance, t, h))
        return 0;
    if (!python_available() || !l->pull || !l->discretize) return 0;
    int slot = slot_of(l, h);
    if (slot < 0 && (slot = ask_discretization(w, l, h)) < 0) return 0;
    int32_t n = l->n;
    const double *phi = l->phi[slot], *gamma0 = l->gamma0[slot], *gamma1 = l->gamma1[slot];
    double u = s->real[l->input], du = s->real[l->rate];
    double operands[LINEAR_STATES + 1], values[LINEAR_FORMS];
    if (!bounded(u) || !bounded(du)) return 0;
    for (int32_t i = 0; i < n; i++) {
        double sum = 0.0; /* Python's sum(map(operator.mul, row, x)): from 0, in order */
        for (int32_t j = 0; j < n; j++) sum += phi[i * n + j] * l->x[j];
        operands[i] = sum + gamma0[i] * u + gamma1[i] * du;
        if (!bounded(operands[i])) return 0;
    }
    operands[n] = 0.0;
    for (int32_t k = 0; k < l->forms; k++) {
        values[k] = form_at(&l->form[k], operands);
        if (!bounded(values[k])) return 0;
    }
    for (int32_t k = 0; k < l->forms; k++) {
        const Form *f = &l->form[k];
        if (f->into == INTO_REFERENCE) {
            double output = s->base[f->target] + s->gain[f->target] * (s->real[s->source[f->target]] - values[k]);
            if (!bounded(output)) return 0;
        }
    }
    memcpy(l->x, operands, (size_t)n * sizeof(double));
    for (int32_t k = 0; k < l->forms; k++) {
        const Form *f = &l->form[k];
        (f->into == INTO_REFERENCE ? s->reference : s->real)[f->target] = values[k];
    }
    l->time = t + h;
    if (l->clock >= 0) s->real[l->clock] = l->time;
    l->ahead = 1;
    return 1;
}

/* -- the generator step in C -----------------------------------------------------------
 * A generator (fmus/runtime/signal_step.py) whose profile is a step, a sine or a bump
 * publishes the shape, its parameters and its breakpoints; fmi2DoStep then computes
 * the new time, the value, the slope and the next breakpoint here, with the
 * operations of the Python step in its order (sin and cos are the C library's, as
 * Python's math.sin and math.cos).  Python's time is brought up to date (``pull``)
 * before any call that enters Python. */

/* signals.py reached: t is at or after breakpoint b, within the tolerance. */
static int reached(const Signal *g, double t, double b)
{
    return t >= b - g->snap * (fabs(b) > 1.0 ? fabs(b) : 1.0);
}

/* signals.py next_breakpoint: the first breakpoint after t + snap(t) (bisect_right), or none. */
static double next_breakpoint(const Signal *g, double t)
{
    double x = t + g->snap * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    int32_t lo = 0, hi = g->breakpoints;
    while (lo < hi) {
        int32_t mid = (lo + hi) / 2;
        if (x < g->breakpoint[mid]) hi = mid; else lo = mid + 1;
    }
    return lo < g->breakpoints ? g->breakpoint[lo] : g->none;
}

/* The C library's sin and cos, called as Python's math module calls them (through a
 * pointer): the compiler may not merge a sin and a cos of one angle into sincos. */
static double (*volatile c_sin)(double) = sin;
static double (*volatile c_cos)(double) = cos;

/* road_profile.py RoadProfileModel._profile at t, for the shapes of signal_step.py:
 * 1 if done, 0 if an argument of sin or cos is not finite (Python's math raises: its step
 * reports it). */
static int profile(const Signal *g, double t, double *value, double *slope)
{
    double tau = t - g->start;
    *value = *slope = 0.0;
    if (!reached(g, t, g->start)) return 1;
    if (g->shape != SHAPE_STEP && !isfinite(g->omega * tau)) return 0;
    switch (g->shape) {
    case SHAPE_STEP:
        if (!reached(g, t, g->end)) *value = g->amplitude;
        break;
    case SHAPE_SINE: {
        double phase = g->omega * tau;
        *value = g->amplitude * c_sin(phase);
        *slope = g->amplitude * g->omega * c_cos(phase);
        break;
    }
    case SHAPE_HALF_SINE:
        if (reached(g, t, g->end)) break;
        *value = g->amplitude * c_sin(g->omega * tau);
        *slope = g->amplitude * g->omega * c_cos(g->omega * tau);
        break;
    case SHAPE_HAVERSINE:
        if (reached(g, t, g->end)) break;
        *value = 0.5 * g->amplitude * (1.0 - c_cos(g->omega * tau));
        *slope = 0.5 * g->amplitude * g->omega * c_sin(g->omega * tau);
        break;
    }
    return 1;
}

/* fmi2DoStep of a generator made here: 1 if done (outputs and time updated), 0 if Python is
 * to make it.  Only from the unit's time, with the flags Python raised when it would accept it. */
static int signal_step(Shared *s, double t, double h)
{
    Signal *g = &s->signal;
    if (g->shape == SHAPE_NONE || !may_step_here(s, g->stepping, g->time, g->tolerance, t, h)
        || !g->pull || !python_available())
        return 0;
    double time = t + h, value, slope;
    if (!profile(g, time, &value, &slope)) return 0;
    s->real[g->value] = g->offset + value;
    s->real[g->slope] = slope;
    s->real[g->next] = next_breakpoint(g, time);
    g->time = time;
    if (g->clock >= 0) s->real[g->clock] = time;
    g->ahead = 1;
    return 1;
}

/* -- what the front end calls --------------------------------------------------------- */
/* Call ``pull`` if C stepped ahead of Python (``*ahead``). */
static void pull_if_ahead(Wrapper *w, int32_t *ahead, void *pull)
{
    if (!*ahead || !pull || !python_available()) return;
    *ahead = 0;
    call_python(w, pull, NULL, NULL, 1);
}

void catch_up(Wrapper *w, Shared *s)
{
    if (!s) return;
    pull_if_ahead(w, &s->linear.ahead, s->linear.pull);
    pull_if_ahead(w, &s->signal.ahead, s->signal.pull);
}

int fast_step(Wrapper *w, Shared *s, double t, double h)
{
    return s && (linear_step(w, s, t, h) || signal_step(s, t, h));
}

void stop_fast_steps(Shared *s)
{
    s->linear.stepping = s->signal.stepping = 0;
}

void clear_fast_steps(Shared *s)
{
    memset(&s->linear, 0, sizeof s->linear);
    memset(&s->signal, 0, sizeof s->signal);
}

int fast_step_callables(Shared *s, void **slots[])
{
    slots[0] = &s->linear.discretize;
    slots[1] = &s->linear.pull;
    slots[2] = &s->signal.pull;
    return FAST_STEP_CALLABLES;
}
