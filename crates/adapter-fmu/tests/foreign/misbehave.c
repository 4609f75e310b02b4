/* The foreign PD controller (pd_hover.c, included whole) with a doStep that misbehaves in
 * ways no status can report, from step MISBEHAVE_AFTER on (4000: 2 s into a 2 kHz flight;
 * the 2000 timed steps before arming are on an instance of their own):
 *   MISBEHAVE_HANG   pause(): the step never returns and uses no CPU
 *   MISBEHAVE_SPIN   a busy loop that never ends
 *   MISBEHAVE_SEGV   a write through a null pointer (SIGSEGV)
 *   MISBEHAVE_ABORT  abort() (SIGABRT)
 *   MISBEHAVE_EXIT   exit(3)
 *   MISBEHAVE_SCRIBBLE  writes over its own heap (the instance and past it), then returns
 *   MISBEHAVE_NAP    sleeps 3 ms once (a host the machine holds up; no CPU used), then returns
 * Before misbehaving it writes one line to stderr, "pd_hover: misbehaving (...)", so a test
 * can tell the moment. */
#define fmi2DoStep pd_hover_do_step
#include "pd_hover.c"
#undef fmi2DoStep

#include <stdio.h>
#include <unistd.h>

#ifndef MISBEHAVE_AFTER
#define MISBEHAVE_AFTER 4000
#endif

static void announce(const char *what) {
    fprintf(stderr, "pd_hover: misbehaving (%s)\n", what);
    fflush(stderr);
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior) {
    fmi2Status s = pd_hover_do_step(c, t, h, no_set_prior);
    Pd *d = c;
    if (d->steps <= MISBEHAVE_AFTER) return s;
#if defined(MISBEHAVE_HANG)
    announce("pause");
    for (;;) pause();
#elif defined(MISBEHAVE_SPIN)
    announce("spin");
    for (volatile unsigned long i = 0;; i++) {
    }
#elif defined(MISBEHAVE_SEGV)
    announce("segv");
    *(volatile int *)0 = 1;
#elif defined(MISBEHAVE_ABORT)
    announce("abort");
    abort();
#elif defined(MISBEHAVE_EXIT)
    announce("exit");
    exit(3);
#elif defined(MISBEHAVE_NAP)
    if (d->steps == MISBEHAVE_AFTER + 1) {
        announce("nap");
        usleep(3000);
    }
#elif defined(MISBEHAVE_SCRIBBLE)
    if (d->steps == MISBEHAVE_AFTER + 1) announce("scribble");
    /* The instance's outputs and whatever the allocator keeps after it. */
    memset((char *)d, 0xff, sizeof *d + 256);
#endif
    return s;
}
