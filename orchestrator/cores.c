/* cores.c: see cores.h. */
#include "cores.h"

#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

int cores_from_cpu_max(const char *line)
{
    char quota[64];
    double period = 0;
    if (sscanf(line, "%63s %lf", quota, &period) < 1) return 0;
    if (!strcmp(quota, "max")) return 0;
    double q = atof(quota);
    if (period <= 0) period = 100000;
    if (q <= 0) return 0;
    int n = (int)ceil(q / period - 1e-9);
    return n < 1 ? 1 : n;
}

int cores_from_slurm_list(const char *s)
{
    if (!s || !*s) return 0;
    char *end;
    long n = strtol(s, &end, 10);
    if (end == s || n <= 0) return 0;
    return (int)n;
}

static int read_line(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    int ok = fgets(buf, (int)n, f) != NULL;
    fclose(f);
    return ok ? 0 : -1;
}

/* smallest quota along the cgroup path and its ancestors; 0 when none */
static int cgroup_quota(const char *root, const char *proc_cgroup)
{
    FILE *f = fopen(proc_cgroup, "r");
    if (!f) return 0;
    char line[1024];
    int best = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        char *c1 = strchr(line, ':');
        if (!c1) continue;
        char *c2 = strchr(c1 + 1, ':');
        if (!c2) continue;
        *c1 = *c2 = '\0';
        const char *ctrl = c1 + 1, *path = c2 + 1;
        int v2 = !strcmp(line, "0") && !*ctrl;
        char *ctrl_dir = NULL;
        if (!v2) {
            /* v1: the hierarchy holding the cpu controller: "cpu,cpuacct" or "cpu" */
            char *copy = xstrdup(ctrl);
            int has_cpu = 0;
            for (char *t = strtok(copy, ","); t; t = strtok(NULL, ","))
                if (!strcmp(t, "cpu")) has_cpu = 1;
            free(copy);
            if (!has_cpu) continue;
            ctrl_dir = xasprintf("%s/%s", root, ctrl);
        }
        char *p = xstrdup(path);
        for (;;) {
            char buf[256];
            int n = 0;
            if (v2) {
                char *file = xasprintf("%s%s/cpu.max", root, p);
                if (read_line(file, buf, sizeof buf) == 0) n = cores_from_cpu_max(buf);
                free(file);
            } else {
                char *fq = xasprintf("%s%s/cpu.cfs_quota_us", ctrl_dir, p);
                char *fp = xasprintf("%s%s/cpu.cfs_period_us", ctrl_dir, p);
                char q[64], per[64];
                if (read_line(fq, q, sizeof q) == 0 && read_line(fp, per, sizeof per) == 0 && atol(q) > 0) {
                    char l[160];
                    snprintf(l, sizeof l, "%ld %ld", atol(q), atol(per));
                    n = cores_from_cpu_max(l);
                }
                free(fq);
                free(fp);
            }
            if (n > 0 && (best == 0 || n < best)) best = n;
            if (!*p) break; /* the hierarchy's root was just checked */
            char *slash = strrchr(p, '/');
            if (!slash) break;
            *slash = '\0'; /* the parent; "" stands for the root */
        }
        free(p);
        free(ctrl_dir);
    }
    fclose(f);
    return best;
}

void cores_detect(const char *cgroup_root, const char *proc_cgroup, struct cores_info *o)
{
    memset(o, 0, sizeof *o);
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) o->affinity = CPU_COUNT(&set);
    o->cgroup = cgroup_quota(cgroup_root, proc_cgroup);
    const char *s = getenv("SLURM_CPUS_PER_TASK");
    if (s && atoi(s) > 0)
        o->slurm = atoi(s);
    else if ((s = getenv("SLURM_CPUS_ON_NODE")) && atoi(s) > 0)
        o->slurm = atoi(s);
    else if ((s = getenv("SLURM_JOB_CPUS_PER_NODE")))
        o->slurm = cores_from_slurm_list(s);
    int n = o->affinity > 0 ? o->affinity : 1;
    if (o->cgroup > 0 && o->cgroup < n) n = o->cgroup;
    if (o->slurm > 0 && o->slurm < n) n = o->slurm;
    o->cores = n;
    snprintf(o->why, sizeof o->why, "affinity %d, cgroup quota %s%d, SLURM %s%d -> %d", o->affinity,
             o->cgroup ? "" : "none/", o->cgroup, o->slurm ? "" : "none/", o->slurm, n);
}
