/* FMI 2.0 wrapper (Co-Simulation and Model Exchange, no continuous states) around the wrdyn
 * contact kernel compiled from numba's LLVM IR (wrdyn_step, see wrdyn/fmu/build.py).
 *
 * One instance = its input, parameter and output vectors, one memory block (the kernel's
 * data and workspace, initialised from resources/wrdyn_image.bin) and the list of the FMU
 * states it handed out (all freed with it). Outputs are recomputed lazily, on the first get
 * of an output, doStep or directional derivative after an input or parameter took a new
 * value (setting the values it already has costs nothing). Bad input -> fmi2Error with a
 * logged message, and the instance in the error state; no contact -> zero forces, status 2,
 * fmi2OK. The calls each state allows: wrdyn_fsm.h. In instantiated, fmi2GetReal and
 * fmi2GetInteger read inputs and parameters (their start values or what was set) without
 * running the kernel; an output there is an error (it exists from initialization mode on).
 * wrdyn_config.h (generated at build time) defines N_IN, N_PAR, N_RPAR, N_OUT, N_ROUT, NMEM,
 * WRDYN_GUID, the start values and the value references.
 */
#define _DEFAULT_SOURCE          /* MAP_ANONYMOUS (wrdyn_image.h) under a strict -std */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "wrdyn_config.h"
#include "wrdyn_fsm.h"
#include "wrdyn_image.h"

extern long long wrdyn_step(double *inp, double *par, double *out, double *mem);

#define WRDYN_MAGIC 0x57524459
#define ANY_KIND (-1)
#define CS fmi2CoSimulation
#define ME fmi2ModelExchange

typedef struct {          /* what an FMU state holds (the block is scratch) */
    double inp[N_IN], par[N_PAR], out[N_OUT];
    double time;
    int dirty, status, fmi_state, pad;
} Data;

typedef struct State {
    struct State *next;
    Data d;
} State;

typedef struct {
    Head h;               /* first: wrdyn_enter() reads it */
    Data v;               /* the current values; v.fmi_state unused (h.fmi_state holds it) */
    double *mem;
    State *states;        /* every state from fmi2GetFMUstate / fmi2DeSerializeFMUstate */
    double rec[N_IN + N_PAR];   /* the inputs and parameters of the block's freeze records: */
    int has_rec;                /* the last kernel call in record mode (not a state's part) */
} Instance;

/* the serialized state: "WRDYNSTA" | uint32 version | uint32 bytes of Data | uint64 GUID hash
   | Data (this platform's layout: a state is read back by the same binary) */
#define STATE_HEADER 24
#define STATE_BYTES (STATE_HEADER + sizeof(Data))

static const char *STATUS_TEXT[] = {"ok", "not converged", "no contact", "bad input",
                                    "patch at grid edge", "derailed", "grid too large"};
#define ST_BAD_INPUT 3
#define ST_GRID_TOO_LARGE 6

static Instance *enter(fmi2Component c, int allowed, int kind, const char *fn) {
    return (Instance *)wrdyn_enter(c, WRDYN_MAGIC, allowed, kind, fn);
}
#define FAIL(s, ...) wrdyn_fail(&(s)->h, __VA_ARGS__)

/* the block's freeze records (wrdyn.contact.point_kernels, "Frozen grids") now belong to
   the current inputs and parameters */
static void note_record(Instance *c) {
    memcpy(c->rec, c->v.inp, sizeof c->v.inp);
    memcpy(c->rec + N_IN, c->v.par, sizeof c->v.par);
    c->has_rec = 1;
}

static fmi2Status compute(Instance *c) {
    long long st;
    int k;
    if (!c->v.dirty)
        return c->v.status == ST_BAD_INPUT ? FAIL(c, "bad input (see above)")
             : c->v.status == ST_GRID_TOO_LARGE ? FAIL(c, "grid too large (see above)") : fmi2OK;
    st = wrdyn_step(c->v.inp, c->v.par, c->v.out, c->mem);
    note_record(c);
    c->v.dirty = 0;
    c->v.status = st >= 0 && st <= 6 ? (int)st : ST_BAD_INPUT;
    if (c->v.status == ST_GRID_TOO_LARGE)
        return FAIL(c, "grid too large: with the fixed dx = %g m a contact patch needs more than "
                    "the FMU's KP / exact grid of 64 x 64 cells; give a larger dx, or dx = 0 to "
                    "size each grid from its patch", c->v.par[PAR_DX]);
    if (c->v.status == ST_BAD_INPUT) {
        for (k = 0; k < N_IN; k++)
            if (!isfinite(c->v.inp[k]) || c->v.inp[k] < IN_LO[k] || c->v.inp[k] > IN_HI[k])
                return FAIL(c, "input %s is %g: it must be finite and within [%g, %g]",
                            IN_NAMES[k], c->v.inp[k], IN_LO[k], IN_HI[k]);
        for (k = 0; k < N_PAR; k++)
            if (!isfinite(c->v.par[k]) || c->v.par[k] < PAR_LO[k] || c->v.par[k] > PAR_HI[k])
                return FAIL(c, "parameter %s is %g: it must be finite and within [%g, %g]",
                            PAR_NAMES[k], c->v.par[k], PAR_LO[k], PAR_HI[k]);
        return FAIL(c, "bad input: normal_mode 0 needs load.left and load.right of at least "
                    "1e-3 N (got %g, %g), the wheelset must reach both rails (ws.y %g m), and "
                    "rolling_radius must be 0 or within [0.05, 5] m (got %g)",
                    c->v.inp[IN_LOAD_LEFT], c->v.inp[IN_LOAD_RIGHT], c->v.inp[0],
                    c->v.par[PAR_RROLL]);
    }
    if (st != 0)
        wrdyn_log(&c->h, fmi2OK, LOG_WARNING, "kernel status %lld (%s)", st, STATUS_TEXT[st]);
    return fmi2OK;
}

static void set_defaults(Instance *c) {
    memcpy(c->v.inp, IN_START, sizeof c->v.inp);
    memcpy(c->v.par, PAR_START, sizeof c->v.par);
    memset(c->v.out, 0, sizeof c->v.out);
    c->v.dirty = 1;
    c->v.status = 0;
    c->v.time = 0.0;
}

/* an Integer kept as a double (parameters, integer outputs): always integral and in range
   (set by fmi2SetInteger, the kernel or a validated state); clamped all the same */
static fmi2Integer to_int(double x) {
    if (!(x >= (double)INT_MIN)) return INT_MIN;
    if (x > (double)INT_MAX) return INT_MAX;
    return (fmi2Integer)x;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2SetDebugLogging");
    return s ? wrdyn_debug_logging(&s->h, on, n, cats) : fmi2Error;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String resources, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    Instance *c;
    (void)visible;
    if (!cb || !cb->logger) return NULL;
    c = (Instance *)calloc(1, sizeof(Instance));
    if (!c) return NULL;
    if (wrdyn_head(&c->h, WRDYN_MAGIC, type, name, cb, logging) != 0) { free(c); return NULL; }
    if (type != fmi2CoSimulation && type != fmi2ModelExchange)
        wrdyn_log(&c->h, fmi2Error, LOG_ERROR, "fmi2Instantiate: unknown fmuType %d", (int)type);
    else if (!guid || strcmp(guid, WRDYN_GUID) != 0)
        wrdyn_log(&c->h, fmi2Error, LOG_ERROR, "GUID %.100s does not match this binary (%s)",
                  guid ? guid : "(NULL)", WRDYN_GUID);
    else
        c->mem = wrdyn_read_image(&c->h, resources, (size_t)NMEM, WRDYN_GUID);
    if (!c->mem) {
        wrdyn_head_free(&c->h);
        free(c);
        return NULL;
    }
    set_defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2FreeInstance");
    if (!s) return;
    while (s->states) {              /* FMI 2.0 section 2.1.5: frees all memory */
        State *t = s->states;
        s->states = t->next;
        free(t);
    }
    wrdyn_head_free(&s->h);
    wrdyn_free_block(s->mem, (size_t)NMEM);
    free(s);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_def, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean stop_def, fmi2Real stop) {
    Instance *s = enter(c, A_SETUP, ANY_KIND, "fmi2SetupExperiment");
    (void)tol_def; (void)tol; (void)stop_def; (void)stop;
    if (!s) return fmi2Error;
    if (!isfinite(t0)) return FAIL(s, "fmi2SetupExperiment: start time %g is not finite", t0);
    s->v.time = t0;
    return fmi2OK;
}
/* enter() and, when allowed, the move to state `to` */
static Instance *move_to(fmi2Component c, int allowed, int kind, int to, const char *fn) {
    Instance *s = enter(c, allowed, kind, fn);
    if (s) s->h.fmi_state = to;
    return s;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return move_to(c, A_SETUP, ANY_KIND, F_INIT, "fmi2EnterInitializationMode") ? fmi2OK : fmi2Error;
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *s = enter(c, A_EXIT_INIT, ANY_KIND, "fmi2ExitInitializationMode");
    if (!s) return fmi2Error;
    s->h.fmi_state = s->h.kind == CS ? F_STEP : F_EVENT;
    return compute(s);
}
fmi2Status fmi2Terminate(fmi2Component c) {
    return move_to(c, A_TERMINATE, ANY_KIND, F_TERMINATED, "fmi2Terminate") ? fmi2OK : fmi2Error;
}
fmi2Status fmi2Reset(fmi2Component c) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2Reset");
    if (!s) return fmi2Error;
    set_defaults(s);
    s->h.fmi_state = F_INSTANTIATED;
    return fmi2OK;
}

/* where value reference r of a Real lives: 0 input, 1 parameter, 2 output, -1 none */
static int real_slot(fmi2ValueReference r, double **slot, Instance *s) {
    if (r < N_IN) { *slot = &s->v.inp[r]; return 0; }
    if (r < N_IN + N_RPAR) { *slot = &s->v.par[r - N_IN]; return 1; }
    if (r < N_IN + N_RPAR + N_ROUT) { *slot = &s->v.out[r - N_IN - N_RPAR]; return 2; }
    return -1;
}
static int int_slot(fmi2ValueReference r, double **slot, Instance *s) {
    if (r < N_PAR - N_RPAR) { *slot = &s->v.par[N_RPAR + r]; return 1; }
    if (r < N_PAR - N_RPAR + N_OUT - N_ROUT) {
        *slot = &s->v.out[N_ROUT + r - (N_PAR - N_RPAR)];
        return 2;
    }
    return -1;
}

/* the checks shared by fmi2GetReal and fmi2GetInteger: every reference known, outputs not
   in instantiated, and the kernel run when an output is asked for */
static fmi2Status get_prepare(Instance *s, const fmi2ValueReference vr[], size_t n, int real,
                              const char *fn) {
    size_t k;
    int output = 0;
    for (k = 0; k < n; k++) {
        double *slot = NULL;
        int kind = real ? real_slot(vr[k], &slot, s) : int_slot(vr[k], &slot, s);
        if (kind < 0) return FAIL(s, "%s: no %s value reference %u", fn, real ? "Real" : "Integer", vr[k]);
        if (kind == 2) output = 1;
    }
    if (output && s->h.fmi_state == F_INSTANTIATED)
        return FAIL(s, "%s: outputs exist from initialization mode on; in instantiated only "
                    "inputs and parameters can be read", fn);
    return output ? compute(s) : fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *s = enter(c, A_GET | F_INSTANTIATED, ANY_KIND, "fmi2GetReal");
    size_t k;
    if (!s) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(s, "fmi2GetReal: NULL value references or values");
    if (get_prepare(s, vr, n, 1, "fmi2GetReal") != fmi2OK) return fmi2Error;
    for (k = 0; k < n; k++) {
        double *slot = NULL;
        real_slot(vr[k], &slot, s);
        v[k] = *slot;
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Instance *s = enter(c, A_GET | F_INSTANTIATED, ANY_KIND, "fmi2GetInteger");
    size_t k;
    if (!s) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(s, "fmi2GetInteger: NULL value references or values");
    if (get_prepare(s, vr, n, 0, "fmi2GetInteger") != fmi2OK) return fmi2Error;
    for (k = 0; k < n; k++) {
        double *slot = NULL;
        int_slot(vr[k], &slot, s);
        v[k] = to_int(*slot);
    }
    return fmi2OK;
}

/* Boolean and String: this FMU has none (n = 0 is a valid empty call) */
static fmi2Status none(fmi2Component c, int allowed, size_t n, const char *fn) {
    Instance *s = enter(c, allowed, ANY_KIND, fn);
    if (!s) return fmi2Error;
    return n ? FAIL(s, "%s: this FMU has no such variables", fn) : fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)vr; (void)v;
    return none(c, A_GET | F_INSTANTIATED, n, "fmi2GetBoolean");
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)vr; (void)v;
    return none(c, A_GET | F_INSTANTIATED, n, "fmi2GetString");
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v;
    return none(c, A_SET_DISCRETE, n, "fmi2SetBoolean");
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)vr; (void)v;
    return none(c, A_SET_DISCRETE, n, "fmi2SetString");
}

/* change detection: a value that differs from the stored one (bitwise: a NaN replaced by a
   NaN counts as changed, so that it is reported again) marks the outputs stale; setting the
   same values again costs no kernel call */
static void changed(Instance *s, double *slot, double v) {
    if (memcmp(slot, &v, sizeof v) != 0 || v != v) {
        *slot = v;
        s->v.dirty = 1;
    }
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *s = enter(c, A_SET_REAL, ANY_KIND, "fmi2SetReal");
    size_t k;
    if (!s) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(s, "fmi2SetReal: NULL value references or values");
    for (k = 0; k < n; k++) {          /* all checked before any is set */
        double *slot = NULL;
        int kind = real_slot(vr[k], &slot, s);
        if (kind < 0 || kind == 2)
            return FAIL(s, "fmi2SetReal: Real value reference %u cannot be set", vr[k]);
        if (kind == 1 && s->h.fmi_state == F_CONT)    /* tunable: between steps or events */
            return FAIL(s, "fmi2SetReal: parameter %s can be changed in event mode, not in "
                        "continuous-time mode", PAR_NAMES[vr[k] - N_IN]);
    }
    for (k = 0; k < n; k++) {
        double *slot = NULL;
        real_slot(vr[k], &slot, s);
        changed(s, slot, v[k]);
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Instance *s = enter(c, A_SET_DISCRETE, ANY_KIND, "fmi2SetInteger");
    size_t k;
    if (!s) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(s, "fmi2SetInteger: NULL value references or values");
    for (k = 0; k < n; k++)
        if (vr[k] >= N_PAR - N_RPAR)
            return FAIL(s, "fmi2SetInteger: Integer value reference %u cannot be set", vr[k]);
    for (k = 0; k < n; k++) changed(s, &s->v.par[N_RPAR + vr[k]], (double)v[k]);
    return fmi2OK;
}

/* FMU states (FMI 2.0 section 2.1.8). Each lives in its instance's list: a pointer not in
   the list (foreign, freed, forged) is refused without being read. */
static State **find_state(Instance *s, const void *t) {
    State **p = &s->states;
    while (*p && *p != t) p = &(*p)->next;
    return *p ? p : NULL;
}
static State *new_state(Instance *s) {
    State *t = (State *)calloc(1, sizeof(State));
    if (t) { t->next = s->states; s->states = t; }
    return t;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2GetFMUstate");
    State *t;
    if (!s) return fmi2Error;
    if (!state) return FAIL(s, "fmi2GetFMUstate: NULL state pointer");
    if (*state && !find_state(s, *state))
        return FAIL(s, "fmi2GetFMUstate: *state is not NULL and not a state of this instance");
    t = *state ? (State *)*state : new_state(s);
    if (!t) return FAIL(s, "fmi2GetFMUstate: out of memory");
    t->d = s->v;
    t->d.fmi_state = s->h.fmi_state;
    *state = t;
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2SetFMUstate");
    State *t;
    if (!s) return fmi2Error;
    if (!state || !find_state(s, state))
        return FAIL(s, "fmi2SetFMUstate: not a state of this instance");
    t = (State *)state;
    s->v = t->d;
    s->h.fmi_state = t->d.fmi_state;
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2FreeFMUstate");
    State **p, *t;
    if (!s) return fmi2Error;
    if (!state || !*state) return fmi2OK;          /* a NULL state: the call is ignored */
    p = find_state(s, *state);
    if (!p) return FAIL(s, "fmi2FreeFMUstate: not a state of this instance (freed twice?)");
    t = *p;
    *p = t->next;
    free(t);
    *state = NULL;
    return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2SerializedFMUstateSize");
    if (!s) return fmi2Error;
    if (!size) return FAIL(s, "fmi2SerializedFMUstateSize: NULL size pointer");
    if (!state || !find_state(s, state))
        return FAIL(s, "fmi2SerializedFMUstateSize: not a state of this instance");
    *size = STATE_BYTES;
    return fmi2OK;
}
static void put_u32(fmi2Byte *b, uint32_t v) { int k; for (k = 0; k < 4; k++) b[k] = (fmi2Byte)(v >> (8 * k)); }
static void put_u64(fmi2Byte *b, uint64_t v) { int k; for (k = 0; k < 8; k++) b[k] = (fmi2Byte)(v >> (8 * k)); }

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte buf[], size_t size) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2SerializeFMUstate");
    if (!s) return fmi2Error;
    if (!buf) return FAIL(s, "fmi2SerializeFMUstate: NULL buffer");
    if (!state || !find_state(s, state))
        return FAIL(s, "fmi2SerializeFMUstate: not a state of this instance");
    if (size < STATE_BYTES)
        return FAIL(s, "fmi2SerializeFMUstate: %zu bytes given, %zu needed", size, (size_t)STATE_BYTES);
    memcpy(buf, "WRDYNSTA", 8);
    put_u32(buf + 8, 1);
    put_u32(buf + 12, (uint32_t)sizeof(Data));
    put_u64(buf + 16, wrdyn_hash(WRDYN_GUID));
    memcpy(buf + STATE_HEADER, &((State *)state)->d, sizeof(Data));
    return fmi2OK;
}

static int integral_int(double x) { return x == floor(x) && x >= INT_MIN && x <= INT_MAX; }

/* NULL, or why d cannot be a state of this instance's kind */
static const char *bad_data(const Instance *s, const Data *d) {
    int k, states = s->h.kind == CS ? F_INSTANTIATED | F_INIT | F_STEP | F_TERMINATED | F_ERROR
                                    : F_INSTANTIATED | F_INIT | F_EVENT | F_CONT | F_TERMINATED | F_ERROR;
    if (!(d->fmi_state & states) || (d->fmi_state & (d->fmi_state - 1)))
        return "its machine state is not one of this instance's kind";
    if ((d->dirty != 0 && d->dirty != 1) || d->status < 0 || d->status > 5 || d->pad)
        return "its flags are out of range";
    if (!isfinite(d->time)) return "its time is not finite";
    for (k = N_RPAR; k < N_PAR; k++)
        if (!integral_int(d->par[k])) return "an Integer parameter is not an integer";
    for (k = N_ROUT; k < N_OUT; k++)
        if (!integral_int(d->out[k])) return "an Integer output is not an integer";
    return NULL;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte buf[], size_t size, fmi2FMUstate *state) {
    Instance *s = enter(c, A_ANY, ANY_KIND, "fmi2DeSerializeFMUstate");
    const unsigned char *b = (const unsigned char *)buf;
    const char *why = NULL;
    Data d;
    State *t;
    if (!s) return fmi2Error;
    if (!buf || !state) return FAIL(s, "fmi2DeSerializeFMUstate: NULL buffer or state pointer");
    if (size != STATE_BYTES) why = "its length is not that of a wrdyn state";
    else if (memcmp(b, "WRDYNSTA", 8) != 0) why = "it is not a wrdyn state (magic number)";
    else if (wrdyn_u32(b + 8) != 1 || wrdyn_u32(b + 12) != sizeof(Data)) why = "its version or layout differs";
    else if (wrdyn_u64(b + 16) != wrdyn_hash(WRDYN_GUID)) why = "it belongs to another build (GUID)";
    else {
        memcpy(&d, b + STATE_HEADER, sizeof d);
        why = bad_data(s, &d);
    }
    if (why) return FAIL(s, "fmi2DeSerializeFMUstate: refused: %s", why);
    t = new_state(s);             /* the state is output only: a new one every call */
    if (!t) return FAIL(s, "fmi2DeSerializeFMUstate: out of memory");
    t->d = d;
    *state = t;
    return fmi2OK;
}

/* Directional derivatives of Real outputs (unknowns) along a direction of Real inputs (knowns):
   central differences of the kernel, (f(u + eps w) - f(u - eps w)) / (2 eps) times |dv|,
   where w = dv / |dv| (|dv| the largest seed: no overflow for seeds up to DBL_MAX) summed
   per input (a reference listed twice counts twice), and eps = 1 / max_k(|w_k| / FD_STEP_k)
   (wrdyn.fmu.variables.FD_STEP), on the instance's own memory block; its inputs and outputs
   are left as they were. The two perturbed evaluations run frozen (the block's freeze mode
   at MEM_FREEZE set to FZ_FROZEN): on the KP / exact grids, switch choices and load paths
   the base evaluation recorded, so the difference is that of one smooth function and not
   of grids resized between the two (wrdyn.contact.point_kernels, "Frozen grids"); when the
   records are not the current values' (an FMU state was restored), the base evaluation
   runs again first to record them. */
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    Instance *s = enter(c, A_DIRECTIONAL, ANY_KIND, "fmi2GetDirectionalDerivative");
    double base[N_IN], dir[N_IN], xp[N_OUT], xm[N_OUT], big = 0.0, scale = 0.0, eps;
    long long s1, s2;
    size_t k;
    if (!s) return fmi2Error;
    if ((nKnown && (!vKnown || !dvKnown)) || (nUnknown && (!vUnknown || !dvUnknown)))
        return FAIL(s, "directional derivative: NULL value references, seeds or results");
    for (k = 0; k < nKnown; k++) {
        if (vKnown[k] >= N_IN)
            return FAIL(s, "directional derivative: value reference %u is not a Real input", vKnown[k]);
        if (!isfinite(dvKnown[k]))
            return FAIL(s, "directional derivative: seed %g of %s is not finite", dvKnown[k],
                        IN_NAMES[vKnown[k]]);
        if (fabs(dvKnown[k]) > big) big = fabs(dvKnown[k]);
    }
    for (k = 0; k < nUnknown; k++)
        if (vUnknown[k] < N_IN + N_RPAR || vUnknown[k] >= N_IN + N_RPAR + N_ROUT)
            return FAIL(s, "directional derivative: value reference %u is not a Real output", vUnknown[k]);
    if (compute(s) != fmi2OK) return fmi2Error;
    memset(dir, 0, sizeof dir);
    for (k = 0; big > 0.0 && k < nKnown; k++) dir[vKnown[k]] += dvKnown[k] / big;   /* |.| <= nKnown */
    for (k = 0; k < N_IN; k++)
        if (fabs(dir[k]) / FD_STEP[k] > scale) scale = fabs(dir[k]) / FD_STEP[k];
    if (scale == 0.0) {                   /* no seed, or seeds that cancel */
        for (k = 0; k < nUnknown; k++) dvUnknown[k] = 0.0;
        return fmi2OK;
    }
    eps = 1.0 / scale;                    /* >= min FD_STEP / nKnown: never 0 */
    if (!s->has_rec || memcmp(s->rec, s->v.inp, sizeof s->v.inp) != 0
            || memcmp(s->rec + N_IN, s->v.par, sizeof s->v.par) != 0) {
        wrdyn_step(s->v.inp, s->v.par, xp, s->mem);       /* records; outputs unchanged */
        note_record(s);
    }
    memcpy(base, s->v.inp, sizeof base);
    s->mem[MEM_FREEZE] = FZ_FROZEN;
    for (k = 0; k < N_IN; k++) s->v.inp[k] = base[k] + eps * dir[k];
    s1 = wrdyn_step(s->v.inp, s->v.par, xp, s->mem);
    for (k = 0; k < N_IN; k++) s->v.inp[k] = base[k] - eps * dir[k];
    s2 = wrdyn_step(s->v.inp, s->v.par, xm, s->mem);
    s->mem[MEM_FREEZE] = FZ_RECORD;
    memcpy(s->v.inp, base, sizeof base);
    if (s1 == 3 || s2 == 3)
        return FAIL(s, "directional derivative: the perturbed inputs (eps = %g) leave the "
                    "valid range", eps);
    for (k = 0; k < nUnknown; k++) {
        size_t o = vUnknown[k] - N_IN - N_RPAR;
        double d = (xp[o] - xm[o]) / (2.0 * eps) * big;
        if (!isfinite(d))
            return FAIL(s, "directional derivative: the result overflows (seeds up to %g)", big);
        dvUnknown[k] = d;
    }
    return fmi2OK;
}

/* Co-Simulation (section 4) */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real v[]) {
    Instance *s = enter(c, A_SET_INPUT_DER, CS, "fmi2SetRealInputDerivatives");
    (void)vr; (void)n; (void)order; (void)v;
    return s ? FAIL(s, "input derivatives are not supported (canInterpolateInputs false)") : fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real v[]) {
    Instance *s = enter(c, A_GET_OUTPUT_DER, CS, "fmi2GetRealOutputDerivatives");
    (void)vr; (void)n; (void)order; (void)v;
    return s ? FAIL(s, "output derivatives are not supported (maxOutputDerivativeOrder 0)") : fmi2Error;
}
/* section 4.2.2: communicationStepSize > 0, and currentCommunicationPoint the end of the last
   step (or the start time): a master that rolls back restores an FMU state first. Accepted
   within 16 ulp of the larger time plus 1e-6 h (a master's own sums of steps). */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Instance *s = enter(c, A_DO_STEP, CS, "fmi2DoStep");
    double tol;
    (void)no_prior;
    if (!s) return fmi2Error;
    if (!isfinite(t) || !isfinite(h) || !(h > 0.0))
        return FAIL(s, "fmi2DoStep(t=%g, h=%g): t must be finite and h > 0", t, h);
    tol = 16.0 * DBL_EPSILON * fmax(fabs(t), fabs(s->v.time)) + 1e-6 * h;
    if (fabs(t - s->v.time) > tol)
        return FAIL(s, "fmi2DoStep: currentCommunicationPoint %.17g is not the end of the last "
                    "step, %.17g (restore an FMU state to go back)", t, s->v.time);
    s->v.time = t + h;
    return compute(s);
}
fmi2Status fmi2CancelStep(fmi2Component c) {
    return enter(c, A_CANCEL, CS, "fmi2CancelStep") ? fmi2OK : fmi2Error;
}

/* fmi2Get*Status (section 4.2.3): a valid kind for which this FMU has nothing (no step is
   ever pending or discarded) answers fmi2Discard; a kind outside fmi2StatusKind, fmi2Error */
static Instance *status_enter(fmi2Component c, int kind, const void *v, const char *fn) {
    Instance *s = enter(c, A_STATUS, CS, fn);
    if (!s) return NULL;
    if (!v) { FAIL(s, "%s: NULL value pointer", fn); return NULL; }
    if (kind < fmi2DoStepStatus || kind > fmi2Terminated) {
        FAIL(s, "%s: unknown status kind %d", fn, kind);
        return NULL;
    }
    return s;
}
static fmi2Status discard(Instance *s, const char *fn, int kind) {
    static const char *KIND[] = {"fmi2DoStepStatus", "fmi2PendingStatus",
                                 "fmi2LastSuccessfulTime", "fmi2Terminated"};
    wrdyn_log(&s->h, fmi2Discard, LOG_DISCARD, "%s(%s): not available (no step of this FMU is "
              "ever pending or discarded)", fn, KIND[kind]);
    return fmi2Discard;
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    Instance *s = status_enter(c, (int)k, v, "fmi2GetStatus");
    return s ? discard(s, "fmi2GetStatus", (int)k) : fmi2Error;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    Instance *s = status_enter(c, (int)k, v, "fmi2GetRealStatus");
    if (!s) return fmi2Error;
    if (k != fmi2LastSuccessfulTime) return discard(s, "fmi2GetRealStatus", (int)k);
    *v = s->v.time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    Instance *s = status_enter(c, (int)k, v, "fmi2GetIntegerStatus");
    return s ? discard(s, "fmi2GetIntegerStatus", (int)k) : fmi2Error;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    Instance *s = status_enter(c, (int)k, v, "fmi2GetBooleanStatus");
    if (!s) return fmi2Error;
    if (k != fmi2Terminated) return discard(s, "fmi2GetBooleanStatus", (int)k);
    *v = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    Instance *s = status_enter(c, (int)k, v, "fmi2GetStringStatus");
    return s ? discard(s, "fmi2GetStringStatus", (int)k) : fmi2Error;
}

/* Model Exchange (section 3; no continuous states, no event indicators) */
static fmi2Status me_move(fmi2Component c, int allowed, int to, const char *fn) {
    return move_to(c, allowed, ME, to, fn) ? fmi2OK : fmi2Error;
}
fmi2Status fmi2EnterEventMode(fmi2Component c) { return me_move(c, A_ENTER_EVENT, F_EVENT, "fmi2EnterEventMode"); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return me_move(c, A_ENTER_CONT, F_CONT, "fmi2EnterContinuousTimeMode"); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    Instance *s = enter(c, A_NEW_DISCRETE, ME, "fmi2NewDiscreteStates");
    if (!s) return fmi2Error;
    if (!e) return FAIL(s, "fmi2NewDiscreteStates: NULL event info");
    memset(e, 0, sizeof *e);          /* nothing needed, no next event */
    return fmi2OK;
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *ev,
                                       fmi2Boolean *term) {
    Instance *s = enter(c, A_COMPLETED, ME, "fmi2CompletedIntegratorStep");
    (void)no_set;
    if (!s) return fmi2Error;
    if (!ev || !term) return FAIL(s, "fmi2CompletedIntegratorStep: NULL result pointer");
    *ev = fmi2False;
    *term = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    Instance *s = enter(c, A_SET_TIME, ME, "fmi2SetTime");
    if (!s) return fmi2Error;
    if (!isfinite(t)) return FAIL(s, "fmi2SetTime: time %g is not finite", t);
    s->v.time = t;
    return fmi2OK;
}
/* the vector calls of a model with no states or indicators: n = 0 only */
static fmi2Status empty_vector(fmi2Component c, int allowed, size_t n, const char *fn) {
    Instance *s = enter(c, allowed, ME, fn);
    if (!s) return fmi2Error;
    return n ? FAIL(s, "%s: this FMU has no continuous states or event indicators (n = %zu)", fn, n)
             : fmi2OK;
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) { (void)x; return empty_vector(c, A_SET_STATES, n, "fmi2SetContinuousStates"); }
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) { (void)d; return empty_vector(c, A_GET_DERIVATIVES, n, "fmi2GetDerivatives"); }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) { (void)e; return empty_vector(c, A_GET_STATES, n, "fmi2GetEventIndicators"); }
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) { (void)x; return empty_vector(c, A_GET_STATES, n, "fmi2GetContinuousStates"); }
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) { (void)x; return empty_vector(c, A_GET_NOMINALS, n, "fmi2GetNominalsOfContinuousStates"); }
