/*
 * A small FMI 2.0 master for the memory and thread checks of the FMU's shared
 * library (scripts/reliability/valgrind.sh runs it under memcheck and helgrind).
 *
 *   fmu_driver MODE LIB GUID VR_TORQUE VR_SPEED VR_OUT_FIRST VR_OUT_LAST [N]
 *
 * MODE
 *   loop     N times: instantiate, setup, initialise, 20 steps with inputs
 *            and outputs, get/serialise/deserialise/set/free FMU states,
 *            reset, terminate, free.
 *   dlopen   N dlopen/dlsym/instantiate/step/free/dlclose cycles; every
 *            fmi2 function of the standard must be exported.
 *   threads  N threads, one instance each, stepped concurrently (and a
 *            serialised state of each deserialised into the others).
 *   corrupt  deserialises corrupted states: every truncation, every bit of
 *            the header flipped, a sample of payload bits, another GUID, a
 *            future format version, huge length fields (with the checksum
 *            recomputed so that only the length checks stand between the
 *            blob and the decoder); each must be refused with fmi2Error and
 *            a logged message.
 *   panic    a state with a recomputed checksum that claims stepComplete
 *            without a simulation; fmi2DoStep on it must return (Error or
 *            Fatal) without leaking; reports what the library printed.
 *
 * The environment variable FMU_RESOURCES gives the fmuResourceLocation (the
 * file: URI of an extracted FMU's resources folder; valgrind.sh sets it).
 *
 * The logger is a real variadic C function (vsnprintf of the format). The
 * driver also checks that the library writes nothing to stdout or stderr:
 * both are redirected to a temporary file around every FMU call batch.
 * Exit status 0 when every check passed; the summary line is
 * "driver MODE: N checks, F failures".
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef void *fmi2Component;
typedef int fmi2Status;
enum { OK = 0, WARNING = 1, DISCARD = 2, ERROR = 3, FATAL = 4 };

typedef void (*fmi2CallbackLogger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2CallbackFunctions;

struct api {
    void *lib;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2CallbackFunctions *, int, int);
    void (*free_instance)(fmi2Component);
    int (*setup)(fmi2Component, int, double, double, int, double);
    int (*enter)(fmi2Component);
    int (*exit_init)(fmi2Component);
    int (*terminate)(fmi2Component);
    int (*reset)(fmi2Component);
    int (*get_real)(fmi2Component, const unsigned *, size_t, double *);
    int (*set_real)(fmi2Component, const unsigned *, size_t, const double *);
    int (*do_step)(fmi2Component, double, double, int);
    int (*get_state)(fmi2Component, void **);
    int (*set_state)(fmi2Component, void *);
    int (*free_state)(fmi2Component, void **);
    int (*state_size)(fmi2Component, void *, size_t *);
    int (*serialize)(fmi2Component, void *, char *, size_t);
    int (*deserialize)(fmi2Component, const char *, size_t, void **);
    int (*real_status)(fmi2Component, int, double *);
};

static const char *ALL_FUNCTIONS[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus", NULL};

static const char *LIB, *GUID;
static unsigned VR_TORQUE, VR_SPEED, VR_OUT_FIRST, VR_OUT_LAST;
static long checks, failures;
static pthread_mutex_t count_lock = PTHREAD_MUTEX_INITIALIZER;

#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        pthread_mutex_lock(&count_lock);                                     \
        checks++;                                                            \
        if (!(cond)) {                                                       \
            failures++;                                                      \
            if (failures <= 20) {                                            \
                fprintf(real_stdout, "FAIL %s:%d: ", __FILE__, __LINE__);    \
                fprintf(real_stdout, __VA_ARGS__);                           \
                fprintf(real_stdout, "\n");                                  \
            }                                                                \
        }                                                                    \
        pthread_mutex_unlock(&count_lock);                                   \
    } while (0)

static FILE *real_stdout;

/* Per-instance logger environment. */
struct env {
    pthread_mutex_t lock;
    long messages, errors, discards;
    char last[1024];
};

static void logger(void *e, const char *name, int status, const char *category,
                   const char *fmt, ...) {
    struct env *env = e;
    (void)name;
    (void)category;
    pthread_mutex_lock(&env->lock);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(env->last, sizeof env->last, fmt, ap);
    va_end(ap);
    env->messages++;
    if (status == ERROR) env->errors++;
    if (status == DISCARD) env->discards++;
    pthread_mutex_unlock(&env->lock);
}

static long errors_of(struct env *e) {
    pthread_mutex_lock(&e->lock);
    long n = e->errors;
    pthread_mutex_unlock(&e->lock);
    return n;
}

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) {
        fprintf(real_stdout, "missing symbol %s\n", name);
        exit(2);
    }
    return p;
}

static void load(struct api *a) {
    a->lib = dlopen(LIB, RTLD_NOW | RTLD_LOCAL);
    if (!a->lib) {
        fprintf(real_stdout, "dlopen %s: %s\n", LIB, dlerror());
        exit(2);
    }
    for (const char **f = ALL_FUNCTIONS; *f; f++) sym(a->lib, *f);
    a->instantiate = sym(a->lib, "fmi2Instantiate");
    a->free_instance = sym(a->lib, "fmi2FreeInstance");
    a->setup = sym(a->lib, "fmi2SetupExperiment");
    a->enter = sym(a->lib, "fmi2EnterInitializationMode");
    a->exit_init = sym(a->lib, "fmi2ExitInitializationMode");
    a->terminate = sym(a->lib, "fmi2Terminate");
    a->reset = sym(a->lib, "fmi2Reset");
    a->get_real = sym(a->lib, "fmi2GetReal");
    a->set_real = sym(a->lib, "fmi2SetReal");
    a->do_step = sym(a->lib, "fmi2DoStep");
    a->get_state = sym(a->lib, "fmi2GetFMUstate");
    a->set_state = sym(a->lib, "fmi2SetFMUstate");
    a->free_state = sym(a->lib, "fmi2FreeFMUstate");
    a->state_size = sym(a->lib, "fmi2SerializedFMUstateSize");
    a->serialize = sym(a->lib, "fmi2SerializeFMUstate");
    a->deserialize = sym(a->lib, "fmi2DeSerializeFMUstate");
    a->real_status = sym(a->lib, "fmi2GetRealStatus");
}

static void unload(struct api *a) {
    CHECK(dlclose(a->lib) == 0, "dlclose: %s", dlerror());
    a->lib = NULL;
}

static fmi2Component make(struct api *a, const char *name, struct env *env,
                          fmi2CallbackFunctions *cb) {
    memset(env, 0, sizeof *env);
    pthread_mutex_init(&env->lock, NULL);
    memset(cb, 0, sizeof *cb);
    cb->logger = logger;
    cb->componentEnvironment = env;
    fmi2Component c = a->instantiate(name, 1, GUID, getenv("FMU_RESOURCES"), cb, 0, 0);
    CHECK(c != NULL, "fmi2Instantiate(%s) returned NULL: %s", name, env->last);
    return c;
}

static void init(struct api *a, fmi2Component c, struct env *env) {
    CHECK(a->setup(c, 1, 1e-6, 0.0, 0, 0.0) == OK, "setup: %s", env->last);
    CHECK(a->enter(c) == OK, "enter: %s", env->last);
    CHECK(a->exit_init(c) == OK, "exit: %s", env->last);
}

/* Steps [t, t + n h) with an oscillating torque; checks the outputs are finite. */
static double steps(struct api *a, fmi2Component c, struct env *env, double t, int n,
                    double h) {
    unsigned nout = VR_OUT_LAST - VR_OUT_FIRST + 1;
    unsigned *vrs = malloc(nout * sizeof *vrs);
    double *out = malloc(nout * sizeof *out);
    for (unsigned k = 0; k < nout; k++) vrs[k] = VR_OUT_FIRST + k;
    for (int k = 0; k < n; k++) {
        double torque = 30.0 + 5.0 * sin(2000.0 * t);
        CHECK(a->set_real(c, &VR_TORQUE, 1, &torque) == OK, "set torque: %s", env->last);
        int st = a->do_step(c, t, h, 1);
        CHECK(st == OK, "doStep at %g: status %d: %s", t, st, env->last);
        t += h;
        CHECK(a->get_real(c, vrs, nout, out) == OK, "get outputs: %s", env->last);
        for (unsigned j = 0; j < nout; j++) CHECK(isfinite(out[j]), "output %u = %g", vrs[j], out[j]);
    }
    free(vrs);
    free(out);
    return t;
}

/* Serialises a state of c; returns a malloc'd buffer and its size. */
static char *serialize(struct api *a, fmi2Component c, struct env *env, void *s, size_t *size) {
    *size = 0;
    CHECK(a->state_size(c, s, size) == OK, "state size: %s", env->last);
    char *buf = malloc(*size ? *size : 1);
    CHECK(a->serialize(c, s, buf, *size) == OK, "serialize: %s", env->last);
    return buf;
}

/* ---- the output check: nothing on stdout or stderr from the library ---- */
static FILE *quiet_file;
static int saved_out = -1, saved_err = -1;

static void quiet_begin(void) {
    fflush(stdout);
    fflush(stderr);
    if (!quiet_file) quiet_file = tmpfile();
    saved_out = dup(1);
    saved_err = dup(2);
    dup2(fileno(quiet_file), 1);
    dup2(fileno(quiet_file), 2);
}

/* Restores stdout/stderr; returns the bytes written meanwhile. */
static long quiet_bytes(void) {
    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    long n = lseek(fileno(quiet_file), 0, SEEK_END);
    return n;
}

static void quiet_end(const char *what) {
    long n = quiet_bytes();
    CHECK(n == 0, "%s: the library wrote %ld bytes to stdout/stderr", what, n);
}

/* ---- modes ---- */

static void mode_loop(int n) {
    struct api a;
    load(&a);
    for (int i = 0; i < n; i++) {
        struct env env;
        fmi2CallbackFunctions cb;
        quiet_begin();
        fmi2Component c = make(&a, "loop", &env, &cb);
        if (!c) {
            quiet_end("loop");
            continue;
        }
        init(&a, c, &env);
        double t = steps(&a, c, &env, 0.0, 20, 1e-4);
        double t_state = t;
        void *s = NULL;
        CHECK(a.get_state(c, &s) == OK && s, "get state: %s", env.last);
        size_t size;
        char *buf = serialize(&a, c, &env, s, &size);
        t = steps(&a, c, &env, t, 5, 1e-4);
        void *s2 = NULL;
        CHECK(a.deserialize(c, buf, size, &s2) == OK && s2, "deserialize: %s", env.last);
        CHECK(a.set_state(c, s2) == OK, "set state: %s", env.last);
        double last = -1;
        int rs = a.real_status(c, 2, &last);
        CHECK(rs == OK && last == t_state, "last successful time %g after restoring the state of %g (status %d)", last, t_state, rs);
        CHECK(a.free_state(c, &s) == OK && s == NULL, "free state");
        /* s2 is left for fmi2FreeInstance to free (every state must go with the instance). */
        free(buf);
        if (i % 2 == 0) {
            CHECK(a.terminate(c) == OK, "terminate: %s", env.last);
            CHECK(a.reset(c) == OK, "reset: %s", env.last);
            init(&a, c, &env);
            steps(&a, c, &env, 0.0, 3, 1e-4);
        }
        a.free_instance(c);
        quiet_end("loop");
    }
    unload(&a);
}

static void mode_dlopen(int n) {
    for (int i = 0; i < n; i++) {
        struct api a;
        quiet_begin();
        load(&a);
        struct env env;
        fmi2CallbackFunctions cb;
        fmi2Component c = make(&a, "dl", &env, &cb);
        if (c) {
            if (i % 100 == 0) {
                init(&a, c, &env);
                steps(&a, c, &env, 0.0, 2, 1e-4);
            }
            a.free_instance(c);
        }
        quiet_end("dlopen");
        unload(&a);
    }
}

struct worker {
    struct api *a;
    int idx, steps;
    fmi2Component c;
    struct env env;
    fmi2CallbackFunctions cb;
    char *blob;
    size_t size;
    pthread_barrier_t *barrier;
    struct worker *all;
    int count;
};

static void *thread_main(void *p) {
    struct worker *w = p;
    char name[32];
    snprintf(name, sizeof name, "thread%d", w->idx);
    w->c = make(w->a, name, &w->env, &w->cb);
    if (w->c) {
        init(w->a, w->c, &w->env);
        double t = steps(w->a, w->c, &w->env, 0.0, w->steps, 1e-4);
        void *s = NULL;
        CHECK(w->a->get_state(w->c, &s) == OK, "get state: %s", w->env.last);
        w->blob = serialize(w->a, w->c, &w->env, s, &w->size);
        CHECK(w->a->free_state(w->c, &s) == OK, "free state");
        pthread_barrier_wait(w->barrier);
        /* Each instance takes the serialised state of the next one and steps on. */
        struct worker *o = &w->all[(w->idx + 1) % w->count];
        void *s2 = NULL;
        CHECK(w->a->deserialize(w->c, o->blob, o->size, &s2) == OK, "deserialize other: %s", w->env.last);
        CHECK(w->a->set_state(w->c, s2) == OK, "set other: %s", w->env.last);
        steps(w->a, w->c, &w->env, t, w->steps / 2, 1e-4);
        CHECK(w->a->free_state(w->c, &s2) == OK, "free state");
        pthread_barrier_wait(w->barrier);
        w->a->free_instance(w->c);
    } else {
        pthread_barrier_wait(w->barrier);
        pthread_barrier_wait(w->barrier);
    }
    return NULL;
}

static void mode_threads(int n) {
    struct api a;
    load(&a);
    struct worker *ws = calloc(n, sizeof *ws);
    pthread_t *th = calloc(n, sizeof *th);
    pthread_barrier_t barrier;
    pthread_barrier_init(&barrier, NULL, n);
    quiet_begin();
    for (int i = 0; i < n; i++) {
        ws[i] = (struct worker){.a = &a, .idx = i, .steps = 40, .barrier = &barrier, .all = ws, .count = n};
        pthread_create(&th[i], NULL, thread_main, &ws[i]);
    }
    for (int i = 0; i < n; i++) pthread_join(th[i], NULL);
    quiet_end("threads");
    for (int i = 0; i < n; i++) free(ws[i].blob);
    pthread_barrier_destroy(&barrier);
    free(ws);
    free(th);
    unload(&a);
}

static uint64_t fnv(const unsigned char *p, size_t n) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

/* Header: magic 8, version 8, GUID length 8, GUID, payload length 8, checksum 8. */
static size_t payload_at(const char *b) {
    uint64_t glen;
    memcpy(&glen, b + 16, 8);
    return 24 + glen + 16;
}

static void refit_checksum(char *b, size_t size) {
    size_t p = payload_at(b);
    uint64_t sum = fnv((const unsigned char *)b + p, size - p);
    memcpy(b + p - 8, &sum, 8);
}

/* Deserialises bytes into c; must be refused with a message. */
static void refused(struct api *a, fmi2Component c, struct env *env, const char *bytes,
                    size_t size, const char *what) {
    long before = errors_of(env);
    void *s = NULL;
    int st = a->deserialize(c, bytes, size, &s);
    CHECK(st == ERROR && s == NULL, "%s: status %d, state %p", what, st, s);
    CHECK(errors_of(env) > before, "%s: refused without a message", what);
    if (st == OK && s) a->free_state(c, &s);
}

static void mode_corrupt(int sample) {
    struct api a;
    load(&a);
    struct env env;
    fmi2CallbackFunctions cb;
    quiet_begin();
    fmi2Component c = make(&a, "corrupt", &env, &cb);
    init(&a, c, &env);
    steps(&a, c, &env, 0.0, 30, 1e-4);
    void *s = NULL;
    a.get_state(c, &s);
    size_t size;
    char *good = serialize(&a, c, &env, s, &size);
    char *b = malloc(size + 64);
    char what[128];
    /* The good blob is accepted (a check of the check). */
    void *ok = NULL;
    CHECK(a.deserialize(c, good, size, &ok) == OK, "the untouched state is refused: %s", env.last);
    a.free_state(c, &ok);
    /* Every truncation (one byte steps through the header, then a stride). */
    for (size_t n = 0; n < size; n += (n < 256 ? 1 : 97)) {
        memcpy(b, good, n);
        snprintf(what, sizeof what, "truncated to %zu of %zu bytes", n, size);
        refused(&a, c, &env, b, n, what);
    }
    /* Every header bit, then a sample of payload bits. */
    size_t header = payload_at(good);
    for (size_t bit = 0; bit < header * 8; bit++) {
        memcpy(b, good, size);
        b[bit / 8] ^= (char)(1 << (bit % 8));
        snprintf(what, sizeof what, "header bit %zu flipped", bit);
        refused(&a, c, &env, b, size, what);
    }
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    for (int k = 0; k < sample; k++) {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        size_t bit = header * 8 + rng % ((size - header) * 8);
        memcpy(b, good, size);
        b[bit / 8] ^= (char)(1 << (bit % 8));
        snprintf(what, sizeof what, "payload bit %zu flipped", bit);
        refused(&a, c, &env, b, size, what);
    }
    /* Another FMU's GUID (a 4-planet build: same length, other digits). */
    memcpy(b, good, size);
    b[24 + 1] = b[24 + 1] == '0' ? '1' : '0';
    refused(&a, c, &env, b, size, "GUID of another FMU");
    /* Future format versions. */
    uint64_t current;
    memcpy(&current, b + 8, 8);
    uint64_t versions[] = {current + 1, current + 1000, UINT64_MAX};
    for (int k = 0; k < 3; k++) {
        memcpy(b, good, size);
        memcpy(b + 8, &versions[k], 8);
        refused(&a, c, &env, b, size, "future format version");
    }
    /* Huge GUID and payload lengths: no allocation may follow from them. */
    uint64_t huge[] = {UINT64_MAX, 1ull << 62, 1ull << 40, 65, (uint64_t)size * 1000};
    for (int k = 0; k < 5; k++) {
        memcpy(b, good, size);
        memcpy(b + 16, &huge[k], 8);
        refused(&a, c, &env, b, size, "huge GUID length");
        memcpy(b, good, size);
        memcpy(b + header - 16, &huge[k], 8);
        refused(&a, c, &env, b, size, "huge payload length");
    }
    /* Payload u64 fields overwritten with huge counts, checksum refitted: the
     * decoder's own length checks must refuse them (vector lengths, the
     * indicator sample count, the integrator size). Every 8-byte offset of the first 800 payload bytes (parameters, inputs, times, the
     * integrator's size and first vectors) and then every 1000th byte is tried. */
    long accepted = 0, tried = 0;
    for (size_t off = header; off + 8 <= size; off += (off < header + 800 ? 8 : 1000)) {
        for (int k = 0; k < 2; k++) {
            uint64_t v = k ? UINT64_MAX : (1ull << 40);
            memcpy(b, good, size);
            memcpy(b + off, &v, 8);
            refit_checksum(b, size);
            void *x = NULL;
            long before = errors_of(&env);
            int st = a.deserialize(c, b, size, &x);
            tried++;
            if (st == OK) {
                accepted++; /* a huge double is still a valid bit pattern somewhere */
                a.free_state(c, &x);
            } else {
                CHECK(st == ERROR && errors_of(&env) > before, "refitted huge field at %zu: status %d", off, st);
            }
        }
    }
    fprintf(real_stdout, "corrupt: %ld refitted-checksum huge-field blobs, %ld accepted (huge doubles), %ld refused\n",
            tried, accepted, tried - accepted);
    /* Trailing garbage and an empty or NULL buffer. */
    memcpy(b, good, size);
    memset(b + size, 0x5a, 64);
    refused(&a, c, &env, b, size + 64, "64 trailing bytes");
    refused(&a, c, &env, b, 0, "empty");
    refused(&a, c, &env, NULL, 100, "NULL bytes, size 100");
    free(b);
    free(good);
    a.free_state(c, &s);
    a.free_instance(c);
    quiet_end("corrupt");
    unload(&a);
}

/* A state that claims stepComplete without a simulation (the state of a
 * just-instantiated FMU with its phase changed, checksum recomputed): the FMU
 * accepts it and fmi2DoStep panics inside (caught: fmi2Fatal). Checks that
 * the call returns (Error or Fatal), that nothing leaks (memcheck), and
 * reports what the library printed while panicking. */
static void mode_panic(void) {
    struct api a;
    load(&a);
    struct env env, env2;
    fmi2CallbackFunctions cb, cb2;
    fmi2Component c = make(&a, "source", &env, &cb);
    fmi2Component c2 = make(&a, "victim", &env2, &cb2);
    void *s = NULL;
    CHECK(a.get_state(c, &s) == OK, "get state");
    size_t size;
    char *b = serialize(&a, c, &env, s, &size);
    uint64_t phase = 2;
    memcpy(b + payload_at(b), &phase, 8);
    refit_checksum(b, size);
    void *s2 = NULL;
    int st = a.deserialize(c2, b, size, &s2);
    if (st == OK) {
        CHECK(a.set_state(c2, s2) == OK, "set state");
        quiet_begin();
        st = a.do_step(c2, 0.0, 1e-4, 1);
        long n = quiet_bytes();
        CHECK(st == ERROR || st == FATAL, "doStep on the inconsistent state: status %d", st);
        fprintf(real_stdout, "panic: inconsistent state accepted; doStep returned %d (%s), logged \"%s\"; "
                "the library wrote %ld bytes to stdout/stderr%s\n",
                st, st == FATAL ? "fmi2Fatal" : "not fatal", env2.last, n,
                n ? " (FINDING: the panic message goes to stderr)" : "");
        if (n) {
            char text[512] = {0};
            lseek(fileno(quiet_file), 0, SEEK_SET);
            ssize_t k = read(fileno(quiet_file), text, sizeof text - 1);
            char *line = text;
            while (k > 0 && *line == '\n') line++;
            if (k > 0) fprintf(real_stdout, "panic: stderr began with: %.*s\n", (int)strcspn(line, "\n"), line);
        }
    } else {
        fprintf(real_stdout, "panic: the inconsistent state was refused (status %d): %s\n", st, env2.last);
    }
    free(b);
    a.free_state(c, &s);
    a.free_instance(c);
    a.free_instance(c2);
    unload(&a);
}

int main(int argc, char **argv) {
    real_stdout = fdopen(dup(1), "w");
    setvbuf(real_stdout, NULL, _IONBF, 0);
    if (argc < 8) {
        fprintf(stderr, "usage: %s MODE LIB GUID VR_TORQUE VR_SPEED VR_OUT_FIRST VR_OUT_LAST [N]\n", argv[0]);
        return 2;
    }
    const char *mode = argv[1];
    LIB = argv[2];
    GUID = argv[3];
    VR_TORQUE = (unsigned)atoi(argv[4]);
    VR_SPEED = (unsigned)atoi(argv[5]);
    VR_OUT_FIRST = (unsigned)atoi(argv[6]);
    VR_OUT_LAST = (unsigned)atoi(argv[7]);
    int n = argc > 8 ? atoi(argv[8]) : 10;
    if (!strcmp(mode, "loop")) mode_loop(n);
    else if (!strcmp(mode, "dlopen")) mode_dlopen(n);
    else if (!strcmp(mode, "threads")) mode_threads(n);
    else if (!strcmp(mode, "corrupt")) mode_corrupt(n);
    else if (!strcmp(mode, "panic")) mode_panic();
    else {
        fprintf(stderr, "unknown mode %s\n", mode);
        return 2;
    }
    fprintf(real_stdout, "driver %s: %ld checks, %ld failures\n", mode, checks, failures);
    if (quiet_file) fclose(quiet_file);
    fclose(real_stdout);
    return failures ? 1 : 0;
}
