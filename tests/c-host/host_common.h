/*
 * What the plain-C hosts (fmu_host.c for FMI 2.0, fmu_host3.c for FMI 3.0) share: loading a
 * library with dlopen or LoadLibrary, counting failed checks, and IEEE 754 bit patterns for
 * bit-for-bit comparisons.
 */
#ifndef HOST_COMMON_H
#define HOST_COMMON_H

#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library_t;
static inline library_t library_open(const char *path) { return LoadLibraryA(path); }
static inline void *library_symbol(library_t lib, const char *name) {
    return (void *)(uintptr_t)GetProcAddress(lib, name);
}
static inline void library_close(library_t lib) { FreeLibrary(lib); }
static inline const char *library_error(void) {
    static char message[64];
    snprintf(message, sizeof message, "Windows error %lu", (unsigned long)GetLastError());
    return message;
}
#else
#include <dlfcn.h>
typedef void *library_t;
static inline library_t library_open(const char *path) {
    return dlopen(path, RTLD_NOW | RTLD_LOCAL);
}
static inline void *library_symbol(library_t lib, const char *name) { return dlsym(lib, name); }
static inline void library_close(library_t lib) { dlclose(lib); }
static inline const char *library_error(void) { return dlerror(); }
#endif

/* The number of failed checks; a host exits non-zero when it is not 0. */
static int failures;

static inline void fail(const char *what, ...) {
    va_list args;
    va_start(args, what);
    fputs("fmu_host: FAILED: ", stderr);
    vfprintf(stderr, what, args);
    fputc('\n', stderr);
    va_end(args);
    failures++;
}

static inline uint64_t bits_of(double x) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static inline int same_bits(const double *a, const double *b, size_t n) {
    for (size_t i = 0; i < n; i++)
        if (bits_of(a[i]) != bits_of(b[i])) return 0;
    return 1;
}

/* The exported symbol `name`, counted as a failure when it is missing. */
static inline void *resolve(library_t lib, const char *name) {
    void *f = library_symbol(lib, name);
    if (!f) fail("%s is not exported", name);
    return f;
}

/* Loads `binary` and checks that it exports every one of `names`; NULL (with the reason on
 * stderr and the failures counted) when it does not load or lacks a function. */
static inline library_t load_exporting_all(const char *binary, const char *const *names,
                                           size_t count) {
    library_t lib = library_open(binary);
    if (!lib) {
        fprintf(stderr, "fmu_host: FAILED: cannot load %s: %s\n", binary, library_error());
        failures++;
        return NULL;
    }
    size_t exported = 0;
    for (size_t i = 0; i < count; i++)
        if (resolve(lib, names[i])) exported++;
    if (exported != count) {
        fail("%s exports %zu of the %zu functions", binary, exported, count);
        library_close(lib);
        return NULL;
    }
    return lib;
}

#endif
