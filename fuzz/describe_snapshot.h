/* describe_snapshot.h: `dem SCENE --describe` for every scene, fixed for fuzz_campaign.c.
 * Written by `bash fuzz/run.sh snapshot DEM` from: dem 0.1.0 (git e6c0cc1-dirty; cc (Debian 12.2.0-14+deb12u1) 12.2.0; -O3 -march=native ). */
#ifndef FUZZ_DESCRIBE_SNAPSHOT_H
#define FUZZ_DESCRIBE_SNAPSHOT_H
#define DESCRIBE_COLLISION \
    "scene: collision\n" \
    "dem_version: \"0.1.0\"\n" \
    "params:\n" \
    "  - name: model\n" \
    "    type: choice\n" \
    "    unit: \"-\"\n" \
    "    default: hooke_jkr\n" \
    "    choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]\n" \
    "    help: \"contact law: hooke_jkr | hertz_dmt | hooke_dmt_hyst\"\n" \
    "  - name: Nc\n" \
    "    type: double\n" \
    "    unit: \"m g\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000\n" \
    "    help: \"pull-off (adhesion) force N_c\"\n" \
    "  - name: kn\n" \
    "    type: double\n" \
    "    unit: \"m g/d\"\n" \
    "    default: 200000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000000\n" \
    "    help: \"normal stiffness k_n (m g/d^3/2 for hertz_dmt)\"\n" \
    "  - name: Q\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 8.6999999999999993\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: .inf\n" \
    "    help: \"quality factor Q = sqrt(k_n/m)/gamma_n (inf: no damping)\"\n" \
    "  - name: mu\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    max: 100\n" \
    "    help: \"interparticle friction coefficient mu_p\"\n" \
    "  - name: dt-factor\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 50\n" \
    "    min: 10\n" \
    "    max: 1000000\n" \
    "    help: \"n in dt = t_c/n, t_c the collision time of the lightest pair\"\n" \
    "  - name: dt\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1\n" \
    "    help: \"explicit time step (0: t_c/dt-factor); refused beyond the stability bound\"\n" \
    "  - name: skin\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 2\n" \
    "    help: \"Verlet neighbour-list skin\"\n" \
    "  - name: t-max\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 2\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time limit\"\n" \
    "  - name: seed\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 0\n" \
    "    max: 9000000000000000\n" \
    "    help: \"random seed\"\n" \
    "  - name: threads\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 1\n" \
    "    max: 1024\n" \
    "    help: \"threads within the run\"\n" \
    "  - name: overlap-limit\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 0.5\n" \
    "    help: \"largest overlap allowed, fraction of the smaller diameter (beyond: exit 3)\"\n" \
    "  - name: checkpoint-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between checkpoints\"\n" \
    "  - name: checkpoint-wall\n" \
    "    type: double\n" \
    "    unit: \"s\"\n" \
    "    default: 600\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"wall-clock seconds between checkpoints\"\n" \
    "  - name: snapshot-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between ParaView snapshots (0: none)\"\n" \
    "  - name: v\n" \
    "    type: double\n" \
    "    unit: \"(g d)^1/2\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 10000\n" \
    "    help: \"relative normal impact speed\"\n" \
    "  - name: d1\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 1\n" \
    "    min: 0.050000000000000003\n" \
    "    max: 20\n" \
    "    help: \"diameter of grain 1\"\n" \
    "  - name: d2\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 1\n" \
    "    min: 0.050000000000000003\n" \
    "    max: 20\n" \
    "    help: \"diameter of grain 2\"\n" \
    "  - name: b\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 40\n" \
    "    help: \"impact parameter (0: head-on)\"\n" \
    ""
#define DESCRIBE_INCLINE \
    "scene: incline\n" \
    "dem_version: \"0.1.0\"\n" \
    "params:\n" \
    "  - name: model\n" \
    "    type: choice\n" \
    "    unit: \"-\"\n" \
    "    default: hooke_jkr\n" \
    "    choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]\n" \
    "    help: \"contact law: hooke_jkr | hertz_dmt | hooke_dmt_hyst\"\n" \
    "  - name: Nc\n" \
    "    type: double\n" \
    "    unit: \"m g\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000\n" \
    "    help: \"pull-off (adhesion) force N_c\"\n" \
    "  - name: kn\n" \
    "    type: double\n" \
    "    unit: \"m g/d\"\n" \
    "    default: 200000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000000\n" \
    "    help: \"normal stiffness k_n (m g/d^3/2 for hertz_dmt)\"\n" \
    "  - name: Q\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 8.6999999999999993\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: .inf\n" \
    "    help: \"quality factor Q = sqrt(k_n/m)/gamma_n (inf: no damping)\"\n" \
    "  - name: mu\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    max: 100\n" \
    "    help: \"interparticle friction coefficient mu_p\"\n" \
    "  - name: theta\n" \
    "    type: double\n" \
    "    unit: \"deg\"\n" \
    "    default: 29\n" \
    "    min: 0\n" \
    "    max: 89.989999999999995\n" \
    "    help: \"inclination of the base (below 90)\"\n" \
    "  - name: polydispersity\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.20000000000000001\n" \
    "    min: 0\n" \
    "    max: 0.5\n" \
    "    help: \"diameters uniform in [1-p, 1+p] d\"\n" \
    "  - name: Lx\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box length along x (downslope)\"\n" \
    "  - name: Ly\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box width along y\"\n" \
    "  - name: H\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 0.5\n" \
    "    max: 10000\n" \
    "    help: \"pile height (grain volume / (phi_0 Lx Ly))\"\n" \
    "  - name: base-thickness\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 1.8\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 20\n" \
    "    help: \"thickness of the rough base of frozen grains\"\n" \
    "  - name: dt-factor\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 50\n" \
    "    min: 10\n" \
    "    max: 1000000\n" \
    "    help: \"n in dt = t_c/n, t_c the collision time of the lightest pair\"\n" \
    "  - name: dt\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1\n" \
    "    help: \"explicit time step (0: t_c/dt-factor); refused beyond the stability bound\"\n" \
    "  - name: skin\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 2\n" \
    "    help: \"Verlet neighbour-list skin\"\n" \
    "  - name: t-max\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 3000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time limit\"\n" \
    "  - name: seed\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 0\n" \
    "    max: 9000000000000000\n" \
    "    help: \"random seed\"\n" \
    "  - name: threads\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 1\n" \
    "    max: 1024\n" \
    "    help: \"threads within the run\"\n" \
    "  - name: overlap-limit\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 0.5\n" \
    "    help: \"largest overlap allowed, fraction of the smaller diameter (beyond: exit 3)\"\n" \
    "  - name: checkpoint-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between checkpoints\"\n" \
    "  - name: checkpoint-wall\n" \
    "    type: double\n" \
    "    unit: \"s\"\n" \
    "    default: 600\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"wall-clock seconds between checkpoints\"\n" \
    "  - name: snapshot-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between ParaView snapshots (0: none)\"\n" \
    "  - name: theta0\n" \
    "    type: double\n" \
    "    unit: \"deg\"\n" \
    "    default: 45\n" \
    "    min: 0\n" \
    "    max: 89.989999999999995\n" \
    "    help: \"angle of the initial collapse stage\"\n" \
    "  - name: t-collapse\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 10\n" \
    "    min: 0\n" \
    "    max: 1000000\n" \
    "    help: \"duration of the collapse stage at theta0\"\n" \
    "  - name: window\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"length of a steady-state window\"\n" \
    "  - name: steady-tol\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.02\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1\n" \
    "    help: \"relative tolerance of the steady-state test\"\n" \
    "  - name: t-avg\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 200\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"averaging time once steady\"\n" \
    "  - name: sample-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"time between coarse-graining snapshots\"\n" \
    "  - name: cg-width\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 10\n" \
    "    help: \"coarse-graining kernel width c\"\n" \
    ""
#define DESCRIBE_RAMP \
    "scene: ramp\n" \
    "dem_version: \"0.1.0\"\n" \
    "params:\n" \
    "  - name: model\n" \
    "    type: choice\n" \
    "    unit: \"-\"\n" \
    "    default: hooke_jkr\n" \
    "    choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]\n" \
    "    help: \"contact law: hooke_jkr | hertz_dmt | hooke_dmt_hyst\"\n" \
    "  - name: Nc\n" \
    "    type: double\n" \
    "    unit: \"m g\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000\n" \
    "    help: \"pull-off (adhesion) force N_c\"\n" \
    "  - name: kn\n" \
    "    type: double\n" \
    "    unit: \"m g/d\"\n" \
    "    default: 200000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000000\n" \
    "    help: \"normal stiffness k_n (m g/d^3/2 for hertz_dmt)\"\n" \
    "  - name: Q\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 8.6999999999999993\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: .inf\n" \
    "    help: \"quality factor Q = sqrt(k_n/m)/gamma_n (inf: no damping)\"\n" \
    "  - name: mu\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    max: 100\n" \
    "    help: \"interparticle friction coefficient mu_p\"\n" \
    "  - name: theta\n" \
    "    type: double\n" \
    "    unit: \"deg\"\n" \
    "    default: 15\n" \
    "    min: 0\n" \
    "    max: 89.989999999999995\n" \
    "    help: \"inclination of the base (below 90)\"\n" \
    "  - name: polydispersity\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.20000000000000001\n" \
    "    min: 0\n" \
    "    max: 0.5\n" \
    "    help: \"diameters uniform in [1-p, 1+p] d\"\n" \
    "  - name: Lx\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box length along x (downslope)\"\n" \
    "  - name: Ly\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box width along y\"\n" \
    "  - name: H\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 0.5\n" \
    "    max: 10000\n" \
    "    help: \"pile height (grain volume / (phi_0 Lx Ly))\"\n" \
    "  - name: base-thickness\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 1.8\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 20\n" \
    "    help: \"thickness of the rough base of frozen grains\"\n" \
    "  - name: dt-factor\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 50\n" \
    "    min: 10\n" \
    "    max: 1000000\n" \
    "    help: \"n in dt = t_c/n, t_c the collision time of the lightest pair\"\n" \
    "  - name: dt\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1\n" \
    "    help: \"explicit time step (0: t_c/dt-factor); refused beyond the stability bound\"\n" \
    "  - name: skin\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 2\n" \
    "    help: \"Verlet neighbour-list skin\"\n" \
    "  - name: t-max\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 20000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time limit\"\n" \
    "  - name: seed\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 0\n" \
    "    max: 9000000000000000\n" \
    "    help: \"random seed\"\n" \
    "  - name: threads\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 1\n" \
    "    max: 1024\n" \
    "    help: \"threads within the run\"\n" \
    "  - name: overlap-limit\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 0.5\n" \
    "    help: \"largest overlap allowed, fraction of the smaller diameter (beyond: exit 3)\"\n" \
    "  - name: checkpoint-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between checkpoints\"\n" \
    "  - name: checkpoint-wall\n" \
    "    type: double\n" \
    "    unit: \"s\"\n" \
    "    default: 600\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"wall-clock seconds between checkpoints\"\n" \
    "  - name: snapshot-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between ParaView snapshots (0: none)\"\n" \
    "  - name: window\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"length of a steady-state window\"\n" \
    "  - name: steady-tol\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.02\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1\n" \
    "    help: \"relative tolerance of the steady-state test\"\n" \
    "  - name: sample-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"time between coarse-graining snapshots\"\n" \
    "  - name: cg-width\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 10\n" \
    "    help: \"coarse-graining kernel width c\"\n" \
    "  - name: dtheta\n" \
    "    type: double\n" \
    "    unit: \"deg\"\n" \
    "    default: 0.20000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 10\n" \
    "    help: \"ramp step of theta\"\n" \
    "  - name: ke-threshold\n" \
    "    type: double\n" \
    "    unit: \"m g d\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"ramp: flow starts when the kinetic energy per grain exceeds this\"\n" \
    "  - name: t-step\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 20\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"ramp: minimum hold per step\"\n" \
    ""
#define DESCRIBE_PILE \
    "scene: pile\n" \
    "dem_version: \"0.1.0\"\n" \
    "params:\n" \
    "  - name: model\n" \
    "    type: choice\n" \
    "    unit: \"-\"\n" \
    "    default: hooke_jkr\n" \
    "    choices: [hooke_jkr, hertz_dmt, hooke_dmt_hyst]\n" \
    "    help: \"contact law: hooke_jkr | hertz_dmt | hooke_dmt_hyst\"\n" \
    "  - name: Nc\n" \
    "    type: double\n" \
    "    unit: \"m g\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000\n" \
    "    help: \"pull-off (adhesion) force N_c\"\n" \
    "  - name: kn\n" \
    "    type: double\n" \
    "    unit: \"m g/d\"\n" \
    "    default: 200000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000000\n" \
    "    help: \"normal stiffness k_n (m g/d^3/2 for hertz_dmt)\"\n" \
    "  - name: Q\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 8.6999999999999993\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: .inf\n" \
    "    help: \"quality factor Q = sqrt(k_n/m)/gamma_n (inf: no damping)\"\n" \
    "  - name: mu\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    max: 100\n" \
    "    help: \"interparticle friction coefficient mu_p\"\n" \
    "  - name: polydispersity\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.20000000000000001\n" \
    "    min: 0\n" \
    "    max: 0.5\n" \
    "    help: \"diameters uniform in [1-p, 1+p] d\"\n" \
    "  - name: Lx\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box length along x (downslope)\"\n" \
    "  - name: Ly\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 4.5\n" \
    "    max: 10000\n" \
    "    help: \"periodic box width along y\"\n" \
    "  - name: H\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 20\n" \
    "    min: 0.5\n" \
    "    max: 10000\n" \
    "    help: \"pile height (grain volume / (phi_0 Lx Ly))\"\n" \
    "  - name: base-thickness\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 1.8\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 20\n" \
    "    help: \"thickness of the rough base of frozen grains\"\n" \
    "  - name: dt-factor\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 50\n" \
    "    min: 10\n" \
    "    max: 1000000\n" \
    "    help: \"n in dt = t_c/n, t_c the collision time of the lightest pair\"\n" \
    "  - name: dt\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1\n" \
    "    help: \"explicit time step (0: t_c/dt-factor); refused beyond the stability bound\"\n" \
    "  - name: skin\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 2\n" \
    "    help: \"Verlet neighbour-list skin\"\n" \
    "  - name: t-max\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 1000\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time limit\"\n" \
    "  - name: seed\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 0\n" \
    "    max: 9000000000000000\n" \
    "    help: \"random seed\"\n" \
    "  - name: threads\n" \
    "    type: int\n" \
    "    unit: \"-\"\n" \
    "    default: 1\n" \
    "    min: 1\n" \
    "    max: 1024\n" \
    "    help: \"threads within the run\"\n" \
    "  - name: overlap-limit\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 0.5\n" \
    "    help: \"largest overlap allowed, fraction of the smaller diameter (beyond: exit 3)\"\n" \
    "  - name: checkpoint-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between checkpoints\"\n" \
    "  - name: checkpoint-wall\n" \
    "    type: double\n" \
    "    unit: \"s\"\n" \
    "    default: 600\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"wall-clock seconds between checkpoints\"\n" \
    "  - name: snapshot-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0\n" \
    "    min: 0\n" \
    "    max: 1000000000\n" \
    "    help: \"simulated time between ParaView snapshots (0: none)\"\n" \
    "  - name: window\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"length of a steady-state window\"\n" \
    "  - name: steady-tol\n" \
    "    type: double\n" \
    "    unit: \"-\"\n" \
    "    default: 0.02\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1\n" \
    "    help: \"relative tolerance of the steady-state test\"\n" \
    "  - name: t-avg\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 50\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000000\n" \
    "    help: \"averaging time once steady\"\n" \
    "  - name: sample-every\n" \
    "    type: double\n" \
    "    unit: \"(d/g)^1/2\"\n" \
    "    default: 0.10000000000000001\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 1000000\n" \
    "    help: \"time between coarse-graining snapshots\"\n" \
    "  - name: cg-width\n" \
    "    type: double\n" \
    "    unit: \"d\"\n" \
    "    default: 0.5\n" \
    "    min: 0\n" \
    "    min_exclusive: true\n" \
    "    max: 10\n" \
    "    help: \"coarse-graining kernel width c\"\n" \
    ""
#endif
