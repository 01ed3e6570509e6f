/* jobclock.h: how long a job attempt has run, for its wall-clock limit, measured so that a jump of the system
 * clock (NTP step, a suspended VM, a wrong RTC after boot, date -s) neither kills a healthy job nor lets a
 * hung one live forever. Value type (no handle, no state outside it).
 *
 * Method: elapsed = base + (monotonic now - monotonic at the moment this process took charge), where base
 * is 0 for an attempt this process launched, and for one it adopted (left running by a dead runner) the
 * wall-clock time already spent at adoption, now_wall - started_wall, clamped to >= 0 (a start time in the
 * future, as after a backward jump or from a host whose clock runs ahead, counts as just started). Only
 * that one subtraction sees wall time; from then on CLOCK_MONOTONIC alone advances it. A forward jump
 * before an adoption still makes an adopted attempt look older than it is: the start time recorded in wall
 * time by the shim (and, across hosts, by another machine) is all there is to go on.
 *
 * Clocks are injected: every function takes a struct jobclock_src; jobclock_system is the real pair
 * (now_wall: CLOCK_REALTIME, now_mono: CLOCK_MONOTONIC, seconds). Tests pass their own functions to
 * simulate jumps; the runner takes its source from runner_opts.clock (NULL: jobclock_system). */
#ifndef SWEEP_JOBCLOCK_H
#define SWEEP_JOBCLOCK_H

struct jobclock_src {
    double (*wall)(void); /* seconds since the epoch; may jump */
    double (*mono)(void); /* seconds since an arbitrary origin; never jumps, never goes back */
};
extern const struct jobclock_src jobclock_system;

struct jobclock {
    double base;  /* seconds already run when this process took charge (>= 0) */
    double mono0; /* the monotonic clock at that moment */
};

/* jobclock_launched: an attempt launched now by this process. */
void jobclock_launched(struct jobclock *c, const struct jobclock_src *src);
/* jobclock_adopted: an attempt that started at wall time started_wall (from its shim's start record or
 * the attempts row); a value that is not finite or <= 0 (unknown) counts as now. */
void jobclock_adopted(struct jobclock *c, double started_wall, const struct jobclock_src *src);
/* jobclock_elapsed: seconds the attempt has run (>= 0). */
double jobclock_elapsed(const struct jobclock *c, const struct jobclock_src *src);
#endif
