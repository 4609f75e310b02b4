/* A foreign controller FMU (FMI 2.0 co-simulation) with the adapter's I/O contract: a PD
 * hover controller in C, sharing no code with the mixing adaptive controller. The tests
 * compile it with `cc -shared -fPIC` and zip it with modelDescription.xml into an .fmu.
 *
 * Variants (-D): FAULT_NAN (u1 is NaN), FAULT_ERROR and FAULT_FATAL (fmi2DoStep returns
 * fmi2Error or fmi2Fatal with a logged message), FAULT_PENDING (fmi2DoStep returns fmi2Pending,
 * which a synchronous step never may), FAULT_SLOW (fmi2DoStep computes for SLOW_NS,
 * 20 ms, of the thread's CPU time); each from step FAULT_AFTER on.
 *
 * Value references: 1..20 the contract's inputs, 21..24 u1..u4, 25 saturated, 26.. the
 * parameters. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#ifndef SLOW_NS
#define SLOW_NS 20e6
#endif
#ifndef FAULT_AFTER
#define FAULT_AFTER 4000
#endif

enum { N_IN = 20, VR_U1 = 21, VR_SAT = 25, VR_HOVER = 26, VR_KP_Z, VR_KD_Z, VR_KP_ATT, VR_KD_ATT,
       VR_PWM_MAX, VR_LAST };

typedef struct {
    fmi2CallbackFunctions cb;
    char name[64];
    double in[N_IN + 1];
    double u[4];
    int saturated;
    double p[VR_LAST];
    long steps;
} Pd;

static void say(Pd *c, fmi2Status s, const char *msg) {
    if (c->cb.logger) c->cb.logger(c->cb.componentEnvironment, c->name, s, "error", "%s", msg);
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) {
    (void)c; (void)on; (void)n; (void)cat;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String resources, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean logging) {
    (void)guid; (void)resources; (void)visible; (void)logging;
    if (type != fmi2CoSimulation) return NULL;
    Pd *c = calloc(1, sizeof(Pd));
    if (!c) return NULL;
    if (cb) c->cb = *cb;
    strncpy(c->name, name ? name : "pd", sizeof c->name - 1);
    c->p[VR_HOVER] = 0.5;
    c->p[VR_KP_Z] = 0.01;
    c->p[VR_KD_Z] = 0.008;
    c->p[VR_KP_ATT] = 0.01;
    c->p[VR_KD_ATT] = 0.004;
    c->p[VR_PWM_MAX] = 1.0;
    return c;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_on, fmi2Real tol,
                                      fmi2Real start, fmi2Boolean stop_on, fmi2Real stop) {
    (void)c; (void)tol_on; (void)tol; (void)start; (void)stop_on; (void)stop;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { ((Pd *)c)->steps = 0; return fmi2OK; }

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Pd *d = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= 1 && vr[i] <= N_IN) d->in[vr[i]] = v[i];
        else if (vr[i] >= VR_HOVER && vr[i] < VR_LAST) {
            if (!(v[i] >= 0.0 && v[i] <= 10.0)) {
                say(d, fmi2Error, "a PD parameter must be in [0, 10]");
                return fmi2Error;
            }
            d->p[vr[i]] = v[i];
        } else {
            say(d, fmi2Error, "no such Real variable to set");
            return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Pd *d = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= 1 && vr[i] <= N_IN) v[i] = d->in[vr[i]];
        else if (vr[i] >= VR_U1 && vr[i] < VR_U1 + 4) v[i] = d->u[vr[i] - VR_U1];
        else if (vr[i] >= VR_HOVER && vr[i] < VR_LAST) v[i] = d->p[vr[i]];
        else return fmi2Error;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Pd *d = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_SAT) return fmi2Error;
        v[i] = d->saturated;
    }
    return fmi2OK;
}

static double clamp(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    (void)t; (void)h; (void)no_set_prior;
    Pd *d = c;
    const double *m = d->in;
    /* 1..12: x y z vx vy vz theta phi psi theta_dot phi_dot psi_dot; 13..20: x_ref y_ref
     * z_ref psi_ref vx_ref vy_ref ax_ref ay_ref */
    double kp_z = d->p[VR_KP_Z], kd_z = d->p[VR_KD_Z];
    double kp = d->p[VR_KP_ATT], kd = d->p[VR_KD_ATT];
    double u_z = d->p[VR_HOVER] - kp_z * (m[3] - m[15]) - kd_z * m[6];
    double u_theta = -kp * m[7] - kd * m[10];
    double u_phi = -kp * m[8] - kd * m[11];
    double u_psi = -4.0 * kp * (m[9] - m[16]) - 5.0 * kd * m[12];
    double raw[4] = {u_theta + u_psi + u_z, -u_theta + u_psi + u_z, u_phi - u_psi + u_z,
                     -u_phi - u_psi + u_z};
    d->saturated = 0;
    for (int i = 0; i < 4; i++) {
        d->u[i] = clamp(raw[i], 0.0, d->p[VR_PWM_MAX]);
        if (d->u[i] != raw[i]) d->saturated = 1;
    }
    d->steps++;
    if (d->steps > FAULT_AFTER) {
#if defined(FAULT_NAN)
        d->u[0] = NAN;
#elif defined(FAULT_ERROR)
        say(d, fmi2Error, "pd_hover: the altitude loop diverged (test fault)");
        return fmi2Error;
#elif defined(FAULT_FATAL)
        say(d, fmi2Fatal, "pd_hover: the model is corrupted (test fault)");
        return fmi2Fatal;
#elif defined(FAULT_PENDING)
        return fmi2Pending;
#elif defined(FAULT_SLOW)
        struct timespec a, b;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
        do clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
        while ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec) < SLOW_NS);
#endif
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, int kind, fmi2Status *s) {
    (void)c; (void)kind; *s = fmi2OK;
    return fmi2OK;
}
