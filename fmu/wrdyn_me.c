/* FMI 2.0 Model Exchange wrapper around the wrdyn dynamics' right-hand side compiled from
 * numba's LLVM IR (wrdyn_deriv, see wrdyn/fmu/build.py and wrdyn/fmu/dynamics_me.py).
 *
 * One instance = its states x, their derivatives, the record of the wheel-rail contact, the
 * speed input and one memory block (the system's data and workspace, from
 * resources/wrdyn_image.bin). The derivatives are computed lazily: on the first
 * fmi2GetDerivatives or output get after a state, the time or the speed changed.
 * wrdyn_me_config.h (generated) defines NX, NREC, NOUT, NMEM, WRDYN_GUID, X_START, OUT_IDX,
 * SPEED_START, SPEED_LO, SPEED_HI and the value references: 0 speed, 1..NX the states,
 * NX+1..2NX their derivatives, 2NX+1.. the outputs.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "wrdyn_me_config.h"
#include "wrdyn_image.h"

extern long long wrdyn_deriv(double t, double *x, double *inp, double *dx, double *rec,
                             double *mem);

#define ME_MAGIC 0x5752444d
enum { M_INSTANTIATED = 1, M_INIT = 2, M_EVENT = 4, M_CONT = 8, M_TERMINATED = 16 };
#define M_ANY 31

typedef struct {
    int magic, fmi_state, dirty, logging;
    double time, speed;
    double x[NX], dx[NX], rec[NREC];
    double *mem;
    fmi2CallbackFunctions cb;
    char name[128];
} Model;

static void say(Model *m, fmi2Status st, const char *fmt, ...) {
    va_list ap;
    if (m) { va_start(ap, fmt); wrdyn_vlog(&m->cb, m->name, st, "logStatusError", fmt, ap); va_end(ap); }
}

static Model *live(fmi2Component c, int allowed, const char *fn) {
    Model *m = (Model *)c;
    if (!m || m->magic != ME_MAGIC) return NULL;
    if (!(m->fmi_state & allowed)) { say(m, fmi2Error, "%s is not allowed now", fn); return NULL; }
    return m;
}

/* derivatives and record at the current time, states and speed */
static fmi2Status evaluate(Model *m) {
    int k;
    long long st;
    if (!m->dirty) return fmi2OK;
    if (!isfinite(m->speed) || m->speed < SPEED_LO || m->speed > SPEED_HI) {
        say(m, fmi2Error, "input speed is %g: it must be finite and within [%g, %g] m/s",
            m->speed, SPEED_LO, SPEED_HI);
        return fmi2Error;
    }
    for (k = 0; k < NX; k++)
        if (!isfinite(m->x[k]) || (k < NX - 1 && fabs(m->x[k]) > 1e3)) {
            say(m, fmi2Error, "state %d is %g: not finite or beyond 1e3", k, m->x[k]);
            return fmi2Error;
        }
    st = wrdyn_deriv(m->time, m->x, &m->speed, m->dx, m->rec, m->mem);
    for (k = 0; k < NX; k++)
        if (!isfinite(m->dx[k])) {
            say(m, fmi2Error, "derivative %d is not finite (contact status %lld)", k, st);
            return fmi2Error;
        }
    m->dirty = 0;
    if (st != 0 && m->logging)
        m->cb.logger(m->cb.componentEnvironment, m->name, fmi2OK, "logStatusWarning",
                     "contact status %lld", st);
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
    if (type != fmi2ModelExchange || !guid || strcmp(guid, WRDYN_GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "this FMU is Model Exchange only, GUID %s", WRDYN_GUID);
        return NULL;
    }
    m = (Model *)calloc(1, sizeof(Model));
    if (m) m->mem = wrdyn_read_image(cb, name, res, (size_t)NMEM);
    if (!m || !m->mem) { free(m); return NULL; }
    *m = (Model){.magic = ME_MAGIC, .fmi_state = M_INSTANTIATED, .logging = logging, .cb = *cb,
                 .mem = m->mem};
    snprintf(m->name, sizeof m->name, "%s", name ? name : "wrdyn");
    start_values(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Model *m = live(c, M_ANY, "fmi2FreeInstance");
    if (m) { m->magic = 0; free(m->mem); free(m); }
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    Model *m = live(c, M_ANY, "fmi2SetDebugLogging");
    (void)n; (void)cats;
    if (m) m->logging = on;
    return m ? fmi2OK : fmi2Error;
}

static fmi2Status go(fmi2Component c, int allowed, int to, const char *fn) {
    Model *m = live(c, allowed, fn);
    if (!m) return fmi2Error;
    m->fmi_state = to;
    return fmi2OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real tol, fmi2Real t0,
                               fmi2Boolean b, fmi2Real stop) {
    Model *m = live(c, M_INSTANTIATED, "fmi2SetupExperiment");
    (void)a; (void)tol; (void)b; (void)stop;
    if (!m || !isfinite(t0)) return fmi2Error;
    m->time = t0;
    m->dirty = 1;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return go(c, M_INSTANTIATED, M_INIT, "fmi2EnterInitializationMode"); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return go(c, M_INIT, M_EVENT, "fmi2ExitInitializationMode"); }
fmi2Status fmi2EnterEventMode(fmi2Component c) { return go(c, M_EVENT | M_CONT, M_EVENT, "fmi2EnterEventMode"); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return go(c, M_EVENT, M_CONT, "fmi2EnterContinuousTimeMode"); }
fmi2Status fmi2Terminate(fmi2Component c) { return go(c, M_EVENT | M_CONT, M_TERMINATED, "fmi2Terminate"); }
fmi2Status fmi2Reset(fmi2Component c) {          /* back to the start values, instantiated */
    Model *m = live(c, M_ANY, "fmi2Reset");
    if (m) { start_values(m); m->fmi_state = M_INSTANTIATED; }
    return m ? fmi2OK : fmi2Error;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *e) {
    if (!live(c, M_EVENT, "fmi2NewDiscreteStates") || !e) return fmi2Error;
    memset(e, 0, sizeof *e);
    return fmi2OK;
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *ev,
                                       fmi2Boolean *term) {
    (void)no_set;
    if (!live(c, M_CONT, "fmi2CompletedIntegratorStep") || !ev || !term) return fmi2Error;
    *ev = fmi2False;
    *term = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) {
    Model *m = live(c, M_INSTANTIATED | M_INIT | M_EVENT | M_CONT, "fmi2SetTime");
    if (!m || !isfinite(t)) return fmi2Error;
    if (t != m->time) m->dirty = 1;
    m->time = t;
    return fmi2OK;
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    Model *m = live(c, M_INIT | M_EVENT | M_CONT, "fmi2SetContinuousStates");
    if (!m || n != NX || !x) return fmi2Error;
    if (memcmp(m->x, x, sizeof m->x) != 0) { memcpy(m->x, x, sizeof m->x); m->dirty = 1; }
    return fmi2OK;
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    Model *m = live(c, M_ANY, "fmi2GetContinuousStates");
    if (!m || n != NX || !x) return fmi2Error;
    memcpy(x, m->x, sizeof m->x);
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real d[], size_t n) {
    Model *m = live(c, M_ANY, "fmi2GetDerivatives");
    fmi2Status st;
    if (!m || n != NX || !d) return fmi2Error;
    st = evaluate(m);
    memcpy(d, m->dx, sizeof m->dx);
    return st;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    size_t k;
    if (!live(c, M_ANY, "fmi2GetNominalsOfContinuousStates") || n != NX || !x) return fmi2Error;
    for (k = 0; k < n; k++) x[k] = X_NOMINAL[k];
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real e[], size_t n) {
    (void)e;
    return live(c, M_ANY, "fmi2GetEventIndicators") && n == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = live(c, M_ANY, "fmi2GetReal");
    size_t k;
    fmi2Status st = fmi2OK;
    if (!m || (n && (!vr || !v))) return fmi2Error;
    for (k = 0; k < n; k++) {
        fmi2ValueReference r = vr[k];
        if (r == 0) v[k] = m->speed;
        else if (r <= NX) v[k] = m->x[r - 1];
        else if (r <= 2 * NX + NOUT) {
            if (st == fmi2OK) st = evaluate(m);
            v[k] = r <= 2 * NX ? m->dx[r - NX - 1] : m->rec[OUT_IDX[r - 2 * NX - 1]];
        } else { say(m, fmi2Error, "no Real value reference %u", r); return fmi2Error; }
    }
    return st;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = live(c, M_INSTANTIATED | M_INIT | M_EVENT | M_CONT, "fmi2SetReal");
    size_t k;
    if (!m || (n && (!vr || !v))) return fmi2Error;
    for (k = 0; k < n; k++) {
        if (vr[k] == 0) m->speed = v[k];
        else if (vr[k] <= NX && (m->fmi_state & (M_INSTANTIATED | M_INIT))) m->x[vr[k] - 1] = v[k];
        else { say(m, fmi2Error, "Real value reference %u cannot be set now", vr[k]); return fmi2Error; }
        m->dirty = 1;
    }
    return fmi2OK;
}

/* what this FMU does not have: no Integer, Boolean or String variables, no FMU state, no
   directional derivatives, no Co-Simulation */
#define NONE(fn, args) fmi2Status fn args { return fmi2Error; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK; }
NONE(fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate *s))
NONE(fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate s))
NONE(fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate *s))
NONE(fmi2SerializedFMUstateSize, (fmi2Component c, fmi2FMUstate s, size_t *n))
NONE(fmi2SerializeFMUstate, (fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n))
NONE(fmi2DeSerializeFMUstate, (fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s))
NONE(fmi2GetDirectionalDerivative, (fmi2Component c, const fmi2ValueReference a[], size_t na,
                                    const fmi2ValueReference b[], size_t nb, const fmi2Real d[],
                                    fmi2Real z[]))
