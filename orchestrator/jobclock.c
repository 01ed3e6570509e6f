/* jobclock.c: see jobclock.h. */
#include "jobclock.h"

#include <math.h>

#include "xalloc.h"

const struct jobclock_src jobclock_system = {now_wall, now_mono};

void jobclock_launched(struct jobclock *c, const struct jobclock_src *src)
{
    c->base = 0;
    c->mono0 = src->mono();
}

void jobclock_adopted(struct jobclock *c, double started_wall, const struct jobclock_src *src)
{
    double spent = isfinite(started_wall) && started_wall > 0 ? src->wall() - started_wall : 0;
    c->base = spent > 0 ? spent : 0; /* also when the difference is NaN */
    c->mono0 = src->mono();
}

double jobclock_elapsed(const struct jobclock *c, const struct jobclock_src *src)
{
    double d = src->mono() - c->mono0;
    return c->base + (d > 0 ? d : 0);
}
