/* Shared by the C hosts (c_host.c, abuse.c): the process's resident set size. */
#ifndef WRDYN_HOST_RSS_H
#define WRDYN_HOST_RSS_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* VmRSS [kB] from /proc/self/status, -1 if unknown */
static long rss_kb(void) {
    char line[256];
    long kb = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (!f) return -1;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "VmRSS:", 6) == 0) { kb = atol(line + 6); break; }
    fclose(f);
    return kb;
}
#endif
