/* A minimal FMI 3.0 co-simulation importer, built for the host and for aarch64 by
 * tests/python/test_fmi3_aarch64.py, which runs the aarch64 build under qemu-aarch64 on the
 * FMUs' aarch64-linux binaries and compares its output with the host build's on the
 * x86_64-linux binaries.
 *
 *   fmi3_step LIBRARY TOKEN STEP IN_VRS OUT_VRS N_OUT [VR=VALUE ...] < INPUTS
 *
 * IN_VRS and OUT_VRS are comma-separated value references of Float64 variables (OUT_VRS may
 * name arrays; N_OUT is the number of values they hold). VR=VALUE sets a Float64 scalar before
 * initialisation. Each line of INPUTS holds one value per input VR: they are set at t_k, the FMU
 * steps [t_k, t_k + STEP), and the line "t_{k+1} outputs..." is printed (%.17g). Any status
 * other than fmi3OK, or a message logged at warning or above, fails (exit status 1). */
#include <dlfcn.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *Instance;
typedef uint32_t VR;
typedef int Status;
typedef void (*Log)(void *, Status, const char *, const char *);
typedef Instance (*InstantiateCS)(const char *, const char *, const char *, bool, bool, bool, bool,
                                  const VR *, size_t, void *, Log, void *);
typedef Status (*EnterInit)(Instance, bool, double, double, bool, double);
typedef Status (*Plain)(Instance);
typedef Status (*GetF64)(Instance, const VR *, size_t, double *, size_t);
typedef Status (*SetF64)(Instance, const VR *, size_t, const double *, size_t);
typedef Status (*DoStep)(Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef void (*Free)(Instance);

static int logged_problem = 0;

static void log_message(void *env, Status status, const char *category, const char *message) {
    (void)env;
    if (status > 0) {
        fprintf(stderr, "FMU [%s, status %d]: %s\n", category, status, message);
        logged_problem = 1;
    }
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "%s: not exported\n", name);
        exit(1);
    }
    return f;
}

static size_t parse_vrs(const char *text, VR *out, size_t max) {
    size_t n = 0;
    char *copy = strdup(text), *save = NULL;
    for (char *tok = strtok_r(copy, ",", &save); tok && n < max; tok = strtok_r(NULL, ",", &save))
        out[n++] = (VR)strtoul(tok, NULL, 10);
    free(copy);
    return n;
}

static void check(Status s, const char *what) {
    if (s != 0 || logged_problem) {
        fprintf(stderr, "%s: status %d\n", what, s);
        exit(1);
    }
}

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: fmi3_step LIBRARY TOKEN STEP IN_VRS OUT_VRS N_OUT [VR=VALUE ...]\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 1;
    }
    double h = strtod(argv[3], NULL);
    VR in_vrs[64], out_vrs[64];
    size_t n_in = parse_vrs(argv[4], in_vrs, 64), n_out_vrs = parse_vrs(argv[5], out_vrs, 64);
    size_t n_out = (size_t)strtoul(argv[6], NULL, 10);
    double *in = calloc(n_in + 1, sizeof(double)), *out = calloc(n_out + 1, sizeof(double));

    Instance c = ((InstantiateCS)symbol(lib, "fmi3InstantiateCoSimulation"))(
        "aarch64-check", argv[2], NULL, false, false, false, false, NULL, 0, NULL, log_message, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        return 1;
    }
    SetF64 set = (SetF64)symbol(lib, "fmi3SetFloat64");
    GetF64 get = (GetF64)symbol(lib, "fmi3GetFloat64");
    DoStep step = (DoStep)symbol(lib, "fmi3DoStep");
    for (int i = 7; i < argc; i++) {
        VR vr = (VR)strtoul(argv[i], NULL, 10);
        const char *eq = strchr(argv[i], '=');
        double x = eq ? strtod(eq + 1, NULL) : 0.0;
        check(set(c, &vr, 1, &x, 1), argv[i]);
    }
    check(((EnterInit)symbol(lib, "fmi3EnterInitializationMode"))(c, false, 0.0, 0.0, false, 0.0),
          "fmi3EnterInitializationMode");
    check(((Plain)symbol(lib, "fmi3ExitInitializationMode"))(c), "fmi3ExitInitializationMode");
    double t = 0.0;
    for (unsigned long k = 0;; k++) {
        for (size_t i = 0; i < n_in; i++)
            if (scanf("%lf", &in[i]) != 1) goto done;
        t = (double)k * h;
        check(set(c, in_vrs, n_in, in, n_in), "fmi3SetFloat64");
        bool event = false, terminate = false, early = false;
        double last = 0.0;
        check(step(c, t, h, true, &event, &terminate, &early, &last), "fmi3DoStep");
        if (terminate || early) {
            fprintf(stderr, "fmi3DoStep: terminate %d, early return %d\n", terminate, early);
            return 1;
        }
        check(get(c, out_vrs, n_out_vrs, out, n_out), "fmi3GetFloat64");
        printf("%.17g", (double)(k + 1) * h);
        for (size_t i = 0; i < n_out; i++) printf(" %.17g", out[i]);
        printf("\n");
    }
done:
    check(((Plain)symbol(lib, "fmi3Terminate"))(c), "fmi3Terminate");
    ((Free)symbol(lib, "fmi3FreeInstance"))(c);
    return 0;
}
