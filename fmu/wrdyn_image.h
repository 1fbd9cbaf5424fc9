/* Shared by the wrdyn FMI wrappers: logging, and the instance's memory block read from
 * resources/wrdyn_image.bin (the kernel's data and workspace, baked at build time). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* one formatted message through the host's logger (if it gave one) */
static void wrdyn_vlog(const fmi2CallbackFunctions *cb, const char *name, fmi2Status st,
                       const char *cat, const char *fmt, va_list ap) {
    char buf[512];
    if (!cb || !cb->logger) return;
    vsnprintf(buf, sizeof buf, fmt, ap);
    cb->logger(cb->componentEnvironment, name, st, cat, "%s", buf);
}

/* a block of n doubles filled from <resources>/wrdyn_image.bin, or NULL with the reason
   logged through cb (the caller answers fmi2Instantiate with NULL) */
static double *wrdyn_read_image(const fmi2CallbackFunctions *cb, const char *name,
                                const char *resource_uri, size_t n) {
    char path[4096];
    const char *p = resource_uri;
    FILE *f;
    size_t got;
    double *mem;
    if (!p) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "no resources");
        return NULL;
    }
    if (strncmp(p, "file://", 7) == 0) p += 7;
    if (strncmp(p, "localhost/", 10) == 0) p += 9;
    snprintf(path, sizeof path, "%s%swrdyn_image.bin", p, p[strlen(p) - 1] == '/' ? "" : "/");
    mem = (double *)malloc(sizeof(double) * n);
    f = mem ? fopen(path, "rb") : NULL;
    if (!f) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "cannot open %s", path);
        free(mem);
        return NULL;
    }
    got = fread(mem, sizeof(double), n, f);
    fclose(f);
    if (got != n) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "%s holds %zu of %zu values", path, got, n);
        free(mem);
        return NULL;
    }
    return mem;
}
