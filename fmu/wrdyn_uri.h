/* The FMU's resource location (fmi2Instantiate's fmuResourceLocation) to a local path.
 *
 * FMI 2.0 (section 2.1.5, fmi2Instantiate) gives the resources folder as a URI "according to
 * the IETF RFC 3986 syntax"; for a local folder that is a file URI (RFC 8089). Accepted here:
 *   file:///abs/path, file:/abs/path, file://localhost/abs/path (scheme and host in any case);
 *   percent escapes decoded (%20 a space, %C3%BC a UTF-8 u-umlaut), characters a sloppy host
 *   left unescaped (a space) taken as they are;
 *   Windows (windows != 0): file:///C:/dir and file:/C:/dir -> C:/dir; file://server/share ->
 *   //server/share (UNC); a plain C:\dir or C:/dir;
 *   POSIX: a plain absolute /abs/path (not a URI: taken as it is, not decoded).
 * Refused, with the reason in *why: NULL, empty, another scheme, a relative location
 * (file:dir, file://dir: "dir" is a host name in a URI, and not a local one), a host other
 * than localhost (POSIX), a query or fragment (an unescaped ? or #), a bad escape (% without
 * two hex digits), an escaped NUL, and a path that with "/wrdyn_image.bin" does not fit the
 * cap bytes of out (nothing is cut silently).
 */
#ifndef WRDYN_URI_H
#define WRDYN_URI_H
#include <stddef.h>
#include <string.h>

static int wrdyn_hex(char ch) {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
}

static int wrdyn_ieq(const char *a, const char *b, size_t n) {       /* ASCII, n bytes */
    size_t k;
    for (k = 0; k < n; k++) {
        char x = a[k], y = b[k];
        if (x >= 'A' && x <= 'Z') x = (char)(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = (char)(y - 'A' + 'a');
        if (x != y || !x) return 0;
    }
    return 1;
}

static int wrdyn_drive(const char *p) {                  /* "C:" followed by / \ or the end */
    return ((p[0] >= 'A' && p[0] <= 'Z') || (p[0] >= 'a' && p[0] <= 'z')) && p[1] == ':'
           && (p[2] == '/' || p[2] == '\\' || p[2] == 0);
}

/* 0 and the path in out (cap bytes, NUL-terminated, room left for the image's name), or -1
   with *why set; out holds the folder, without a promise of a trailing separator */
static int wrdyn_uri_path(const char *uri, char *out, size_t cap, int windows, const char **why) {
    static const char *TAIL = "/wrdyn_image.bin";
    const char *p, *end;
    size_t n = 0, room;
    int decode = 1;
    if (cap <= strlen(TAIL) + 1) { *why = "no room for a path"; return -1; }
    room = cap - strlen(TAIL) - 1;
    if (!uri) { *why = "no resource location (NULL)"; return -1; }
    if (!*uri) { *why = "the resource location is empty"; return -1; }
    if (wrdyn_ieq(uri, "file:", 5)) {
        p = uri + 5;
        if (p[0] == '/' && p[1] == '/') {                     /* an authority: //host/... */
            const char *host = p + 2, *slash = strchr(host, '/');
            size_t hn = slash ? (size_t)(slash - host) : strlen(host);
            if (hn == 0 || (hn == 9 && wrdyn_ieq(host, "localhost", 9))) {
                if (!slash) { *why = "the file URI has no path (file:// alone)"; return -1; }
                p = slash;
            } else if (windows && slash) {                    /* UNC: //server/share/... */
                if (hn + 2 > room) { *why = "the resource location is too long"; return -1; }
                out[n++] = '/';
                out[n++] = '/';
                memcpy(out + n, host, hn);
                n += hn;
                p = slash;
            } else {
                *why = windows ? "the file URI names a host but no path"
                               : "the file URI names a host other than localhost, or a relative "
                                 "folder (file://dir): give an absolute path, file:///dir";
                return -1;
            }
        } else if (p[0] != '/') {
            *why = "the file URI is relative (file:dir): give an absolute path, file:///dir";
            return -1;
        }
    } else if (uri[0] == '/' || (windows && wrdyn_drive(uri))) {
        p = uri;                                              /* a plain path, not a URI */
        decode = 0;
    } else {
        *why = "not a file URI (file:///...) nor an absolute path";
        return -1;
    }
    end = p + strlen(p);
    while (p < end) {
        char ch = *p;
        if (decode && (ch == '?' || ch == '#')) {
            *why = "the file URI has a query or fragment (an unescaped ? or #)";
            return -1;
        }
        if (decode && ch == '%') {
            int hi = p + 1 < end ? wrdyn_hex(p[1]) : -1, lo = p + 2 < end ? wrdyn_hex(p[2]) : -1;
            if (hi < 0 || lo < 0) { *why = "bad percent escape (% needs two hex digits)"; return -1; }
            ch = (char)(hi * 16 + lo);
            if (!ch) { *why = "an escaped NUL (%00) in the file URI"; return -1; }
            p += 3;
        } else {
            p++;
        }
        if (n >= room) { *why = "the resource location is too long"; return -1; }
        out[n++] = ch;
    }
    out[n] = 0;
    if (windows && decode && out[0] == '/' && wrdyn_drive(out + 1))   /* /C:/dir -> C:/dir */
        memmove(out, out + 1, n--);
    if (!n) { *why = "the resource path is empty"; return -1; }
    return 0;
}
#endif
