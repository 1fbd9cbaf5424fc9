/* Shared by the wrdyn FMI wrappers: the instance's memory block read from
 * <resources>/wrdyn_image.bin (the kernel's data and workspace, baked at build time by
 * wrdyn.fmu.build.write_image).
 *
 * The image (little-endian): a 40-byte header
 *     "WRDYNIMG" | uint32 version (1) | uint32 header bytes (40) | uint64 n, the block's
 *     length in doubles | uint64 segments | uint64 FNV-1a hash of the build's GUID
 * then `segments` pairs (uint64 offset, uint64 count) in doubles, ascending and disjoint,
 * then the segments' doubles one after the other. The rest of the block is zero: the block
 * is an anonymous private mapping on POSIX (zero pages that cost the host nothing until the
 * kernel writes them, returned at once by wrdyn_free_block; calloc would take them from the
 * heap after the first free and zero all 28 MB), calloc elsewhere. The header, the table and
 * the file's exact length are checked before anything is used.
 */
#ifndef WRDYN_IMAGE_H
#define WRDYN_IMAGE_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wrdyn_fsm.h"
#include "wrdyn_uri.h"
#ifndef _WIN32
#include <sys/mman.h>
#endif

#define WRDYN_IMAGE_VERSION 1
#define WRDYN_IMAGE_HEADER 40
#define WRDYN_PATH_MAX 4096
#ifdef _WIN32
#define WRDYN_WINDOWS 1
#else
#define WRDYN_WINDOWS 0
#endif

/* FNV-1a, 64 bits: binds images and serialized states to the build's GUID */
static uint64_t wrdyn_hash(const char *s) {
    uint64_t h = 14695981039346656037ULL;
    while (*s) { h ^= (unsigned char)*s++; h *= 1099511628211ULL; }
    return h;
}

static uint64_t wrdyn_u64(const unsigned char *b) {
    uint64_t v = 0;
    int k;
    for (k = 7; k >= 0; k--) v = (v << 8) | b[k];
    return v;
}

/* n zeroed doubles (NULL when out of memory), freed by wrdyn_free_block(p, n) */
static double *wrdyn_alloc_block(size_t n) {
#ifndef _WIN32
    void *p = mmap(NULL, n * sizeof(double), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                   -1, 0);
    return p == MAP_FAILED ? NULL : (double *)p;
#else
    return (double *)calloc(n, sizeof(double));
#endif
}
static void wrdyn_free_block(double *p, size_t n) {
    if (!p) return;
#ifndef _WIN32
    munmap(p, n * sizeof(double));
#else
    (void)n;
    free(p);
#endif
}

static uint32_t wrdyn_u32(const unsigned char *b) {
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

/* read the segments of an open image (positioned after its header) into mem (n doubles,
   zeroed); NULL or the reason */
static const char *wrdyn_read_segments(FILE *f, double *mem, uint64_t n, uint64_t nseg,
                                       long size) {
    unsigned char *table;
    const char *why = NULL;
    uint64_t k, next = 0, total = 0;
    if (nseg > n || nseg > (uint64_t)(size - WRDYN_IMAGE_HEADER) / 16)
        return "its segment table does not fit the file";
    table = (unsigned char *)malloc(16 * (size_t)nseg + 1);
    if (!table) return "out of memory";
    if (fread(table, 16, (size_t)nseg, f) != nseg) why = "its segment table cannot be read";
    for (k = 0; !why && k < nseg; k++) {        /* all of the table is checked first */
        uint64_t off = wrdyn_u64(table + 16 * k), cnt = wrdyn_u64(table + 16 * k + 8);
        if (cnt == 0 || off < next || off > n || cnt > n - off)
            why = "its segment table is not ascending, disjoint and within the block";
        next = off + cnt;
        total += cnt;
    }
    if (!why && (uint64_t)(size - WRDYN_IMAGE_HEADER) - 16 * nseg != 8 * total)
        why = "its length does not match its segment table";
    for (k = 0; !why && k < nseg; k++) {
        uint64_t off = wrdyn_u64(table + 16 * k), cnt = wrdyn_u64(table + 16 * k + 8);
        if (fread(mem + off, sizeof(double), (size_t)cnt, f) != cnt) why = "its data cannot be read";
    }
    free(table);
    return why;
}

/* a block of n doubles filled from <resources>/wrdyn_image.bin, or NULL with the reason
   logged (the caller answers fmi2Instantiate with NULL) */
static double *wrdyn_read_image(Head *h, const char *resource_uri, size_t n, const char *guid) {
    char path[WRDYN_PATH_MAX];
    unsigned char head[WRDYN_IMAGE_HEADER];
    const char *why = NULL;
    size_t len;
    long size;
    FILE *f;
    double *mem = NULL;
    if (wrdyn_uri_path(resource_uri, path, sizeof path, WRDYN_WINDOWS, &why) != 0) {
        wrdyn_log(h, fmi2Error, LOG_ERROR, "resource location %.300s%s: %s",
                  resource_uri ? resource_uri : "(NULL)",
                  resource_uri && strlen(resource_uri) > 300 ? "..." : "", why);
        return NULL;
    }
    len = strlen(path);
    snprintf(path + len, sizeof path - len, "%swrdyn_image.bin",
             path[len - 1] == '/' || (WRDYN_WINDOWS && path[len - 1] == '\\') ? "" : "/");
    f = fopen(path, "rb");
    if (!f) {
        wrdyn_log(h, fmi2Error, LOG_ERROR, "cannot open %s (from resource location %.300s)",
                  path, resource_uri);
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0)
        why = "its length cannot be read";
    else if (size < WRDYN_IMAGE_HEADER || fread(head, 1, sizeof head, f) != sizeof head)
        why = "it is shorter than its header";
    else if (memcmp(head, "WRDYNIMG", 8) != 0)
        why = "it is not a wrdyn image (magic number)";
    else if (wrdyn_u32(head + 8) != WRDYN_IMAGE_VERSION)
        why = "its format version is not 1 (rebuild the FMU)";
    else if (wrdyn_u32(head + 12) != WRDYN_IMAGE_HEADER)
        why = "its header length is not 40";
    else if (wrdyn_u64(head + 16) != (uint64_t)n)
        why = "its block length does not match this binary";
    else if (wrdyn_u64(head + 32) != wrdyn_hash(guid))
        why = "it belongs to another build (GUID)";
    else if (!(mem = wrdyn_alloc_block(n)))
        why = "out of memory";
    else
        why = wrdyn_read_segments(f, mem, (uint64_t)n, wrdyn_u64(head + 24), size);
    fclose(f);
    if (why) {
        wrdyn_log(h, fmi2Error, LOG_ERROR, "image %s: %s", path, why);
        wrdyn_free_block(mem, n);
        return NULL;
    }
    return mem;
}
#endif
