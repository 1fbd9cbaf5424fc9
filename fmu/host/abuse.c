/* A C host that abuses the wrdyn binaries (issue 27), built with -fsanitize=address,undefined
 * by tests/test_fmu_conformance.py so that any memory or UB fault aborts it:
 *
 *   abuse check CS_SO CS_RES CS_GUID ME_SO ME_RES ME_GUID WORK
 *   abuse soak N K CS_SO CS_RES CS_GUID     (N cycles of Instantiate, K x GetFMUstate,
 *                                            FreeInstance; prints "R N rss_kB after the
 *                                            first, after N/10 and after N cycles")
 *
 * CS_SO: the contact FMU's binary (Co-Simulation and Model Exchange), ME_SO: the dynamics'
 * (Model Exchange); *_RES: their resources folders as plain absolute paths (the harness
 * writes the URIs); WORK: a folder prepared by the test with "sp ace ü #?%/{cs,me}" (links to
 * the images) and the broken images bad_{magic,version,length,extra,guid,table}/.
 * Prints "ok NAME" or "FAIL NAME (line)" per check and "SUMMARY checks N failures F".
 * Value references come in as -D macros (VR_Y, VR_YAW, VR_LOAD_LEFT, VR_MU, VR_FY, VR_FZ,
 * VR_STATUS, VR_MODEL, N_IN_, N_RPAR_, ME_NX, ME_NREAL).
 */
#include <dlfcn.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "wrdyn_uri.h"
#include "host_rss.h"

static int n_checks, n_fail, n_logs, quiet = 1;
static char last_msg[2048], last_cat[64], last_name[64];
static size_t last_name_len;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status st,
                   fmi2String cat, fmi2String msg, ...) {
    va_list ap;
    (void)env; (void)st;
    n_logs++;
    if (!name || !cat || !msg) { printf("FAIL logger got a NULL string\n"); n_fail++; return; }
    last_name_len = strlen(name);
    snprintf(last_name, sizeof last_name, "%s", name);
    snprintf(last_cat, sizeof last_cat, "%s", cat);
    va_start(ap, msg);
    vsnprintf(last_msg, sizeof last_msg, msg, ap);
    va_end(ap);
    if (!quiet) printf("  log [%s] %s\n", cat, last_msg);
}

#define CHECK(cond, name) check_((cond) ? 1 : 0, name, __LINE__)
static void check_(int ok, const char *name, int line) {
    n_checks++;
    if (ok) printf("ok %s\n", name);
    else { printf("FAIL %s (line %d; last log: %s)\n", name, line, last_msg); n_fail++; }
}

typedef struct {
    fmi2InstantiateTYPE *Instantiate; fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetDebugLoggingTYPE *SetDebugLogging; fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode; fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset; fmi2GetRealTYPE *GetReal; fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean; fmi2GetStringTYPE *GetString; fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger; fmi2SetBooleanTYPE *SetBoolean; fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate; fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate; fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate; fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2EnterEventModeTYPE *EnterEventMode; fmi2NewDiscreteStatesTYPE *NewDiscreteStates;
    fmi2EnterContinuousTimeModeTYPE *EnterContinuousTimeMode;
    fmi2CompletedIntegratorStepTYPE *CompletedIntegratorStep; fmi2SetTimeTYPE *SetTime;
    fmi2SetContinuousStatesTYPE *SetContinuousStates; fmi2GetDerivativesTYPE *GetDerivatives;
    fmi2GetEventIndicatorsTYPE *GetEventIndicators;
    fmi2GetContinuousStatesTYPE *GetContinuousStates;
    fmi2GetNominalsOfContinuousStatesTYPE *GetNominalsOfContinuousStates;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives; fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep; fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus; fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus; fmi2GetStringStatusTYPE *GetStringStatus;
} Api;

static void *sym(void *h, const char *name, int required) {
    void *p = dlsym(h, name);
    if (!p && required) { fprintf(stderr, "missing %s\n", name); exit(2); }
    return p;
}
#define L(f, req) a->f = (fmi2##f##TYPE *)sym(h, "fmi2" #f, req)
static void load(Api *a, const char *so, int cs) {
    void *h = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!h) { fprintf(stderr, "dlopen %s: %s\n", so, dlerror()); exit(2); }
    L(Instantiate, 1); L(FreeInstance, 1); L(SetDebugLogging, 1); L(SetupExperiment, 1);
    L(EnterInitializationMode, 1); L(ExitInitializationMode, 1); L(Terminate, 1); L(Reset, 1);
    L(GetReal, 1); L(GetInteger, 1); L(GetBoolean, 1); L(GetString, 1); L(SetReal, 1);
    L(SetInteger, 1); L(SetBoolean, 1); L(SetString, 1); L(GetFMUstate, 1); L(SetFMUstate, 1);
    L(FreeFMUstate, 1); L(SerializedFMUstateSize, 1); L(SerializeFMUstate, 1);
    L(DeSerializeFMUstate, 1); L(GetDirectionalDerivative, 1); L(EnterEventMode, 1);
    L(NewDiscreteStates, 1); L(EnterContinuousTimeMode, 1); L(CompletedIntegratorStep, 1);
    L(SetTime, 1); L(SetContinuousStates, 1); L(GetDerivatives, 1); L(GetEventIndicators, 1);
    L(GetContinuousStates, 1); L(GetNominalsOfContinuousStates, 1);
    L(SetRealInputDerivatives, cs); L(GetRealOutputDerivatives, cs); L(DoStep, cs);
    L(CancelStep, cs); L(GetStatus, cs); L(GetRealStatus, cs); L(GetIntegerStatus, cs);
    L(GetBooleanStatus, cs); L(GetStringStatus, cs);
}

static Api CSA, MEA;
static fmi2CallbackFunctions CB = {logger, calloc, free, NULL, NULL};
static const char *CS_GUID, *ME_GUID;
static char CS_URI[8192], ME_URI[8192];

/* a file URI of an absolute path: every byte outside RFC 3986's unreserved set and "/"
   percent-encoded (upper or lower case hex alternately: both must decode) */
static void to_uri(const char *path, char *out, size_t cap, const char *prefix) {
    static const char *HEX[2] = {"0123456789ABCDEF", "0123456789abcdef"};
    size_t n = strlen(prefix);
    int flip = 0;
    memcpy(out, prefix, n + 1);
    for (; *path && n + 4 < cap; path++) {
        unsigned char ch = (unsigned char)*path;
        if ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9')
            || strchr("-._~/", ch)) out[n++] = (char)ch;
        else {
            out[n++] = '%';
            out[n++] = HEX[flip][ch >> 4];
            out[n++] = HEX[flip][ch & 15];
            flip ^= 1;
        }
    }
    out[n] = 0;
}

static fmi2Component cs_new(const char *name, fmi2Type type, const char *uri) {
    return CSA.Instantiate(name, type, CS_GUID, uri, &CB, fmi2False, fmi2False);
}
/* instantiated -> initialized (step complete for CS, event mode for ME) */
static int cs_init(fmi2Component c) {
    return CSA.Reset(c) == fmi2OK && CSA.SetupExperiment(c, 0, 0, 0.0, 0, 0) == fmi2OK
           && CSA.EnterInitializationMode(c) == fmi2OK && CSA.ExitInitializationMode(c) == fmi2OK;
}

static void uri_unit(void) {
    struct { const char *uri; int win, ok; const char *path; } T[] = {
        {"file:///a/b%20c", 0, 1, "/a/b c"}, {"file:/a/b", 0, 1, "/a/b"},
        {"file://localhost/a", 0, 1, "/a"}, {"FILE://LocalHost/a", 0, 1, "/a"},
        {"File:///a%c3%BC", 0, 1, "/a\xc3\xbc"}, {"file:///a b", 0, 1, "/a b"},
        {"/plain/p%20q", 0, 1, "/plain/p%20q"}, {"file:///C:/dir", 1, 1, "C:/dir"},
        {"file:/C:/dir", 1, 1, "C:/dir"}, {"file://localhost/c:/dir", 1, 1, "c:/dir"},
        {"file:///C:/dir", 0, 1, "/C:/dir"}, {"file://server/share/x", 1, 1, "//server/share/x"},
        {"C:\\dir", 1, 1, "C:\\dir"}, {"file:///%23%3F", 0, 1, "/#?"},
        {"", 0, 0, 0}, {"file://", 0, 0, 0}, {"file://dir", 0, 0, 0}, {"file://dir/x", 0, 0, 0},
        {"file:dir/x", 0, 0, 0}, {"file:", 0, 0, 0}, {"http://x/y", 0, 0, 0}, {"dir/x", 0, 0, 0},
        {"file:///a%2", 0, 0, 0}, {"file:///a%zz", 0, 0, 0}, {"file:///a%00b", 0, 0, 0},
        {"file:///a?q", 0, 0, 0}, {"file:///a#f", 0, 0, 0}, {"C:\\dir", 0, 0, 0},
        {"file://server", 1, 0, 0}};
    size_t k, n = sizeof T / sizeof T[0];
    char out[256], name[300];
    char *longuri;
    const char *why = NULL;
    for (k = 0; k < n; k++) {
        int r = wrdyn_uri_path(T[k].uri, out, sizeof out, T[k].win, &why);
        snprintf(name, sizeof name, "uri %s (windows %d) %s", T[k].uri, T[k].win,
                 T[k].ok ? "accepted" : "refused");
        CHECK(T[k].ok ? r == 0 && strcmp(out, T[k].path) == 0 : r != 0 && why && *why, name);
    }
    CHECK(wrdyn_uri_path(NULL, out, sizeof out, 0, &why) != 0, "uri NULL refused");
    longuri = (char *)malloc(100001);               /* 100 KB: refused, never cut */
    memcpy(longuri, "file:///", 8);
    memset(longuri + 8, 'a', 100000 - 8);
    longuri[100000] = 0;
    CHECK(wrdyn_uri_path(longuri, out, sizeof out, 0, &why) != 0 && strstr(why, "long"),
          "uri of 100 kB refused as too long");
    longuri[8 + sizeof out - 1 - 16 - 1 - 1] = 0;       /* exactly fits with /wrdyn_image.bin */
    CHECK(wrdyn_uri_path(longuri, out, sizeof out, 0, &why) == 0
          && strlen(out) + 16 < sizeof out, "uri that just fits accepted");
    free(longuri);
}

static void uri_instantiate(const char *work) {
    char path[4096], uri[16384], name[256];
    const char *bad[] = {"bad_magic", "bad_version", "bad_length", "bad_extra", "bad_guid",
                         "bad_table"};
    const char *forms[] = {"file://", "file:", "file://localhost", "FILE://LOCALHOST"};
    fmi2Component c;
    size_t k;
    char *big;
    snprintf(path, sizeof path, "%s/sp ace \xc3\xbc #?%%/cs", work);
    for (k = 0; k < 4; k++) {
        to_uri(path, uri, sizeof uri, forms[k]);
        if (k == 1) strcat(uri, "/");                    /* a trailing slash too */
        c = cs_new("uri", fmi2CoSimulation, uri);
        snprintf(name, sizeof name, "instantiate from %s (escaped path with space, u-umlaut, # ? %%)", forms[k]);
        CHECK(c != NULL, name);
        if (c) CSA.FreeInstance(c);
    }
    snprintf(uri, sizeof uri, "file://%s", path);        /* unescaped: taken as is */
    CHECK(strchr(uri, '#') != NULL && (c = cs_new("uri", fmi2CoSimulation, uri)) == NULL,
          "an unescaped # is a fragment: refused");
    snprintf(path, sizeof path, "%s/sp ace \xc3\xbc #?%%/me", work);
    to_uri(path, uri, sizeof uri, "file://");
    c = MEA.Instantiate("me", fmi2ModelExchange, ME_GUID, uri, &CB, 0, 0);
    CHECK(c != NULL, "ME dynamics instantiated from an escaped path");
    if (c) MEA.FreeInstance(c);
    {
        const char *refused[] = {"", "file://", "file://resources", "file:resources",
                                 "resources", "http://localhost/x", "file:///nonexistent%20dir",
                                 "file:///a%G0"};
        for (k = 0; k < sizeof refused / sizeof refused[0]; k++) {
            int before = n_logs;
            c = cs_new("uri", fmi2CoSimulation, refused[k]);
            snprintf(name, sizeof name, "resource location '%s' refused with a message", refused[k]);
            CHECK(c == NULL && n_logs > before, name);
            if (c) CSA.FreeInstance(c);
        }
        c = cs_new("uri", fmi2CoSimulation, NULL);
        CHECK(c == NULL, "NULL resource location refused");
        c = MEA.Instantiate("me", fmi2ModelExchange, ME_GUID, "", &CB, 0, 0);
        CHECK(c == NULL, "ME: empty resource location refused (no read before the buffer)");
    }
    big = (char *)malloc(100001);
    memcpy(big, "file:///", 8);
    memset(big + 8, 'x', 100000 - 8);
    big[100000] = 0;
    c = cs_new("uri", fmi2CoSimulation, big);
    CHECK(c == NULL && strstr(last_msg, "too long"), "100 kB resource location refused as too long");
    free(big);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        snprintf(path, sizeof path, "%s/%s", work, bad[k]);
        to_uri(path, uri, sizeof uri, "file://");
        c = cs_new("img", fmi2CoSimulation, uri);
        snprintf(name, sizeof name, "image %s refused: %.80s", bad[k], c ? "" : last_msg);
        CHECK(c == NULL && strstr(last_msg, "image"), name);
        if (c) CSA.FreeInstance(c);
    }
}

static void names_and_strings(void) {
    fmi2Component c;
    char *big = (char *)malloc(100001);
    fmi2String cats[2];
    memset(big, 'n', 100000);
    big[100000] = 0;
    CHECK(cs_new(NULL, fmi2CoSimulation, CS_URI) == NULL && strcmp(last_name, "(no instance name)") == 0,
          "NULL instance name refused, the logger gets a name");
    CHECK(cs_new("", fmi2CoSimulation, CS_URI) == NULL, "empty instance name refused");
    CHECK(cs_new(" \t ", fmi2CoSimulation, CS_URI) == NULL, "blank instance name refused");
    CHECK(CSA.Instantiate("g", fmi2CoSimulation, big, CS_URI, &CB, 0, 0) == NULL,
          "100 kB GUID refused");
    CHECK(CSA.Instantiate("g", fmi2CoSimulation, NULL, CS_URI, &CB, 0, 0) == NULL, "NULL GUID refused");
    CHECK(CSA.Instantiate("g", (fmi2Type)7, CS_GUID, CS_URI, &CB, 0, 0) == NULL, "unknown fmuType refused");
    CHECK(CSA.Instantiate("g", fmi2CoSimulation, CS_GUID, CS_URI, NULL, 0, 0) == NULL, "NULL callbacks refused");
    CHECK(MEA.Instantiate("g", fmi2CoSimulation, ME_GUID, ME_URI, &CB, 0, 0) == NULL,
          "dynamics FMU refuses Co-Simulation");
    c = cs_new(big, fmi2CoSimulation, CS_URI);
    CHECK(c != NULL, "100 kB instance name accepted");
    if (!c) { free(big); return; }
    CSA.DoStep(c, 0.0, 1e-3, 0);                     /* not allowed: logs under the name */
    CHECK(last_name_len == 100000, "the logger gets the whole 100 kB name");
    CSA.Reset(c);
    cats[0] = big;
    CHECK(CSA.SetDebugLogging(c, fmi2True, 1, cats) == fmi2Error, "100 kB log category refused");
    CSA.Reset(c);
    cats[0] = "logStatusError";
    cats[1] = NULL;
    CHECK(CSA.SetDebugLogging(c, fmi2True, 2, cats) == fmi2Error, "NULL log category refused");
    CSA.Reset(c);
    CHECK(CSA.SetDebugLogging(c, fmi2True, 3, NULL) == fmi2Error, "NULL category list refused");
    CSA.FreeInstance(c);
    free(big);
}

static void logging(void) {
    fmi2Component c = cs_new("log", fmi2CoSimulation, CS_URI);
    fmi2ValueReference vy = VR_Y, vfy = VR_FY;
    fmi2Real y = 0.07, f;
    fmi2String cats[1];
    int before;
    fmi2ValueReference vmodel = VR_MODEL;
    fmi2Integer hertz = 1;                           /* Hertz + FASTSIM: a quick derailment */
    if (!c) { CHECK(0, "logging instance"); return; }
    CSA.SetInteger(c, &vmodel, 1, &hertz);
    CSA.SetupExperiment(c, 0, 0, 0.0, 0, 0);
    CSA.EnterInitializationMode(c);
    CSA.ExitInitializationMode(c);
    CSA.SetReal(c, &vy, 1, &y);                      /* derailed: kernel status 5, fmi2OK */
    before = n_logs;
    CHECK(CSA.GetReal(c, &vfy, 1, &f) == fmi2OK && n_logs == before,
          "loggingOn false: no kernel-status warning");
    CSA.SetDebugLogging(c, fmi2True, 0, NULL);
    y = 0.0701;
    CSA.SetReal(c, &vy, 1, &y);
    CHECK(CSA.GetReal(c, &vfy, 1, &f) == fmi2OK && n_logs == before + 1
          && strcmp(last_cat, "logStatusWarning") == 0, "debug logging on: the warning, under logStatusWarning");
    cats[0] = "logStatusError";
    CSA.SetDebugLogging(c, fmi2True, 1, cats);
    y = 0.0702;
    CSA.SetReal(c, &vy, 1, &y);
    before = n_logs;
    CHECK(CSA.GetReal(c, &vfy, 1, &f) == fmi2OK && n_logs == before,
          "categories honoured: logStatusError only, no warning");
    CSA.DoStep(c, 5.0, 1e-3, 0);                        /* jumps ahead: error, logged */
    CHECK(n_logs == before + 1 && strcmp(last_cat, "logStatusError") == 0,
          "an error is logged under logStatusError");
    cs_init(c);
    CSA.SetDebugLogging(c, fmi2False, 1, cats);
    before = n_logs;
    CHECK(CSA.DoStep(c, 5.0, 1e-3, 0) == fmi2Error && n_logs == before,
          "logStatusError switched off: the error is not logged");
    cs_init(c);
    cats[0] = "logBogus";
    CHECK(CSA.SetDebugLogging(c, fmi2True, 1, cats) == fmi2Error, "unknown category refused");
    CSA.FreeInstance(c);
}

/* every pointer argument NULL, one at a time, on live instances: fmi2Error */
static void null_pointers(void) {
    fmi2Component c = cs_new("null", fmi2CoSimulation, CS_URI), m;
    fmi2ValueReference vr = VR_Y, vo = VR_FY;
    fmi2Real r = 0.0;
    fmi2Integer i = 0;
    fmi2Boolean b = 0;
    fmi2Status st;
    fmi2String str;
    fmi2FMUstate s = NULL;
    fmi2Byte buf[4096];
    size_t size = 0;
    fmi2EventInfo ev;
    unsigned char forged[4096];
    if (!c) { CHECK(0, "null instance"); return; }
#define NULLCASE(call, name) do { cs_init(c); CHECK((call) == fmi2Error, name); } while (0)
    NULLCASE(CSA.GetStatus(c, fmi2DoStepStatus, NULL), "GetStatus NULL value");
    NULLCASE(CSA.GetRealStatus(c, fmi2LastSuccessfulTime, NULL), "GetRealStatus NULL value");
    NULLCASE(CSA.GetIntegerStatus(c, fmi2DoStepStatus, NULL), "GetIntegerStatus NULL value");
    NULLCASE(CSA.GetBooleanStatus(c, fmi2Terminated, NULL), "GetBooleanStatus NULL value");
    NULLCASE(CSA.GetStringStatus(c, fmi2PendingStatus, NULL), "GetStringStatus NULL value");
    NULLCASE(CSA.GetFMUstate(c, NULL), "GetFMUstate NULL");
    cs_init(c);
    s = NULL;
    CSA.GetFMUstate(c, &s);
    NULLCASE(CSA.SerializedFMUstateSize(c, s, NULL), "SerializedFMUstateSize NULL size");
    NULLCASE(CSA.SerializedFMUstateSize(c, NULL, &size), "SerializedFMUstateSize NULL state");
    NULLCASE(CSA.SerializeFMUstate(c, s, NULL, 4096), "SerializeFMUstate NULL buffer");
    NULLCASE(CSA.SerializeFMUstate(c, NULL, buf, 4096), "SerializeFMUstate NULL state");
    NULLCASE(CSA.DeSerializeFMUstate(c, NULL, 100, &s), "DeSerializeFMUstate NULL buffer");
    NULLCASE(CSA.DeSerializeFMUstate(c, buf, 100, NULL), "DeSerializeFMUstate NULL state");
    NULLCASE(CSA.SetFMUstate(c, NULL), "SetFMUstate NULL");
    NULLCASE(CSA.GetReal(c, NULL, 1, &r), "GetReal NULL refs");
    NULLCASE(CSA.GetReal(c, &vo, 1, NULL), "GetReal NULL values");
    NULLCASE(CSA.SetReal(c, NULL, 1, &r), "SetReal NULL refs");
    NULLCASE(CSA.SetReal(c, &vr, 1, NULL), "SetReal NULL values");
    NULLCASE(CSA.GetInteger(c, NULL, 1, &i), "GetInteger NULL refs");
    NULLCASE(CSA.SetInteger(c, &vr, 1, NULL), "SetInteger NULL values");
    NULLCASE(CSA.GetBoolean(c, &vr, 1, &b), "GetBoolean of a missing variable");
    NULLCASE(CSA.GetString(c, &vr, 1, &str), "GetString of a missing variable");
    NULLCASE(CSA.GetDirectionalDerivative(c, &vo, 1, &vr, 1, NULL, &r), "directional NULL seeds");
    NULLCASE(CSA.GetDirectionalDerivative(c, &vo, 1, &vr, 1, &r, NULL), "directional NULL results");
    NULLCASE(CSA.GetDirectionalDerivative(c, NULL, 1, &vr, 1, &r, &r), "directional NULL unknowns");
    CSA.FreeInstance(c);
    /* the contact FMU as Model Exchange: the event calls' pointers */
    m = cs_new("nullme", fmi2ModelExchange, CS_URI);
    cs_init(m);
    CHECK(CSA.NewDiscreteStates(m, NULL) == fmi2Error, "ME NewDiscreteStates NULL");
    cs_init(m);
    CHECK(CSA.NewDiscreteStates(m, &ev) == fmi2OK && CSA.EnterContinuousTimeMode(m) == fmi2OK,
          "ME event mode -> continuous-time mode");
    CHECK(CSA.CompletedIntegratorStep(m, fmi2True, NULL, &b) == fmi2Error, "ME CompletedIntegratorStep NULL");
    cs_init(m);
    CSA.EnterContinuousTimeMode(m);
    CHECK(CSA.CompletedIntegratorStep(m, fmi2True, &b, NULL) == fmi2Error, "ME CompletedIntegratorStep NULL 2");
    CSA.FreeInstance(m);
    /* no instance, or a forged one: every call answers fmi2Error, nothing is written */
    memset(forged, 0x5a, sizeof forged);
    CHECK(CSA.GetStatus(NULL, fmi2DoStepStatus, &st) == fmi2Error, "GetStatus(NULL instance)");
    CHECK(CSA.DoStep(NULL, 0, 1e-3, 0) == fmi2Error && CSA.DoStep(forged, 0, 1e-3, 0) == fmi2Error,
          "DoStep NULL / forged instance");
    CHECK(CSA.GetReal(forged, &vo, 1, &r) == fmi2Error && CSA.SetupExperiment(NULL, 0, 0, 0, 0, 0) == fmi2Error
          && CSA.GetFMUstate(forged, &s) == fmi2Error && CSA.NewDiscreteStates(NULL, &ev) == fmi2Error
          && CSA.CompletedIntegratorStep(NULL, 0, &b, &b) == fmi2Error
          && CSA.SetDebugLogging(forged, 1, 0, NULL) == fmi2Error && CSA.Reset(NULL) == fmi2Error
          && MEA.GetDerivatives(NULL, &r, 1) == fmi2Error && MEA.GetReal(forged, &vo, 1, &r) == fmi2Error,
          "NULL / forged instance everywhere");
    CSA.FreeInstance(NULL);
    CSA.FreeInstance(forged);
    MEA.FreeInstance(forged);
    CHECK(1, "FreeInstance(NULL / forged) ignored");
}

static void state_machine(void) {
    fmi2Component c = cs_new("fsm", fmi2CoSimulation, CS_URI), m;
    fmi2ValueReference vy = VR_Y, vfy = VR_FY, vst = VR_STATUS, vmu = VR_MU;
    fmi2Real y = NAN, f = 0, t, d, one = 1.0;
    fmi2Integer st;
    fmi2Status s;
    fmi2Boolean b;
    fmi2String str;
    fmi2EventInfo ev;
    int k;
    if (!c) { CHECK(0, "fsm instance"); return; }
    CSA.SetReal(c, &vy, 1, &y);
    CHECK(CSA.GetReal(c, &vy, 1, &f) == fmi2OK && isnan(f), "instantiated: GetReal of an input, no kernel run");
    CHECK(CSA.GetReal(c, &vfy, 1, &f) == fmi2Error, "instantiated: GetReal of an output refused");
    CHECK(CSA.SetupExperiment(c, 0, 0, 0, 0, 0) == fmi2Error, "error state: SetupExperiment refused");
    CHECK(CSA.GetReal(c, &vy, 1, &f) == fmi2OK, "error state: GetReal allowed");
    CHECK(CSA.Reset(c) == fmi2OK && CSA.GetInteger(c, &vst, 1, &st) == fmi2Error,
          "instantiated: GetInteger of an output refused");
    CSA.Reset(c);
    CSA.SetupExperiment(c, 0, 0, 0.0, 0, 0);
    CSA.EnterInitializationMode(c);
    CHECK(CSA.Terminate(c) == fmi2Error, "Terminate in initialization mode refused");
    CHECK(cs_init(c), "Reset leaves the error state");
    CHECK(CSA.DoStep(c, 0.0, 0.0, 0) == fmi2Error, "DoStep h = 0 refused");
    cs_init(c);
    CHECK(CSA.DoStep(c, 0.0, -1e-3, 0) == fmi2Error, "DoStep h < 0 refused");
    cs_init(c);
    CHECK(CSA.DoStep(c, 0.0, 1e-3, 0) == fmi2OK && CSA.DoStep(c, 2e-3, 1e-3, 0) == fmi2Error,
          "DoStep jumping ahead of t + h refused");
    CHECK(CSA.DoStep(c, 1e-3, 1e-3, 0) == fmi2Error, "error state: a good DoStep refused too");
    cs_init(c);
    CHECK(CSA.DoStep(c, 0.0, 1e-3, 0) == fmi2OK && CSA.DoStep(c, 0.0, 1e-3, 0) == fmi2Error,
          "DoStep repeating a time refused");
    cs_init(c);
    for (k = 0, t = 0.0, s = fmi2OK; k < 1000 && s == fmi2OK; k++, t += 1e-3)   /* t summed */
        s = CSA.DoStep(c, t, 1e-3, 0);
    for (k = 1000; k < 2000 && s == fmi2OK; k++) s = CSA.DoStep(c, k * 1e-3, 1e-3, 0);  /* k h */
    CHECK(s == fmi2OK, "2000 steps, times summed then k * h: accepted");
    CHECK(CSA.GetStatus(c, fmi2DoStepStatus, &s) == fmi2Discard, "GetStatus(DoStepStatus): discard");
    CHECK(CSA.GetStringStatus(c, fmi2PendingStatus, &str) == fmi2Discard, "pending status: discard");
    CHECK(CSA.GetIntegerStatus(c, fmi2DoStepStatus, &st) == fmi2Discard, "GetIntegerStatus: discard");
    CHECK(CSA.GetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK && fabs(t - 2.0) < 1e-9,
          "GetRealStatus(LastSuccessfulTime): the time");
    CHECK(CSA.GetBooleanStatus(c, fmi2Terminated, &b) == fmi2OK && !b, "GetBooleanStatus(Terminated): false");
    CHECK(CSA.GetStatus(c, (fmi2StatusKind)99, &s) == fmi2Error, "unknown status kind: error");
    CSA.Reset(c);
    CSA.SetupExperiment(c, 0, 0, 0.0, 0, 0);
    CSA.EnterInitializationMode(c);
    CHECK(CSA.GetStatus(c, fmi2DoStepStatus, &s) == fmi2Error, "GetStatus in initialization mode refused");
    cs_init(c);
    CHECK(CSA.Terminate(c) == fmi2OK, "Terminate from step complete");
    CHECK(CSA.GetDirectionalDerivative(c, &vfy, 1, &vy, 1, &one, &d) == fmi2OK && d != 0.0,
          "directional derivative in terminated");
    CHECK(CSA.DoStep(c, 0, 1e-3, 0) == fmi2Error, "DoStep after Terminate refused");
    cs_init(c);
    CHECK(CSA.CancelStep(c) == fmi2Error, "CancelStep (nothing pending) refused");
    /* the Model Exchange calls on a Co-Simulation instance: each fmi2Error */
#define CSME(call, name) do { cs_init(c); CHECK((call) == fmi2Error, "CS instance: " name " refused"); } while (0)
    CSME(CSA.EnterEventMode(c), "EnterEventMode");
    CSME(CSA.NewDiscreteStates(c, &ev), "NewDiscreteStates");
    CSME(CSA.EnterContinuousTimeMode(c), "EnterContinuousTimeMode");
    CSME(CSA.CompletedIntegratorStep(c, 0, &b, &b), "CompletedIntegratorStep");
    CSME(CSA.SetTime(c, 0.0), "SetTime");
    CSME(CSA.SetContinuousStates(c, &f, 0), "SetContinuousStates");
    CSME(CSA.GetDerivatives(c, &f, 0), "GetDerivatives");
    CSME(CSA.GetEventIndicators(c, &f, 0), "GetEventIndicators");
    CSME(CSA.GetContinuousStates(c, &f, 0), "GetContinuousStates");
    CSME(CSA.GetNominalsOfContinuousStates(c, &f, 0), "GetNominalsOfContinuousStates");
    CSME(CSA.SetRealInputDerivatives(c, &vy, 1, &st, &f), "SetRealInputDerivatives");
    CSA.FreeInstance(c);
    /* the contact FMU as Model Exchange */
    m = cs_new("me", fmi2ModelExchange, CS_URI);
    CHECK(CSA.SetTime(m, 0.0) == fmi2Error, "ME: SetTime in instantiated refused");
    CSA.Reset(m);
    CHECK(CSA.GetDerivatives(m, &f, 0) == fmi2Error, "ME: GetDerivatives in instantiated refused");
    cs_init(m);
    CHECK(CSA.DoStep(m, 0, 1e-3, 0) == fmi2Error, "ME instance: DoStep refused");
    cs_init(m);
    CHECK(CSA.GetStatus(m, fmi2DoStepStatus, &s) == fmi2Error, "ME instance: GetStatus refused");
    cs_init(m);
    CHECK(CSA.SetContinuousStates(m, &f, 0) == fmi2Error, "ME: SetContinuousStates in event mode refused");
    cs_init(m);
    CHECK(CSA.NewDiscreteStates(m, &ev) == fmi2OK && !ev.newDiscreteStatesNeeded
          && CSA.EnterContinuousTimeMode(m) == fmi2OK && CSA.SetTime(m, 0.1) == fmi2OK
          && CSA.SetContinuousStates(m, &f, 0) == fmi2OK && CSA.GetDerivatives(m, &f, 0) == fmi2OK
          && CSA.CompletedIntegratorStep(m, 1, &b, &b) == fmi2OK && CSA.GetReal(m, &vfy, 1, &f) == fmi2OK,
          "ME: the normal sequence");
    y = 0.5;
    CHECK(CSA.SetReal(m, &vmu, 1, &y) == fmi2Error, "ME: a parameter in continuous-time mode refused");
    cs_init(m);
    CSA.NewDiscreteStates(m, &ev);
    CSA.EnterContinuousTimeMode(m);
    CHECK(CSA.SetContinuousStates(m, &f, 1) == fmi2Error, "ME: SetContinuousStates n = 1 (no states) refused");
    cs_init(m);
    CHECK(CSA.Terminate(m) == fmi2OK && CSA.GetDirectionalDerivative(m, &vfy, 1, &vy, 1, &one, &d) == fmi2OK,
          "ME: directional derivative in terminated");
    CSA.FreeInstance(m);
}

static void dynamics_me(void) {
    fmi2Component m = MEA.Instantiate("dyn", fmi2ModelExchange, ME_GUID, ME_URI, &CB, 0, 0);
    fmi2Real x[ME_NX], dx[ME_NX], v = 0, y0 = 3e-3;
    fmi2ValueReference vspeed = 0, vy = 1, vder = ME_NX + 1, vbad = ME_NREAL + 5;
    fmi2EventInfo ev;
    fmi2Boolean b;
    fmi2FMUstate s = NULL;
    int k, fin = 1;
#define ME_RESET() (MEA.Reset(m) == fmi2OK && MEA.SetupExperiment(m, 0, 0, 0, 0, 0) == fmi2OK \
                    && MEA.EnterInitializationMode(m) == fmi2OK && MEA.ExitInitializationMode(m) == fmi2OK)
    if (!m) { CHECK(0, "dynamics instance"); return; }
    CHECK(MEA.GetDerivatives(m, dx, ME_NX) == fmi2Error, "dynamics: GetDerivatives in instantiated refused");
    MEA.Reset(m);
    CHECK(MEA.GetReal(m, &vspeed, 1, &v) == fmi2OK && v > 0, "dynamics: GetReal(speed) in instantiated");
    CHECK(MEA.GetReal(m, &vder, 1, &v) == fmi2Error, "dynamics: GetReal(derivative) in instantiated refused");
    MEA.Reset(m);
    CHECK(MEA.SetTime(m, 0.0) == fmi2Error, "dynamics: SetTime before initialization refused");
    MEA.Reset(m);
    MEA.SetReal(m, &vy, 1, &y0);
    MEA.SetupExperiment(m, 0, 0, 0, 0, 0);
    MEA.EnterInitializationMode(m);
    CHECK(MEA.Terminate(m) == fmi2Error, "dynamics: Terminate in initialization mode refused");
    CHECK(ME_RESET(), "dynamics: reset and initialised");
    CHECK(MEA.GetContinuousStates(m, x, ME_NX) == fmi2OK
          && MEA.SetContinuousStates(m, x, ME_NX) == fmi2Error, "dynamics: SetContinuousStates in event mode refused");
    ME_RESET();
    CHECK(MEA.NewDiscreteStates(m, NULL) == fmi2Error, "dynamics: NewDiscreteStates NULL");
    ME_RESET();
    CHECK(MEA.GetDerivatives(m, NULL, ME_NX) == fmi2Error, "dynamics: GetDerivatives NULL");
    ME_RESET();
    CHECK(MEA.GetDerivatives(m, dx, ME_NX - 1) == fmi2Error, "dynamics: GetDerivatives wrong n");
    ME_RESET();
    CHECK(MEA.GetReal(m, &vbad, 1, &v) == fmi2Error, "dynamics: unknown value reference");
    ME_RESET();
    CHECK(MEA.GetFMUstate(m, &s) == fmi2Error, "dynamics: no FMU states");
    ME_RESET();
    MEA.GetContinuousStates(m, x, ME_NX);
    CHECK(MEA.NewDiscreteStates(m, &ev) == fmi2OK && MEA.EnterContinuousTimeMode(m) == fmi2OK,
          "dynamics: continuous-time mode");
    for (k = 0; k < 50 && fin; k++) {                /* explicit Euler, 1 ms */
        int j;
        fin = MEA.SetTime(m, k * 1e-3) == fmi2OK && MEA.SetContinuousStates(m, x, ME_NX) == fmi2OK
              && MEA.GetDerivatives(m, dx, ME_NX) == fmi2OK
              && MEA.CompletedIntegratorStep(m, 1, &b, &b) == fmi2OK;
        for (j = 0; j < ME_NX; j++) { fin = fin && isfinite(dx[j]); x[j] += 1e-3 * dx[j]; }
    }
    CHECK(fin, "dynamics: 50 Euler steps, finite derivatives");
    CHECK(MEA.CompletedIntegratorStep(m, 1, NULL, &b) == fmi2Error, "dynamics: CompletedIntegratorStep NULL");
    CHECK(MEA.Terminate(m) == fmi2Error && ME_RESET(), "dynamics: error state, then Reset");
    MEA.FreeInstance(m);
}

static void states(void) {
    fmi2Component a = cs_new("sa", fmi2CoSimulation, CS_URI), b = cs_new("sb", fmi2CoSimulation, CS_URI);
    fmi2ValueReference vy = VR_Y, vfy = VR_FY, vmodel = VR_MODEL, vst = VR_STATUS;
    fmi2Real y = 3e-3, f0, f1, big = 1e300;
    fmi2Integer model;
    fmi2FMUstate s = NULL, s2 = NULL, s3 = NULL, copy, junk = (fmi2FMUstate)&y;
    size_t size = 0, k;
    fmi2Byte *buf, *bad;
    if (!a || !b) { CHECK(0, "state instances"); return; }
    cs_init(a);
    cs_init(b);
    CSA.SetReal(a, &vy, 1, &y);
    CSA.DoStep(a, 0.0, 1e-3, 0);
    CSA.GetReal(a, &vfy, 1, &f0);
    CHECK(CSA.GetFMUstate(a, &s) == fmi2OK && CSA.SerializedFMUstateSize(a, s, &size) == fmi2OK
          && size > 24, "state taken, size known");
    buf = (fmi2Byte *)malloc(size);
    bad = (fmi2Byte *)malloc(size);
    CHECK(CSA.SerializeFMUstate(a, s, buf, size - 1) == fmi2Error, "serialize into a short buffer refused");
    cs_init(a);
    CSA.SetReal(a, &vy, 1, &y);
    CSA.DoStep(a, 0.0, 1e-3, 0);
    CHECK(CSA.SerializeFMUstate(a, s, buf, size) == fmi2OK, "state serialized");
    y = -3e-3;
    CSA.SetReal(a, &vy, 1, &y);
    CSA.DoStep(a, 1e-3, 1e-3, 0);
    CSA.GetReal(a, &vfy, 1, &f1);
    CHECK(CSA.DeSerializeFMUstate(a, buf, size, &s2) == fmi2OK && CSA.SetFMUstate(a, s2) == fmi2OK
          && CSA.GetReal(a, &vfy, 1, &f1) == fmi2OK && f1 == f0, "deserialized state restores the outputs");
    CHECK(CSA.DoStep(a, 1e-3, 1e-3, 0) == fmi2OK, "and the time: the next step follows it");
    CHECK(CSA.SetFMUstate(b, s) == fmi2Error, "a state of another instance refused");
    cs_init(b);
    CHECK(CSA.DeSerializeFMUstate(a, buf, size - 1, &s3) == fmi2Error, "deserialize: wrong length refused");
    CSA.SetFMUstate(a, s);
    for (k = 0; k < size; k += 8) memcpy(bad + k, &big, size - k < 8 ? size - k : 8);
    CHECK(CSA.DeSerializeFMUstate(a, bad, size, &s3) == fmi2Error, "deserialize: bytes of 1e300 refused");
    CSA.SetFMUstate(a, s);
    memcpy(bad, buf, size);
    memcpy(bad + 24, &big, 8);                      /* keep the header, break the payload */
    for (k = 24; k + 8 <= size; k += 8) memcpy(bad + k, &big, 8);
    CHECK(CSA.DeSerializeFMUstate(a, bad, size, &s3) == fmi2Error,
          "deserialize: a valid header over 1e300 values refused (float-to-int)");
    CSA.SetFMUstate(a, s);
    {                                                /* the Integer parameter "model" */
        const double ints[] = {1e300, -1e300, 2.5, NAN, 3.0};
        const size_t at = 24 + 8 * (N_IN_ + N_RPAR_);
        int j, ok = 1;
        for (j = 0; j < 5; j++) {
            memcpy(bad, buf, size);
            memcpy(bad + at, &ints[j], 8);
            s3 = NULL;
            if ((CSA.DeSerializeFMUstate(a, bad, size, &s3) == fmi2OK) != (j == 4)) ok = 0;
            CSA.SetFMUstate(a, s);
        }
        CHECK(ok, "deserialize: an Integer of 1e300, -1e300, 2.5 or NaN refused, 3 accepted");
    }
    for (k = 0; k < 24; k++) {                       /* every header byte matters */
        memcpy(bad, buf, size);
        bad[k] ^= 0x40;
        if (CSA.DeSerializeFMUstate(a, bad, size, &s3) != fmi2Error) break;
        CSA.SetFMUstate(a, s);
    }
    CHECK(k == 24, "deserialize: each flipped header byte refused");
    CSA.SetFMUstate(a, s);
    CHECK(CSA.GetFMUstate(a, &junk) == fmi2Error, "GetFMUstate over a foreign *state refused");
    CSA.SetFMUstate(a, s);
    copy = s2;
    CHECK(CSA.FreeFMUstate(a, &s2) == fmi2OK && s2 == NULL, "FreeFMUstate clears the pointer");
    CHECK(CSA.FreeFMUstate(a, &copy) == fmi2Error, "a state freed twice refused (no double free)");
    CSA.SetFMUstate(a, s);
    CHECK(CSA.FreeFMUstate(a, &s2) == fmi2OK, "FreeFMUstate(NULL state) ignored");
    /* a state taken in the error state restores the error state */
    CSA.DoStep(a, 9.0, 1e-3, 0);
    s3 = NULL;
    CHECK(CSA.GetFMUstate(a, &s3) == fmi2OK && CSA.SetFMUstate(a, s) == fmi2OK
          && CSA.DoStep(a, 1e-3, 1e-3, 0) == fmi2OK, "SetFMUstate leaves the error state (section 2.1.3)");
    CHECK(CSA.SetFMUstate(a, s3) == fmi2OK && CSA.DoStep(a, 2e-3, 1e-3, 0) == fmi2Error,
          "a state taken in error restores error");
    CSA.SetFMUstate(a, s);
    model = 2;
    CSA.SetInteger(a, &vmodel, 1, &model);
    CSA.GetFMUstate(a, &s);                           /* reuses s */
    CSA.SerializeFMUstate(a, s, buf, size);
    CHECK(CSA.GetInteger(a, &vmodel, 1, &model) == fmi2OK && model == 2, "Integer parameter kept");
    for (k = 0; k < 200; k++) { fmi2FMUstate t = NULL; CSA.GetFMUstate(a, &t); }   /* never freed */
    for (k = 0; k < 100; k++) { fmi2FMUstate t = NULL; CSA.DeSerializeFMUstate(b, buf, size, &t); }
    (void)vst;
    CSA.FreeInstance(a);                              /* LeakSanitizer: all of them freed */
    CSA.FreeInstance(b);
    free(buf);
    free(bad);
}

static void seeds(void) {
    fmi2Component c = cs_new("seed", fmi2CoSimulation, CS_URI);
    fmi2ValueReference vo[2] = {VR_FY, VR_FZ}, vk[2] = {VR_Y, VR_Y}, vyaw = VR_YAW, vmu = VR_MU;
    fmi2Real y = 3e-3, one[2] = {1.0, 1.0}, two = 2.0, d1[2], d2[2], db[2], s, z[2] = {1.0, -1.0};
    const double bigs[] = {1e303, 1e306, DBL_MAX, 1e-300, 1e-310, 4.9e-324};
    char name[128];
    size_t k;
    fmi2Status st;
    if (!c) { CHECK(0, "seed instance"); return; }
    cs_init(c);
    CSA.SetReal(c, &vk[0], 1, &y);
    CHECK(CSA.GetDirectionalDerivative(c, vo, 2, vk, 1, one, d1) == fmi2OK && d1[0] != 0.0,
          "directional derivative, seed 1");
    CHECK(CSA.GetDirectionalDerivative(c, vo, 2, vk, 2, one, d2) == fmi2OK
          && CSA.GetDirectionalDerivative(c, vo, 2, vk, 1, &two, db) == fmi2OK
          && fabs(d2[0] - db[0]) <= 1e-9 * fabs(db[0]) && fabs(d2[0] - 2 * d1[0]) <= 1e-9 * fabs(d1[0]),
          "a known reference listed twice counts twice (2 J)");
    CHECK(CSA.GetDirectionalDerivative(c, vo, 2, vk, 2, z, d2) == fmi2OK && d2[0] == 0.0 && d2[1] == 0.0,
          "seeds that cancel give 0");
    for (k = 0; k < sizeof bigs / sizeof bigs[0]; k++) {
        s = bigs[k];
        st = CSA.GetDirectionalDerivative(c, vo, 2, vk, 1, &s, db);
        snprintf(name, sizeof name, "seed %g: fmi2OK and finite, or fmi2Error; never NaN", s);
        CHECK((st == fmi2OK && isfinite(db[0]) && isfinite(db[1])) || st == fmi2Error, name);
        if (st == fmi2OK && s < 1e307 && s >= 1e-300) {
            snprintf(name, sizeof name, "seed %g: linear (d = seed * J)", s);
            CHECK(db[0] == 0.0 ? d1[0] * s == 0.0 : fabs(db[0] / s - d1[0]) <= 1e-12 * fabs(d1[0]), name);
        }
        if (st != fmi2OK) cs_init(c), CSA.SetReal(c, &vk[0], 1, &y);
    }
    s = NAN;
    CHECK(CSA.GetDirectionalDerivative(c, vo, 2, vk, 1, &s, db) == fmi2Error, "NaN seed refused");
    cs_init(c);
    s = 1.0;
    CHECK(CSA.GetDirectionalDerivative(c, vo, 2, &vmu, 1, &s, db) == fmi2Error, "a parameter as known refused");
    cs_init(c);
    CHECK(CSA.GetDirectionalDerivative(c, &vyaw, 1, &vyaw, 1, &s, db) == fmi2Error, "an input as unknown refused");
    CSA.FreeInstance(c);
}

static void many_instances(void) {
    enum { N = 50 };
    fmi2Component c[N], me[5];
    fmi2ValueReference vy = VR_Y, vfy = VR_FY;
    fmi2Real ref[N], f, y;
    fmi2Real x[ME_NX], dx[ME_NX];
    fmi2EventInfo ev;
    int k, ok = 1, step;
    for (k = 0; k < N; k++) {
        char name[32];
        snprintf(name, sizeof name, "many%d", k);
        c[k] = cs_new(name, fmi2CoSimulation, CS_URI);
        if (!c[k] || !cs_init(c[k])) { CHECK(0, "50 instances"); return; }
    }
    for (k = 0; k < 5; k++) {                          /* the other binary, at the same time */
        me[k] = MEA.Instantiate("dyn", fmi2ModelExchange, ME_GUID, ME_URI, &CB, 0, 0);
        ok = ok && me[k] && MEA.SetupExperiment(me[k], 0, 0, 0, 0, 0) == fmi2OK
             && MEA.EnterInitializationMode(me[k]) == fmi2OK && MEA.ExitInitializationMode(me[k]) == fmi2OK
             && MEA.NewDiscreteStates(me[k], &ev) == fmi2OK && MEA.EnterContinuousTimeMode(me[k]) == fmi2OK;
    }
    for (k = 0; k < N; k++) {                         /* reference: each alone, in turn */
        y = -4e-3 + 8e-3 * k / (N - 1);
        ok = ok && CSA.SetReal(c[0], &vy, 1, &y) == fmi2OK && CSA.GetReal(c[0], &vfy, 1, &ref[k]) == fmi2OK;
    }
    for (step = 0; step < 3; step++)                  /* interleaved */
        for (k = N - 1; k >= 0; k--) {
            y = -4e-3 + 8e-3 * k / (N - 1);
            ok = ok && CSA.SetReal(c[k], &vy, 1, &y) == fmi2OK
                 && CSA.DoStep(c[k], step * 1e-3, 1e-3, 0) == fmi2OK
                 && CSA.GetReal(c[k], &vfy, 1, &f) == fmi2OK
                 && fabs(f - ref[k]) <= 1e-9 * fabs(ref[k]) + 1e-6;
            if (k % 10 == 0) {
                int j = k / 10, i;
                ok = ok && MEA.GetContinuousStates(me[j], x, ME_NX) == fmi2OK;
                x[0] = 1e-3 * (j + 1);
                ok = ok && MEA.SetContinuousStates(me[j], x, ME_NX) == fmi2OK
                     && MEA.GetDerivatives(me[j], dx, ME_NX) == fmi2OK;
                for (i = 0; i < ME_NX; i++) ok = ok && isfinite(dx[i]);
            }
        }
    CHECK(ok, "50 CS instances and 5 dynamics instances interleaved: each its own result");
    for (k = 0; k < N; k++) { if (k % 2) CSA.Terminate(c[k]); CSA.FreeInstance(c[k]); }
    for (k = 0; k < 5; k++) MEA.FreeInstance(me[k]);
}


static int soak(long n, int states) {
    long k, r1 = -1, r10 = -1;
    for (k = 0; k < n; k++) {
        fmi2Component c = cs_new("soak", fmi2CoSimulation, CS_URI);
        int j;
        if (!c) { fprintf(stderr, "instantiate failed at %ld\n", k); return 3; }
        for (j = 0; j < states; j++) {
            fmi2FMUstate s = NULL;
            if (CSA.GetFMUstate(c, &s) != fmi2OK) { fprintf(stderr, "GetFMUstate failed\n"); return 3; }
        }
        CSA.FreeInstance(c);
        if (k == 0) r1 = rss_kb();
        if (k == n / 10) r10 = rss_kb();
    }
    printf("R %ld %ld %ld %ld\n", n, r1, r10, rss_kb());
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 7 && strcmp(argv[1], "soak") == 0) {
        load(&CSA, argv[4], 1);
        to_uri(argv[5], CS_URI, sizeof CS_URI, "file://");
        CS_GUID = argv[6];
        return soak(atol(argv[2]), atoi(argv[3]));
    }
    if (argc != 9 || strcmp(argv[1], "check") != 0) {
        fprintf(stderr, "usage: abuse check CS_SO CS_RES CS_GUID ME_SO ME_RES ME_GUID WORK\n"
                        "       abuse soak N K CS_SO CS_RES CS_GUID\n");
        return 2;
    }
    quiet = getenv("ABUSE_VERBOSE") == NULL;
    load(&CSA, argv[2], 1);
    load(&MEA, argv[5], 0);
    to_uri(argv[3], CS_URI, sizeof CS_URI, "file://");
    to_uri(argv[6], ME_URI, sizeof ME_URI, "file://");
    CS_GUID = argv[4];
    ME_GUID = argv[7];
    uri_unit();
    uri_instantiate(argv[8]);
    names_and_strings();
    logging();
    null_pointers();
    state_machine();
    dynamics_me();
    states();
    seeds();
    many_instances();
    printf("SUMMARY checks %d failures %d\n", n_checks, n_fail);
    return n_fail ? 1 : 0;
}
