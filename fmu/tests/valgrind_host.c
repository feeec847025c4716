/* A minimal FMI 2 / FMI 3 Co-Simulation host for the leak check (scripts/valgrind_fmu.sh): each cycle loads
 * the shared library with dlopen, instantiates, provokes one illegal call (Error + log), frees the instance and
 * unloads the library. Every FULL_EVERY-th round over the FMUs (env VALGRIND_FULL_EVERY, default 10; 1 = every
 * cycle) the cycle also initialises, steps and saves/serialises/restores/frees an FMU state before the illegal
 * call: BipedGait solves its walk when initialisation ends (≈ 0.2 s natively, ≈ 10 s under valgrind), which
 * would otherwise dominate a 1,000-cycle run.
 * Usage: valgrind_host CYCLES (SO GUID RESOURCE_LOCATION VERSION)...   (VERSION 2 or 3) */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *(*inst2_t)(const char *, int, const char *, const char *, const void *, int, int);
typedef int (*c_t)(void *);
typedef void (*free_t)(void *);
typedef int (*setup_t)(void *, int, double, double, int, double);
typedef int (*step2_t)(void *, double, double, int);
typedef int (*getstate_t)(void *, void **);
typedef int (*size_t_t)(void *, void *, size_t *);
typedef int (*ser_t)(void *, void *, char *, size_t);
typedef int (*deser_t)(void *, const char *, size_t, void **);
typedef int (*freestate_t)(void *, void **);
typedef void *(*inst3_t)(const char *, const char *, const char *, bool, bool, bool, bool, const unsigned *, size_t,
                         void *, void *, void *);
typedef int (*enter3_t)(void *, bool, double, double, bool, double);
typedef int (*step3_t)(void *, double, double, bool, bool *, bool *, bool *, double *);

static int n_messages = 0;

static void logger2(void *env, const char *name, int status, const char *cat, const char *fmt, ...) {
    (void)env; (void)name; (void)status; (void)cat;
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    n_messages++;
}

static void logger3(void *env, int status, const char *cat, const char *msg) {
    (void)env; (void)status; (void)cat; (void)msg;
    n_messages++;
}

struct callbacks2 { void *logger, *alloc, *free, *step_finished, *env; };

#define SYM(T, name) T name = (T)dlsym(lib, #name); if (!name) { fprintf(stderr, "missing %s\n", #name); return 1; }

static int cycle2(const char *so, const char *guid, const char *res, int full) {
    void *lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen %s: %s\n", so, dlerror()); return 1; }
    SYM(inst2_t, fmi2Instantiate) SYM(free_t, fmi2FreeInstance) SYM(setup_t, fmi2SetupExperiment)
    SYM(c_t, fmi2EnterInitializationMode) SYM(c_t, fmi2ExitInitializationMode) SYM(step2_t, fmi2DoStep)
    SYM(c_t, fmi2Terminate) SYM(getstate_t, fmi2GetFMUstate) SYM(size_t_t, fmi2SerializedFMUstateSize)
    SYM(ser_t, fmi2SerializeFMUstate) SYM(deser_t, fmi2DeSerializeFMUstate) SYM(freestate_t, fmi2FreeFMUstate)
    SYM(getstate_t, fmi2SetFMUstate)
    struct callbacks2 cb = {(void *)logger2, NULL, NULL, NULL, NULL};
    void *c = fmi2Instantiate("leak", 1, guid, res, &cb, 0, 0);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
    if (!full) {
        /* a step before initialisation is illegal */
        if (fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) != 0 || fmi2DoStep(c, 0.0, 1e-3, 1) != 3) {
            fprintf(stderr, "misuse before initialisation not rejected\n");
            return 1;
        }
        fmi2FreeInstance(c);
        dlclose(lib);
        return 0;
    }
    int s = fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) | fmi2EnterInitializationMode(c) | fmi2ExitInitializationMode(c);
    for (int k = 0; k < 10; k++) s |= fmi2DoStep(c, k * 1e-3, 1e-3, 1);
    void *st = NULL, *st2 = NULL;
    size_t n = 0;
    s |= fmi2GetFMUstate(c, &st) | fmi2SerializedFMUstateSize(c, st, &n);
    char *buf = malloc(n);
    s |= fmi2SerializeFMUstate(c, st, buf, n) | fmi2DeSerializeFMUstate(c, buf, n, &st2);
    s |= ((int (*)(void *, void *))fmi2SetFMUstate)(c, st2);
    free(buf);
    s |= fmi2FreeFMUstate(c, &st) | fmi2FreeFMUstate(c, &st2);
    if (s != 0) { fprintf(stderr, "unexpected status in FMI 2 cycle\n"); return 1; }
    if (fmi2DoStep(c, 0.5, 0.0, 1) != 3) { fprintf(stderr, "misuse not rejected\n"); return 1; }
    fmi2FreeInstance(c);
    dlclose(lib);
    return 0;
}

static int cycle3(const char *so, const char *token, const char *res, int full) {
    void *lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen %s: %s\n", so, dlerror()); return 1; }
    SYM(inst3_t, fmi3InstantiateCoSimulation) SYM(free_t, fmi3FreeInstance) SYM(enter3_t, fmi3EnterInitializationMode)
    SYM(c_t, fmi3ExitInitializationMode) SYM(step3_t, fmi3DoStep) SYM(c_t, fmi3Terminate)
    SYM(getstate_t, fmi3GetFMUState) SYM(freestate_t, fmi3FreeFMUState)
    void *c = fmi3InstantiateCoSimulation("leak", token, res, false, false, false, false, NULL, 0, NULL,
                                          (void *)logger3, NULL);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 1; }
    bool ev, term, early;
    double lst;
    if (!full) {
        if (fmi3DoStep(c, 0.0, 1e-3, true, &ev, &term, &early, &lst) != 3) {
            fprintf(stderr, "misuse before initialisation not rejected\n");
            return 1;
        }
        fmi3FreeInstance(c);
        dlclose(lib);
        return 0;
    }
    int s = fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0) | fmi3ExitInitializationMode(c);
    for (int k = 0; k < 10; k++) s |= fmi3DoStep(c, k * 1e-3, 1e-3, true, &ev, &term, &early, &lst);
    void *st = NULL;
    s |= fmi3GetFMUState(c, &st) | fmi3FreeFMUState(c, &st) | fmi3Terminate(c);
    if (s != 0) { fprintf(stderr, "unexpected status in FMI 3 cycle\n"); return 1; }
    if (fmi3Terminate(c) != 3) { fprintf(stderr, "second terminate not rejected\n"); return 1; }
    fmi3FreeInstance(c);
    dlclose(lib);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 6 || (argc - 2) % 4 != 0) {
        fprintf(stderr, "usage: %s CYCLES (SO GUID RESOURCE VERSION)...\n", argv[0]);
        return 2;
    }
    int cycles = atoi(argv[1]);
    int n_fmus = (argc - 2) / 4;
    const char *fe = getenv("VALGRIND_FULL_EVERY");
    int full_every = fe ? atoi(fe) : 10;
    if (full_every < 1) full_every = 1;
    int n_full = 0;
    for (int i = 0; i < cycles; i++) {
        char **f = argv + 2 + 4 * (i % n_fmus);
        int full = (i / n_fmus) % full_every == 0;
        n_full += full;
        int r = strcmp(f[3], "2") == 0 ? cycle2(f[0], f[1], f[2], full) : cycle3(f[0], f[1], f[2], full);
        if (r) return r;
    }
    printf("%d load/instantiate/free cycles over %d FMUs (%d with initialise/step/state), %d log messages\n",
           cycles, n_fmus, n_full, n_messages);
    return 0;
}
