/* cores.h: how many cores this process may use: the smallest of the CPU affinity mask
 * (sched_getaffinity), the cgroup CPU quota (v2 cpu.max, v1 cpu.cfs_quota_us / cpu.cfs_period_us, on
 * this process's cgroup and its ancestors, rounded up) and a SLURM allocation (SLURM_CPUS_PER_TASK, else
 * SLURM_CPUS_ON_NODE, else the first entry of SLURM_JOB_CPUS_PER_NODE). Service module without state. */
#ifndef SWEEP_CORES_H
#define SWEEP_CORES_H

struct cores_info {
    int affinity;  /* 0: unknown */
    int cgroup;    /* 0: no quota */
    int slurm;     /* 0: not in a SLURM allocation */
    int cores;     /* the result, >= 1 */
    char why[160]; /* "affinity 16, cgroup quota 4 -> 4" */
};

/* cores_detect: cgroup_root is normally "/sys/fs/cgroup" and proc_cgroup "/proc/self/cgroup" (tests point
 * them at fixtures). */
void cores_detect(const char *cgroup_root, const char *proc_cgroup, struct cores_info *out);
/* cores_from_cpu_max: the cores a cgroup v2 "cpu.max" line allows ("max 100000" -> 0 = unlimited). */
int cores_from_cpu_max(const char *line);
/* cores_from_slurm_list: "4(x2),2" -> 4 (this node's entry is the first); 0 when malformed. */
int cores_from_slurm_list(const char *s);
#endif
