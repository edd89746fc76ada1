/*
 * A small portable FMI 2.0 co-simulation master for the cross-platform test
 * (tests/python/test_fmu_platforms.py): the same source is built with gcc
 * for Linux (dlopen) and with x86_64-w64-mingw32-gcc for Windows
 * (LoadLibrary; run under wine), so both libraries of the FMU are driven by
 * the same code.
 *
 *   master LIB GUID RESOURCE_URI TOLERANCE STEPS H OUT_FILE CYCLES
 *          VR_TORQUE TORQUE VR_SPEED SPEED VR_OUT...
 *
 * Loads LIB, instantiates it (co-simulation, visible, logging off), sets up
 * the experiment (TOLERANCE, start 0, no stop time), sets the inputs,
 * initialises and takes STEPS communication steps of H seconds, writing
 * after every step one line "t value value ..." of the outputs VR_OUT...
 * (%.17g, so that the values are exact) to OUT_FILE. Then it loads and
 * unloads the library CYCLES more times (instantiate, one step, free,
 * unload) to check that it survives unload/reload cycles. The logger writes
 * the messages to stderr. Exit status 0 when every call returned fmi2OK;
 * the last line on stdout is "master: N steps, F failures".
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library;
static library load(const char *path) { return LoadLibraryA(path); }
static void *symbol(library lib, const char *name) {
    return (void *)(INT_PTR)GetProcAddress(lib, name);
}
static void unload(library lib) { FreeLibrary(lib); }
#else
#include <dlfcn.h>
typedef void *library;
static library load(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library lib, const char *name) { return dlsym(lib, name); }
static void unload(library lib) { dlclose(lib); }
#endif

typedef void *fmi2Component;
typedef void (*fmi2CallbackLogger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2CallbackFunctions;

struct api {
    library lib;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2CallbackFunctions *, int, int);
    void (*free_instance)(fmi2Component);
    int (*setup)(fmi2Component, int, double, double, int, double);
    int (*enter)(fmi2Component);
    int (*exit_init)(fmi2Component);
    int (*terminate)(fmi2Component);
    int (*get_real)(fmi2Component, const unsigned *, size_t, double *);
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *);
    int (*do_step)(fmi2Component, double, double, int);
};

static long failures;

static void logger(void *env, const char *name, int status, const char *category,
                   const char *fmt, ...) {
    char text[2048];
    va_list ap;
    (void)env;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    fprintf(stderr, "log %s status %d [%s]: %s\n", name ? name : "", status,
            category ? category : "", text);
}

static int open_api(struct api *a, const char *path) {
    a->lib = load(path);
    if (!a->lib) {
        fprintf(stderr, "master: cannot load %s\n", path);
        return 0;
    }
#define BIND(field, name)                                                  \
    do {                                                                   \
        *(void **)&a->field = symbol(a->lib, name);                        \
        if (!a->field) {                                                   \
            fprintf(stderr, "master: %s is not exported\n", name);         \
            return 0;                                                      \
        }                                                                  \
    } while (0)
    BIND(instantiate, "fmi2Instantiate");
    BIND(free_instance, "fmi2FreeInstance");
    BIND(setup, "fmi2SetupExperiment");
    BIND(enter, "fmi2EnterInitializationMode");
    BIND(exit_init, "fmi2ExitInitializationMode");
    BIND(terminate, "fmi2Terminate");
    BIND(get_real, "fmi2GetReal");
    BIND(set_real, "fmi2SetReal");
    BIND(do_step, "fmi2DoStep");
#undef BIND
    return 1;
}

#define CALL(what, expr)                                                   \
    do {                                                                   \
        int status_ = (expr);                                              \
        if (status_ != 0) {                                                \
            failures++;                                                    \
            fprintf(stderr, "master: %s returned %d\n", what, status_);    \
        }                                                                  \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 14) {
        fprintf(stderr,
                "usage: master LIB GUID RESOURCE_URI TOLERANCE STEPS H OUT_FILE CYCLES "
                "VR_TORQUE TORQUE VR_SPEED SPEED VR_OUT...\n");
        return 2;
    }
    const char *path = argv[1], *guid = argv[2], *resources = argv[3];
    double tolerance = atof(argv[4]);
    long steps = atol(argv[5]);
    double h = atof(argv[6]);
    const char *out_file = argv[7];
    long cycles = atol(argv[8]);
    unsigned in_vr[2] = {(unsigned)strtoul(argv[9], NULL, 10),
                         (unsigned)strtoul(argv[11], NULL, 10)};
    double in_value[2] = {atof(argv[10]), atof(argv[12])};
    size_t n_out = (size_t)(argc - 13);
    unsigned *out_vr = calloc(n_out, sizeof *out_vr);
    double *out = calloc(n_out, sizeof *out);
    for (size_t k = 0; k < n_out; k++) out_vr[k] = (unsigned)strtoul(argv[13 + k], NULL, 10);

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    struct api a;
    if (!open_api(&a, path)) return 1;
    fmi2Component c = a.instantiate("master", 1, guid, resources, &callbacks, 1, 0);
    if (!c) {
        fprintf(stderr, "master: fmi2Instantiate returned NULL\n");
        return 1;
    }
    FILE *f = fopen(out_file, "w");
    if (!f) {
        fprintf(stderr, "master: cannot write %s\n", out_file);
        return 1;
    }
    CALL("fmi2SetupExperiment", a.setup(c, 1, tolerance, 0.0, 0, 0.0));
    CALL("fmi2SetReal (inputs)", a.set_real(c, in_vr, 2, in_value));
    CALL("fmi2EnterInitializationMode", a.enter(c));
    CALL("fmi2ExitInitializationMode", a.exit_init(c));
    long done = 0;
    for (long k = 0; k < steps; k++) {
        /* Products, not sums: the communication points of the Python tests. */
        double t = h * (double)k;
        int st = a.do_step(c, t, h * (double)(k + 1) - t, 1);
        if (st != 0) {
            failures++;
            fprintf(stderr, "master: fmi2DoStep returned %d at t = %.17g\n", st, t);
            break;
        }
        CALL("fmi2GetReal", a.get_real(c, out_vr, n_out, out));
        fprintf(f, "%.17g", h * (double)(k + 1));
        for (size_t j = 0; j < n_out; j++) fprintf(f, " %.17g", out[j]);
        fputc('\n', f);
        done++;
    }
    fclose(f);
    CALL("fmi2Terminate", a.terminate(c));
    a.free_instance(c);
    unload(a.lib);

    for (long k = 0; k < cycles; k++) {
        if (!open_api(&a, path)) return 1;
        c = a.instantiate("cycle", 1, guid, resources, &callbacks, 1, 0);
        if (!c) {
            failures++;
            fprintf(stderr, "master: cycle %ld: fmi2Instantiate returned NULL\n", k);
            break;
        }
        CALL("fmi2SetupExperiment", a.setup(c, 1, tolerance, 0.0, 0, 0.0));
        CALL("fmi2EnterInitializationMode", a.enter(c));
        CALL("fmi2ExitInitializationMode", a.exit_init(c));
        CALL("fmi2DoStep", a.do_step(c, 0.0, h, 1));
        a.free_instance(c);
        unload(a.lib);
    }
    printf("master: %ld steps, %ld cycles, %ld failures\n", done, cycles, failures);
    free(out_vr);
    free(out);
    return failures ? 1 : 0;
}
