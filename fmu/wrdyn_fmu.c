/* FMI 2.0 wrapper (Co-Simulation and Model Exchange, no continuous states) around the wrdyn
 * contact kernel compiled from numba's LLVM IR (wrdyn_step, see wrdyn/fmu/build.py).
 *
 * One instance = its input, parameter and output vectors and one memory block (the kernel's
 * data and workspace, initialised from resources/wrdyn_image.bin). Outputs are recomputed
 * lazily, on the first get or doStep after an input or parameter took a new value (setting
 * the values it already has costs nothing). Bad input -> fmi2Error with a logged message;
 * no contact -> zero forces, status 2, fmi2OK.
 * wrdyn_config.h (generated at build time) defines N_IN, N_PAR, N_RPAR, N_OUT, N_ROUT, NMEM,
 * WRDYN_GUID, the start values and the value references.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "wrdyn_config.h"
#include "wrdyn_image.h"

extern long long wrdyn_step(double *inp, double *par, double *out, double *mem);

/* FMI 2.0 states as far as they matter here (bit masks, for the checks in enter()) */
enum { S_INSTANTIATED = 1, S_INIT = 2, S_RUNNING = 4, S_TERMINATED = 8 };
#define S_ANY (S_INSTANTIATED | S_INIT | S_RUNNING | S_TERMINATED)
#define WRDYN_MAGIC 0x57524459

typedef struct {
    int magic;              /* WRDYN_MAGIC while the instance lives */
    int fmi_state;
    double inp[N_IN], par[N_PAR], out[N_OUT];
    double *mem;
    int dirty;
    int status;
    double time;
    fmi2CallbackFunctions cb;
    char name[128];
    int logging;
} Instance;

typedef struct {          /* what an FMU state holds: the vectors (the block is scratch) */
    double inp[N_IN], par[N_PAR], out[N_OUT];
    int dirty, status;
    double time;
} State;

static const char *STATUS_TEXT[] = {"ok", "not converged", "no contact", "bad input",
                                    "patch at grid edge", "derailed"};

static void logmsg(Instance *c, fmi2Status st, const char *cat, const char *fmt, ...) {
    va_list ap;
    if (!c) return;
    va_start(ap, fmt);
    wrdyn_vlog(&c->cb, c->name, st, cat, fmt, ap);
    va_end(ap);
}

static const char *state_name(int st) {
    return st == S_INSTANTIATED ? "instantiated" : st == S_INIT ? "initialization mode"
         : st == S_RUNNING ? "step / event / continuous-time mode" : "terminated";
}

/* the instance behind c, or NULL (with a logged message) when c is not a live instance or the
   call is not allowed in its state: the caller then answers fmi2Error, the state unchanged */
static Instance *enter(fmi2Component c, int allowed, const char *fn) {
    Instance *s = (Instance *)c;
    if (!s || s->magic != WRDYN_MAGIC) return NULL;
    if (!(s->fmi_state & allowed)) {
        logmsg(s, fmi2Error, "logStatusError", "%s is not allowed in state %s", fn,
               state_name(s->fmi_state));
        return NULL;
    }
    return s;
}

/* the instance's time, set when it is finite (s from enter(): NULL gives fmi2Error) */
static fmi2Status set_time(Instance *s, double t) {
    if (!s) return fmi2Error;
    if (!isfinite(t)) {
        logmsg(s, fmi2Error, "logStatusError", "time %g is not finite", t);
        return fmi2Error;
    }
    s->time = t;
    return fmi2OK;
}

static fmi2Status compute(Instance *c) {
    long long st;
    if (!c->dirty) return c->status == 3 ? fmi2Error : fmi2OK;
    st = wrdyn_step(c->inp, c->par, c->out, c->mem);
    c->dirty = 0;
    c->status = (int)st;
    if (st == 3) {
        int k;
        for (k = 0; k < N_IN; k++)
            if (!isfinite(c->inp[k]) || c->inp[k] < IN_LO[k] || c->inp[k] > IN_HI[k]) {
                logmsg(c, fmi2Error, "logStatusError",
                       "input %s is %g: it must be finite and within [%g, %g]", IN_NAMES[k],
                       c->inp[k], IN_LO[k], IN_HI[k]);
                return fmi2Error;
            }
        for (k = 0; k < N_PAR; k++)
            if (!isfinite(c->par[k]) || c->par[k] < PAR_LO[k] || c->par[k] > PAR_HI[k]) {
                logmsg(c, fmi2Error, "logStatusError",
                       "parameter %s is %g: it must be finite and within [%g, %g]",
                       PAR_NAMES[k], c->par[k], PAR_LO[k], PAR_HI[k]);
                return fmi2Error;
            }
        logmsg(c, fmi2Error, "logStatusError",
               "bad input: normal_mode 0 needs load.left > 0 and load.right > 0 (got %g, %g), "
               "the wheelset must reach both rails (ws.y %g m), and with a fixed dx (%g m) "
               "each patch must fit the FMU's KP / exact grid of 64 x 64 cells",
               c->inp[IN_LOAD_LEFT], c->inp[IN_LOAD_RIGHT], c->inp[0], c->par[PAR_DX]);
        return fmi2Error;
    }
    if (st != 0 && c->logging)
        logmsg(c, fmi2OK, "logStatusWarning", "kernel status %lld (%s)", st,
               st >= 0 && st <= 5 ? STATUS_TEXT[st] : "?");
    return fmi2OK;
}

static void set_defaults(Instance *c) {
    memcpy(c->inp, IN_START, sizeof c->inp);
    memcpy(c->par, PAR_START, sizeof c->par);
    memset(c->out, 0, sizeof c->out);
    c->dirty = 1;
    c->status = 0;
    c->time = 0.0;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    Instance *s = enter(c, S_ANY, "fmi2SetDebugLogging");
    (void)n; (void)cats;
    if (!s) return fmi2Error;
    s->logging = on;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    Instance *c;
    (void)type; (void)visible;
    if (!cb || !cb->logger) return NULL;
    if (!guid || strcmp(guid, WRDYN_GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "GUID %s does not match this binary (%s)", guid ? guid : "(null)", WRDYN_GUID);
        return NULL;
    }
    c = (Instance *)calloc(1, sizeof(Instance));
    if (!c) return NULL;
    c->mem = wrdyn_read_image(cb, name, resources, (size_t)NMEM);
    if (!c->mem) { free(c); return NULL; }
    c->magic = WRDYN_MAGIC;
    c->fmi_state = S_INSTANTIATED;
    c->cb = *cb;
    c->logging = logging;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "wrdyn");
    set_defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *s = enter(c, S_ANY, "fmi2FreeInstance");
    if (!s) return;
    s->magic = 0;
    free(s->mem);
    free(s);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_def, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean stop_def, fmi2Real stop) {
    (void)tol_def; (void)tol; (void)stop_def; (void)stop;
    return set_time(enter(c, S_INSTANTIATED, "fmi2SetupExperiment"), t0);
}
/* enter() and, when allowed, the move to state `to` */
static Instance *move_to(fmi2Component c, int allowed, int to, const char *fn) {
    Instance *s = enter(c, allowed, fn);
    if (s) s->fmi_state = to;
    return s;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return move_to(c, S_INSTANTIATED, S_INIT, "fmi2EnterInitializationMode") ? fmi2OK : fmi2Error;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *s = move_to(c, S_INIT, S_RUNNING, "fmi2ExitInitializationMode");
    return s ? compute(s) : fmi2Error;
}
fmi2Status fmi2Terminate(fmi2Component c) {
    return move_to(c, S_INIT | S_RUNNING, S_TERMINATED, "fmi2Terminate") ? fmi2OK : fmi2Error;
}
fmi2Status fmi2Reset(fmi2Component c) {
    Instance *s = enter(c, S_ANY, "fmi2Reset");
    if (!s) return fmi2Error;
    set_defaults(s);
    s->fmi_state = S_INSTANTIATED;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *s = enter(c, S_ANY, "fmi2GetReal");
    size_t k;
    fmi2Status st;
    if (!s || (n && (!vr || !v))) return fmi2Error;
    st = compute(s);
    for (k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        if (r < N_IN) v[k] = s->inp[r];
        else if (r < N_IN + N_RPAR) v[k] = s->par[r - N_IN];
        else if (r < N_IN + N_RPAR + N_ROUT) v[k] = s->out[r - N_IN - N_RPAR];
        else { logmsg(s, fmi2Error, "logStatusError", "no Real value reference %u", r); return fmi2Error; }
    }
    return st;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Instance *s = enter(c, S_ANY, "fmi2GetInteger");
    size_t k;
    fmi2Status st;
    if (!s || (n && (!vr || !v))) return fmi2Error;
    st = compute(s);
    for (k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        if (r < N_PAR - N_RPAR) v[k] = (fmi2Integer)s->par[N_RPAR + r];
        else if (r < N_PAR - N_RPAR + N_OUT - N_ROUT) v[k] = (fmi2Integer)s->out[N_ROUT + r - (N_PAR - N_RPAR)];
        else { logmsg(s, fmi2Error, "logStatusError", "no Integer value reference %u", r); return fmi2Error; }
    }
    return st;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v;
    return n ? (logmsg((Instance *)c, fmi2Error, "logStatusError", "no Boolean variables"), fmi2Error) : fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v;
    return n ? (logmsg((Instance *)c, fmi2Error, "logStatusError", "no String variables"), fmi2Error) : fmi2OK;
}

/* change detection: a value that differs from the stored one (bitwise: a NaN replaced by a
   NaN counts as changed, so that it is reported again) marks the outputs stale; setting the
   same values again costs no kernel call */
static void changed(Instance *s, double *slot, double v) {
    if (memcmp(slot, &v, sizeof v) != 0 || v != v) {
        *slot = v;
        s->dirty = 1;
    }
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *s = enter(c, S_INSTANTIATED | S_INIT | S_RUNNING, "fmi2SetReal");
    size_t k;
    if (!s || (n && (!vr || !v))) return fmi2Error;
    for (k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        double *slot;
        if (r < N_IN) slot = &s->inp[r];
        else if (r < N_IN + N_RPAR) slot = &s->par[r - N_IN];
        else { logmsg(s, fmi2Error, "logStatusError", "Real value reference %u cannot be set", r); return fmi2Error; }
        changed(s, slot, v[k]);
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *s = enter(c, S_INSTANTIATED | S_INIT | S_RUNNING, "fmi2SetInteger");
    size_t k;
    if (!s || (n && (!vr || !v))) return fmi2Error;
    for (k = 0; k < n; k++) {
        if (vr[k] < N_PAR - N_RPAR) changed(s, &s->par[N_RPAR + vr[k]], (double)v[k]);
        else { logmsg(s, fmi2Error, "logStatusError", "Integer value reference %u cannot be set", vr[k]); return fmi2Error; }
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v;
    return n ? (logmsg((Instance *)c, fmi2Error, "logStatusError", "no Boolean variables"), fmi2Error) : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v;
    return n ? (logmsg((Instance *)c, fmi2Error, "logStatusError", "no String variables"), fmi2Error) : fmi2OK;
}

/* FMU state: the vectors; the memory block is scratch (its grid cache is rebuilt as needed) */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *s = enter(c, S_ANY, "fmi2GetFMUstate");
    State *t;
    if (!s || !state) return fmi2Error;
    t = *state ? (State *)*state : (State *)malloc(sizeof(State));
    if (!t) return fmi2Error;
    memcpy(t->inp, s->inp, sizeof t->inp);
    memcpy(t->par, s->par, sizeof t->par);
    memcpy(t->out, s->out, sizeof t->out);
    t->dirty = s->dirty;
    t->status = s->status;
    t->time = s->time;
    *state = t;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Instance *s = enter(c, S_ANY, "fmi2SetFMUstate");
    State *t = (State *)state;
    if (!s || !t) return fmi2Error;
    memcpy(s->inp, t->inp, sizeof t->inp);
    memcpy(s->par, t->par, sizeof t->par);
    memcpy(s->out, t->out, sizeof t->out);
    s->dirty = t->dirty;
    s->status = t->status;
    s->time = t->time;
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    (void)c;
    if (state && *state) { free(*state); *state = NULL; }
    return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c; (void)state;
    *size = sizeof(State);
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte buf[], size_t size) {
    (void)c;
    if (size < sizeof(State) || !state) return fmi2Error;
    memcpy(buf, state, sizeof(State));
    return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte buf[], size_t size, fmi2FMUstate *state) {
    State *t;
    (void)c;
    if (size < sizeof(State)) return fmi2Error;
    t = (State *)malloc(sizeof(State));
    if (!t) return fmi2Error;
    memcpy(t, buf, sizeof(State));
    *state = t;
    return fmi2OK;
}

/* Directional derivatives of Real outputs (unknowns) along a direction of Real inputs (knowns):
   central differences of the kernel, (f(u + eps dv) - f(u - eps dv)) / (2 eps) with
   eps = 1 / max_k(|dv_k| / FD_STEP_k) (wrdyn.fmu.variables.FD_STEP), on the instance's own
   memory block; its inputs and outputs are left as they were. */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    Instance *s = enter(c, S_INIT | S_RUNNING, "fmi2GetDirectionalDerivative");
    double base[N_IN], xp[N_OUT], xm[N_OUT], scale = 0.0, eps;
    long long s1, s2;
    size_t k;
    fmi2Status st;
    if (!s || (nKnown && (!vKnown || !dvKnown)) || (nUnknown && (!vUnknown || !dvUnknown)))
        return fmi2Error;
    for (k = 0; k < nKnown; k++) {
        if (vKnown[k] >= N_IN) {
            logmsg(s, fmi2Error, "logStatusError", "directional derivative: value reference %u "
                   "is not a Real input", vKnown[k]);
            return fmi2Error;
        }
        if (!isfinite(dvKnown[k])) {
            logmsg(s, fmi2Error, "logStatusError", "directional derivative: seed %g of %s is not "
                   "finite", dvKnown[k], IN_NAMES[vKnown[k]]);
            return fmi2Error;
        }
        if (fabs(dvKnown[k]) / FD_STEP[vKnown[k]] > scale) scale = fabs(dvKnown[k]) / FD_STEP[vKnown[k]];
    }
    for (k = 0; k < nUnknown; k++)
        if (vUnknown[k] < N_IN + N_RPAR || vUnknown[k] >= N_IN + N_RPAR + N_ROUT) {
            logmsg(s, fmi2Error, "logStatusError", "directional derivative: value reference %u "
                   "is not a Real output", vUnknown[k]);
            return fmi2Error;
        }
    st = compute(s);
    if (st != fmi2OK) return st;
    if (scale == 0.0) {
        for (k = 0; k < nUnknown; k++) dvUnknown[k] = 0.0;
        return fmi2OK;
    }
    eps = 1.0 / scale;
    memcpy(base, s->inp, sizeof base);
    for (k = 0; k < nKnown; k++) s->inp[vKnown[k]] = base[vKnown[k]] + eps * dvKnown[k];
    s1 = wrdyn_step(s->inp, s->par, xp, s->mem);
    for (k = 0; k < nKnown; k++) s->inp[vKnown[k]] = base[vKnown[k]] - eps * dvKnown[k];
    s2 = wrdyn_step(s->inp, s->par, xm, s->mem);
    memcpy(s->inp, base, sizeof base);
    if (s1 == 3 || s2 == 3) {
        logmsg(s, fmi2Error, "logStatusError", "directional derivative: the perturbed inputs "
               "(eps = %g) leave the valid range", eps);
        return fmi2Error;
    }
    for (k = 0; k < nUnknown; k++) {
        size_t o = vUnknown[k] - N_IN - N_RPAR;
        dvUnknown[k] = (xp[o] - xm[o]) / (2.0 * eps);
    }
    return fmi2OK;
}

/* Co-Simulation */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    logmsg((Instance *)c, fmi2Error, "logStatusError", "input derivatives are not supported");
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    (void)vr; (void)n; (void)order; (void)v;
    logmsg((Instance *)c, fmi2Error, "logStatusError", "output derivatives are not supported");
    return fmi2Error;
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Instance *s = enter(c, S_RUNNING, "fmi2DoStep");
    (void)no_prior;
    if (!s) return fmi2Error;
    if (!isfinite(t) || !isfinite(h) || h < 0.0) {
        logmsg(s, fmi2Error, "logStatusError", "doStep(t=%g, h=%g): t must be finite, h >= 0",
               t, h);
        return fmi2Error;
    }
    s->time = t + h;
    return compute(s);
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) { (void)c; (void)k; *v = fmi2OK; return fmi2OK; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    (void)k;
    Instance *s = enter(c, S_ANY, "fmi2GetRealStatus");
    if (!s || !v) return fmi2Error;
    *v = s->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) { (void)c; (void)k; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    (void)c; (void)k;
    *v = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) { (void)c; (void)k; (void)v; return fmi2Discard; }

/* Model Exchange (no continuous states, no event indicators) */
fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    (void)c;
    e->newDiscreteStatesNeeded = fmi2False;
    e->terminateSimulation = fmi2False;
    e->nominalsOfContinuousStatesChanged = fmi2False;
    e->valuesOfContinuousStatesChanged = fmi2False;
    e->nextEventTimeDefined = fmi2False;
    e->nextEventTime = 0.0;
    return fmi2OK;
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *enter,
                                       fmi2Boolean *term) {
    (void)c; (void)no_set;
    *enter = fmi2False;
    *term = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    return set_time(enter(c, S_INIT | S_RUNNING, "fmi2SetTime"), t);
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) { (void)c; (void)x; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) { (void)c; (void)d; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) { (void)c; (void)e; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) { (void)c; (void)x; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) { (void)c; (void)x; return n ? fmi2Error : fmi2OK; }
