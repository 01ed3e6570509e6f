/* eta.h: when the unfinished jobs of a database (or of one campaign) will be done.
 *
 * Method. Each unfinished job is given a predicted wall time from the finished ones: the mean total wall time
 * (all its attempts but lost ones: a resumed job's attempts add up) of the done jobs of the same scene,
 * contact model and k_n; else the done jobs of the same scene and model scaled by (k_n / k_n')^1/2 (the
 * steps of a run grow as the inverse time step, t_c ~ (m/k_n)^1/2); else the done jobs of the same scene;
 * else the mean of all done jobs. Each done job's time is first scaled by H/H' when both jobs have a pile
 * height H (a job's grains, and the cost of its steps, grow with it: the ramps of one campaign span H = 10 to
 * 40 d). A running job has its prediction
 * less the time it has run left; once past that mean, the longest of those done jobs less its time (those
 * that ran to t-max bound it); past that too, a tenth of the prediction (it has outlived them all). A
 * running job whose log tells its progress (checkpoints since its attempt began, and its t-max) is also
 * bounded by the time it needs at its own pace to reach t-max, and past the mean of its class that bound
 * replaces the guesses (eta.c, progress_left). Then the
 * slots are filled as the runner fills them: the running jobs first, the pending ones in id order, each on
 * the slot that frees first; the ETA is when the last slot frees. The mean over all jobs that this replaces
 * was off by 2x for the paper campaigns, whose jobs at k_n = 2e6 run 3x longer than those at 2e5.
 * Predictions know nothing of a run that ends early (steady or arrested): they are means over the jobs that
 * did. The bound seconds_max asks instead how long each job takes to reach its t-max: at its own pace when
 * it is running and its log tells, else at the mean rate (wall seconds per simulated time) of the done jobs
 * it is predicted from, times its t-max; never below the prediction. */
#ifndef SWEEP_ETA_H
#define SWEEP_ETA_H
#include <stddef.h>

#include "db.h"

struct eta {
    double seconds;        /* < 0: unknown (no job done yet) */
    double seconds_max;    /* the same if every job ran to its t-max (>= seconds; a bound, not a guess) */
    long long left;        /* unfinished jobs in scope */
    long long basis;       /* done jobs the predictions come from */
    long long same_class;  /* unfinished jobs predicted from done jobs of their own scene, model and k_n */
};

/* format_duration: seconds as sweep prints durations and ETAs ("42s", "7m05s", "3h12m"; "?" when negative
 * or not finite) into buf of size n. */
void format_duration(double s, char *buf, size_t n);

/* eta_schedule: the time at which `slots` slots finish the running jobs (remaining seconds running[0..nr))
 * and then the pending ones (pending[0..np), in this order, each on the earliest free slot). Pure. */
double eta_schedule(const double *running, int nr, const double *pending, int np, int slots);

/* eta_estimate: the ETA of the unfinished jobs of campaign campaign_id (0: all) on `slots` slots at wall time
 * now. 0, or -1 with the message on the handle. */
int eta_estimate(struct db *db, long long campaign_id, int slots, double now, struct eta *out);
#endif
