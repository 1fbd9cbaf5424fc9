/* Shared by the wrdyn FMI wrappers: the FMI 2.0 state machine as bit masks, the instance's
 * common head (magic, state, kind, name, callbacks, log categories) and logging.
 *
 * States and the calls each one allows follow the tables of the FMI 2.0 standard: section
 * 3.2.3 (Model Exchange) and 4.2.4 (Co-Simulation). stepInProgress, stepFailed and
 * stepCanceled are never reached (fmi2DoStep never answers fmi2Pending or fmi2Discard), nor
 * is fatal. Any fmi2Error answered by a live instance puts it in the error state (section
 * 2.1.3: "the simulation cannot be continued with this FMU instance"); from there only the
 * calls the tables allow in error: gets, directional derivatives, FMU states (fmi2SetFMUstate
 * restores the machine state the state was taken in), fmi2Reset and fmi2FreeInstance.
 */
#ifndef WRDYN_FSM_H
#define WRDYN_FSM_H
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

enum { F_INSTANTIATED = 1, F_INIT = 2, F_EVENT = 4, F_CONT = 8, F_STEP = 16, F_TERMINATED = 32,
       F_ERROR = 64 };
/* every state an instance can be in */
#define A_LIVE (F_INSTANTIATED | F_INIT | F_EVENT | F_CONT | F_STEP | F_TERMINATED | F_ERROR)
/* fmi2FreeInstance, fmi2Reset, fmi2SetDebugLogging and the six FMU-state calls */
#define A_ANY A_LIVE
#define A_SETUP F_INSTANTIATED                         /* SetupExperiment, EnterInitialization */
#define A_EXIT_INIT F_INIT
#define A_TERMINATE (F_EVENT | F_CONT | F_STEP)
#define A_GET (F_INIT | F_EVENT | F_CONT | F_STEP | F_TERMINATED | F_ERROR)
#define A_SET_REAL (F_INSTANTIATED | F_INIT | F_EVENT | F_CONT | F_STEP)
#define A_SET_DISCRETE (F_INSTANTIATED | F_INIT | F_EVENT | F_STEP)  /* Integer, Boolean, String */
#define A_DIRECTIONAL (F_INIT | F_EVENT | F_CONT | F_STEP | F_TERMINATED | F_ERROR)
/* Model Exchange (section 3.2.3) */
#define A_ENTER_EVENT (F_EVENT | F_CONT)
#define A_NEW_DISCRETE F_EVENT
#define A_ENTER_CONT F_EVENT
#define A_COMPLETED F_CONT
#define A_SET_TIME (F_EVENT | F_CONT)
#define A_SET_STATES F_CONT
#define A_GET_STATES (F_INIT | F_EVENT | F_CONT | F_TERMINATED | F_ERROR)   /* and indicators */
#define A_GET_DERIVATIVES (F_EVENT | F_CONT | F_TERMINATED | F_ERROR)
#define A_GET_NOMINALS (F_INSTANTIATED | F_EVENT | F_CONT | F_TERMINATED | F_ERROR)
/* Co-Simulation (section 4.2.4) */
#define A_SET_INPUT_DER (F_INSTANTIATED | F_INIT | F_STEP)
#define A_GET_OUTPUT_DER (F_STEP | F_TERMINATED | F_ERROR)
#define A_DO_STEP F_STEP
#define A_CANCEL 0                                            /* stepInProgress: never */
#define A_STATUS (F_STEP | F_TERMINATED)

/* the log categories of both model descriptions (<LogCategories>) */
enum { LOG_ERROR = 1, LOG_WARNING = 2, LOG_DISCARD = 4, LOG_ALL = 7 };
static const char *const LOG_NAMES[] = {"logStatusError", "logStatusWarning", "logStatusDiscard"};
#define N_LOG 3

typedef struct {
    int magic;              /* the wrapper's magic number while the instance lives */
    int fmi_state;          /* one F_ bit */
    fmi2Type kind;          /* fmi2ModelExchange or fmi2CoSimulation */
    unsigned log_mask;      /* LOG_ bits that reach the host's logger */
    fmi2CallbackFunctions cb;
    char *name;             /* the host's instance name (a copy) */
} Head;

/* one formatted message through the host's logger, under category bit `cat` (if enabled) */
static void wrdyn_vlog(Head *h, fmi2Status st, unsigned cat, const char *fmt, va_list ap) {
    char buf[1024];
    int k = cat == LOG_ERROR ? 0 : cat == LOG_WARNING ? 1 : 2;
    if (!h || !h->cb.logger || !(h->log_mask & cat)) return;
    vsnprintf(buf, sizeof buf, fmt, ap);
    h->cb.logger(h->cb.componentEnvironment, h->name, st, LOG_NAMES[k], "%s", buf);
}

static void wrdyn_log(Head *h, fmi2Status st, unsigned cat, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    wrdyn_vlog(h, st, cat, fmt, ap);
    va_end(ap);
}

/* log an error, move the instance to the error state; returns fmi2Error */
static fmi2Status wrdyn_fail(Head *h, const char *fmt, ...) {
    va_list ap;
    if (!h) return fmi2Error;
    va_start(ap, fmt);
    wrdyn_vlog(h, fmi2Error, LOG_ERROR, fmt, ap);
    va_end(ap);
    h->fmi_state = F_ERROR;
    return fmi2Error;
}

static const char *wrdyn_state_name(int st) {
    switch (st) {
    case F_INSTANTIATED: return "instantiated";
    case F_INIT: return "initialization mode";
    case F_EVENT: return "event mode";
    case F_CONT: return "continuous-time mode";
    case F_STEP: return "step complete";
    case F_TERMINATED: return "terminated";
    default: return "error";
    }
}

/* the head of a live instance (magic checked) when `fn` is allowed in its state and, for
   kind >= 0, for its kind; else NULL: the caller answers fmi2Error (a live instance is then
   in the error state, with the reason logged) */
static Head *wrdyn_enter(void *c, int magic, int allowed, int kind, const char *fn) {
    Head *h = (Head *)c;
    if (!h || h->magic != magic) return NULL;
    if (kind >= 0 && (int)h->kind != kind) {
        wrdyn_fail(h, "%s is a %s call; this instance is %s", fn,
                   kind == fmi2ModelExchange ? "Model Exchange" : "Co-Simulation",
                   h->kind == fmi2ModelExchange ? "Model Exchange" : "Co-Simulation");
        return NULL;
    }
    if (!(h->fmi_state & allowed)) {
        wrdyn_fail(h, "%s is not allowed in state %s", fn, wrdyn_state_name(h->fmi_state));
        return NULL;
    }
    return h;
}

/* the head's name, callbacks and log mask; -1 (with the reason logged to cb) when the name
   is NULL or blank (FMI 2.0 section 2.1.5: "It is not allowed to provide a null pointer and
   this string must be non-empty") or memory runs out */
static int wrdyn_head(Head *h, int magic, fmi2Type kind, fmi2String name,
                      const fmi2CallbackFunctions *cb, fmi2Boolean logging) {
    size_t k, n = name ? strlen(name) : 0;
    int blank = 1;
    for (k = 0; k < n; k++)
        if (name[k] != ' ' && name[k] != '\t' && name[k] != '\n' && name[k] != '\r') blank = 0;
    if (blank) {
        cb->logger(cb->componentEnvironment, "(no instance name)", fmi2Error, "logStatusError",
                   "fmi2Instantiate: the instance name must be a non-blank string, not %s",
                   name ? "blank" : "NULL");
        return -1;
    }
    h->name = (char *)malloc(n + 1);
    if (!h->name) return -1;
    memcpy(h->name, name, n + 1);
    h->magic = magic;
    h->kind = kind;
    h->fmi_state = F_INSTANTIATED;
    h->cb = *cb;
    h->log_mask = logging ? LOG_ALL : LOG_ERROR;
    return 0;
}

/* fmi2SetDebugLogging (FMI 2.0 section 2.1.5): on with no categories: every category; on
   with categories: exactly those; off with no categories: errors only (the quiet default
   of loggingOn = false); off with categories: those switched off. An unknown category, or
   n > 0 with a NULL list, is an error and changes nothing. */
static fmi2Status wrdyn_debug_logging(Head *h, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    unsigned mask = 0;
    size_t k;
    if (n && !cats) return wrdyn_fail(h, "fmi2SetDebugLogging: %zu categories but no list", n);
    for (k = 0; k < n; k++) {
        int j, hit = -1;
        for (j = 0; j < N_LOG; j++)
            if (cats[k] && strcmp(cats[k], LOG_NAMES[j]) == 0) hit = j;
        if (hit < 0)
            return wrdyn_fail(h, "fmi2SetDebugLogging: unknown category %.200s (known: "
                              "logStatusError, logStatusWarning, logStatusDiscard)",
                              cats[k] ? cats[k] : "(NULL)");
        mask |= 1u << hit;
    }
    if (!n) h->log_mask = on ? LOG_ALL : LOG_ERROR;
    else if (on) h->log_mask = mask;
    else h->log_mask &= ~mask;
    return fmi2OK;
}

/* the end of an instance's head (the wrapper frees the rest) */
static void wrdyn_head_free(Head *h) {
    h->magic = 0;
    free(h->name);
    h->name = NULL;
}
#endif
