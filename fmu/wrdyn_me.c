/* FMI 2.0 Model Exchange wrapper around the wrdyn dynamics' right-hand side compiled from
 * numba's LLVM IR (wrdyn_deriv, see wrdyn/fmu/build.py and wrdyn/fmu/dynamics_me.py).
 *
 * One instance = its states x, their derivatives, the record of the wheel-rail contact, the
 * speed input and one memory block (the system's data and workspace, from
 * resources/wrdyn_image.bin). The derivatives are computed lazily: on the first
 * fmi2GetDerivatives or output get after a state, the time or the speed changed. The calls
 * each state allows: wrdyn_fsm.h (section 3.2.3 of FMI 2.0); in instantiated, fmi2GetReal
 * reads the speed and the states' start values without running the kernel (derivatives and
 * outputs exist from initialization mode on). No FMU states, no directional derivatives.
 * wrdyn_me_config.h (generated) defines NX, NREC, NOUT, NMEM, WRDYN_GUID, X_START, OUT_IDX,
 * SPEED_START, SPEED_LO, SPEED_HI and the value references: 0 speed, 1..NX the states,
 * NX+1..2NX their derivatives, 2NX+1.. the outputs.
 */
#define _DEFAULT_SOURCE          /* MAP_ANONYMOUS (wrdyn_image.h) under a strict -std */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "wrdyn_me_config.h"
#include "wrdyn_fsm.h"
#include "wrdyn_image.h"

extern long long wrdyn_deriv(double t, double *x, double *inp, double *dx, double *rec,
                             double *mem);

#define ME_MAGIC 0x5752444d
#define ME fmi2ModelExchange

typedef struct {
    Head h;                 /* first: wrdyn_enter() reads it */
    int dirty;
    double time, speed;
    double x[NX], dx[NX], rec[NREC];
    double *mem;
} Model;

static Model *live(fmi2Component c, int allowed, const char *fn) {
    return (Model *)wrdyn_enter(c, ME_MAGIC, allowed, -1, fn);
}
#define FAIL(m, ...) wrdyn_fail(&(m)->h, __VA_ARGS__)

/* derivatives and record at the current time, states and speed */
static fmi2Status evaluate(Model *m) {
    int k;
    long long st;
    if (!m->dirty) return fmi2OK;
    if (!isfinite(m->speed) || m->speed < SPEED_LO || m->speed > SPEED_HI)
        return FAIL(m, "input speed is %g: it must be finite and within [%g, %g] m/s",
                    m->speed, SPEED_LO, SPEED_HI);
    for (k = 0; k < NX; k++)
        if (!isfinite(m->x[k]) || (k < NX - 1 && fabs(m->x[k]) > 1e3))
            return FAIL(m, "state %d is %g: not finite or beyond 1e3", k, m->x[k]);
    st = wrdyn_deriv(m->time, m->x, &m->speed, m->dx, m->rec, m->mem);
    for (k = 0; k < NX; k++)
        if (!isfinite(m->dx[k]))
            return FAIL(m, "derivative %d is not finite (contact status %lld)", k, st);
    m->dirty = 0;
    if (st != 0) wrdyn_log(&m->h, fmi2OK, LOG_WARNING, "contact status %lld", st);
    return fmi2OK;
}

static void start_values(Model *m) {
    memcpy(m->x, X_START, sizeof m->x);
    memset(m->dx, 0, sizeof m->dx);
    memset(m->rec, 0, sizeof m->rec);
    m->speed = SPEED_START;
    m->time = 0.0;
    m->dirty = 1;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible,
                              fmi2Boolean logging) {
    Model *m;
    (void)visible;
    if (!cb || !cb->logger) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    if (wrdyn_head(&m->h, ME_MAGIC, ME, name, cb, logging) != 0) { free(m); return NULL; }
    if (type != fmi2ModelExchange || !guid || strcmp(guid, WRDYN_GUID) != 0)
        wrdyn_log(&m->h, fmi2Error, LOG_ERROR, "this FMU is Model Exchange only, GUID %s (got "
                  "fmuType %d, GUID %.100s)", WRDYN_GUID, (int)type, guid ? guid : "(NULL)");
    else
        m->mem = wrdyn_read_image(&m->h, res, (size_t)NMEM, WRDYN_GUID);
    if (!m->mem) {
        wrdyn_head_free(&m->h);
        free(m);
        return NULL;
    }
    start_values(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Model *m = live(c, A_ANY, "fmi2FreeInstance");
    if (!m) return;
    wrdyn_head_free(&m->h);
    wrdyn_free_block(m->mem, (size_t)NMEM);
    free(m);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    Model *m = live(c, A_ANY, "fmi2SetDebugLogging");
    return m ? wrdyn_debug_logging(&m->h, on, n, cats) : fmi2Error;
}

static fmi2Status go(fmi2Component c, int allowed, int to, const char *fn) {
    Model *m = live(c, allowed, fn);
    if (!m) return fmi2Error;
    m->h.fmi_state = to;
    return fmi2OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean b, fmi2Real stop) {
    Model *m = live(c, A_SETUP, "fmi2SetupExperiment");
    (void)a; (void)tol; (void)b; (void)stop;
    if (!m) return fmi2Error;
    if (!isfinite(t0)) return FAIL(m, "fmi2SetupExperiment: start time %g is not finite", t0);
    m->time = t0;
    m->dirty = 1;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return go(c, A_SETUP, F_INIT, "fmi2EnterInitializationMode"); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return go(c, A_EXIT_INIT, F_EVENT, "fmi2ExitInitializationMode"); }
fmi2Status fmi2EnterEventMode(fmi2Component c) { return go(c, A_ENTER_EVENT, F_EVENT, "fmi2EnterEventMode"); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return go(c, A_ENTER_CONT, F_CONT, "fmi2EnterContinuousTimeMode"); }
fmi2Status fmi2Terminate(fmi2Component c) { return go(c, A_TERMINATE, F_TERMINATED, "fmi2Terminate"); }
fmi2Status fmi2Reset(fmi2Component c) {          /* back to the start values, instantiated */
    Model *m = live(c, A_ANY, "fmi2Reset");
    if (!m) return fmi2Error;
    start_values(m);
    m->h.fmi_state = F_INSTANTIATED;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    Model *m = live(c, A_NEW_DISCRETE, "fmi2NewDiscreteStates");
    if (!m) return fmi2Error;
    if (!e) return FAIL(m, "fmi2NewDiscreteStates: NULL event info");
    memset(e, 0, sizeof *e);
    return fmi2OK;
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *ev,
                                       fmi2Boolean *term) {
    Model *m = live(c, A_COMPLETED, "fmi2CompletedIntegratorStep");
    (void)no_set;
    if (!m) return fmi2Error;
    if (!ev || !term) return FAIL(m, "fmi2CompletedIntegratorStep: NULL result pointer");
    *ev = fmi2False;
    *term = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    Model *m = live(c, A_SET_TIME, "fmi2SetTime");
    if (!m) return fmi2Error;
    if (!isfinite(t)) return FAIL(m, "fmi2SetTime: time %g is not finite", t);
    if (t != m->time) m->dirty = 1;
    m->time = t;
    return fmi2OK;
}
/* the checks of the state-vector calls: n must be NX and the array given */
static Model *vector_enter(fmi2Component c, int allowed, const void *p, size_t n, const char *fn) {
    Model *m = live(c, allowed, fn);
    if (!m) return NULL;
    if (n != NX || !p) { FAIL(m, "%s: needs an array of %d values (got n = %zu%s)", fn, NX, n, p ? "" : ", NULL"); return NULL; }
    return m;
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    Model *m = vector_enter(c, A_SET_STATES, x, n, "fmi2SetContinuousStates");
    if (!m) return fmi2Error;
    if (memcmp(m->x, x, sizeof m->x) != 0) { memcpy(m->x, x, sizeof m->x); m->dirty = 1; }
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    Model *m = vector_enter(c, A_GET_STATES, x, n, "fmi2GetContinuousStates");
    if (!m) return fmi2Error;
    memcpy(x, m->x, sizeof m->x);
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) {
    Model *m = vector_enter(c, A_GET_DERIVATIVES, d, n, "fmi2GetDerivatives");
    if (!m || evaluate(m) != fmi2OK) return fmi2Error;
    memcpy(d, m->dx, sizeof m->dx);
    return fmi2OK;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    Model *m = vector_enter(c, A_GET_NOMINALS, x, n, "fmi2GetNominalsOfContinuousStates");
    size_t k;
    if (!m) return fmi2Error;
    for (k = 0; k < n; k++) x[k] = X_NOMINAL[k];
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) {
    Model *m = live(c, A_GET_STATES, "fmi2GetEventIndicators");
    (void)e;
    if (!m) return fmi2Error;
    return n ? FAIL(m, "fmi2GetEventIndicators: this FMU has no event indicators") : fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = live(c, A_GET | F_INSTANTIATED, "fmi2GetReal");
    size_t k;
    int computed = 0;
    if (!m) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(m, "fmi2GetReal: NULL value references or values");
    for (k = 0; k < n; k++) {
        if (vr[k] > 2 * NX + NOUT) return FAIL(m, "fmi2GetReal: no Real value reference %u", vr[k]);
        if (vr[k] > NX && m->h.fmi_state == F_INSTANTIATED)
            return FAIL(m, "fmi2GetReal: derivatives and outputs exist from initialization "
                        "mode on; in instantiated only the speed and the states can be read");
    }
    for (k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        if (r == 0) v[k] = m->speed;
        else if (r <= NX) v[k] = m->x[r - 1];
        else {
            if (!computed && evaluate(m) != fmi2OK) return fmi2Error;
            computed = 1;
            v[k] = r <= 2 * NX ? m->dx[r - NX - 1] : m->rec[OUT_IDX[r - 2 * NX - 1]];
        }
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = live(c, A_SET_REAL, "fmi2SetReal");
    size_t k;
    if (!m) return fmi2Error;
    if (n && (!vr || !v)) return FAIL(m, "fmi2SetReal: NULL value references or values");
    for (k = 0; k < n; k++)          /* states: start values, before initialization ends */
        if (vr[k] > NX || (vr[k] > 0 && !(m->h.fmi_state & (F_INSTANTIATED | F_INIT))))
            return FAIL(m, "fmi2SetReal: Real value reference %u cannot be set now", vr[k]);
    for (k = 0; k < n; k++) {
        if (vr[k] == 0) m->speed = v[k];
        else m->x[vr[k] - 1] = v[k];
        m->dirty = 1;
    }
    return fmi2OK;
}

/* what this FMU does not have: Integer, Boolean or String variables (n = 0 is a valid empty
   call), FMU states, directional derivatives, Co-Simulation */
static fmi2Status none(fmi2Component c, int allowed, size_t n, const char *fn) {
    Model *m = live(c, allowed, fn);
    if (!m) return fmi2Error;
    return n ? FAIL(m, "%s: this FMU has no such variables", fn) : fmi2OK;
}
static fmi2Status lacks(fmi2Component c, const char *fn) {
    Model *m = live(c, A_ANY, fn);
    return m ? FAIL(m, "%s: not supported by this FMU (see its model description)", fn) : fmi2Error;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { (void)vr; (void)v; return none(c, A_GET | F_INSTANTIATED, n, "fmi2GetInteger"); }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)vr; (void)v; return none(c, A_GET | F_INSTANTIATED, n, "fmi2GetBoolean"); }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)vr; (void)v; return none(c, A_GET | F_INSTANTIATED, n, "fmi2GetString"); }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)vr; (void)v; return none(c, A_SET_DISCRETE, n, "fmi2SetInteger"); }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)vr; (void)v; return none(c, A_SET_DISCRETE, n, "fmi2SetBoolean"); }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)vr; (void)v; return none(c, A_SET_DISCRETE, n, "fmi2SetString"); }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return lacks(c, "fmi2GetFMUstate"); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return lacks(c, "fmi2SetFMUstate"); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return lacks(c, "fmi2FreeFMUstate"); }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)s; (void)n; return lacks(c, "fmi2SerializedFMUstateSize"); }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)s; (void)b; (void)n; return lacks(c, "fmi2SerializeFMUstate"); }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)b; (void)n; (void)s; return lacks(c, "fmi2DeSerializeFMUstate"); }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na,
                                        const fmi2ValueReference b[], size_t nb, const fmi2Real d[],
                                        fmi2Real z[]) {
    (void)a; (void)na; (void)b; (void)nb; (void)d; (void)z;
    return lacks(c, "fmi2GetDirectionalDerivative");
}
