# gen_chute.awk: writes the initial configuration of the cohesim chute benchmark as a
# LAMMPS data file (atom_style sphere). Pure awk (mawk or gawk), no input; run as
#
#   awk -v n=10000 -v L=20 -v seed=12345 -f gen_chute.awk > init.data
#
# Everything is in reduced units: d = 1 (mean diameter), g = 1, mean grain mass 1.
# The construction is deterministic and spelled out so that another engine can rebuild the
# same grains bit for bit (or simply read the file); docs/bench-lammps.md describes it too.
#
# Random numbers: Park-Miller "minimal standard" generator, s <- 16807 s mod (2^31 - 1),
# u = s / (2^31 - 1) in (0, 1). All intermediate products are integers below 2^53, so any
# awk (IEEE doubles) gives the same sequence. The seed must be in [1, 2^31 - 2].
#
# Grains: diameter D = 0.8 + 0.4 u (uniform on [0.8, 1.2], polydispersity p = 0.2), material
# density rho = 6 / (pi (1 + p^2)) for every grain, so that the mean mass
# E[rho pi D^3 / 6] = rho pi (1 + p^2) / 6 = 1 (E[D^3] = 1 + p^2 for this law).
#
# Box: [0, L) x [0, L) periodic, z from 0 to zhi (zhi = top lattice plane + 2, open top).
# L must be a multiple of the lattice spacing a = 1.25 (L = 10, 20, 40 are the standard ones).
#
# Base (atom type 2, frozen by the LAMMPS input): two square layers of spacing a = 1.25,
#   layer A at nodes (i a, j a, 0.6), layer B at ((i + 1/2) a, (j + 1/2) a, 1.2),
#   i, j = 0 .. L/a - 1, each centre jittered by uniform(-0.1, 0.1) in x, y and z
#   (x, y wrapped into [0, L)). Draw order per grain: D, then jx, jy, jz (each 2 u - 1, times 0.1).
#   Layers are written A first then B; within a layer j is the outer loop, i the inner.
#   Base grains may overlap each other (their interactions are excluded); they do not matter.
#   The base top (highest grain surface) is at most 1.2 + 0.1 + 0.6 = 1.9.
# Mobile grains (atom type 1): simple cubic lattice of spacing a = 1.25,
#   nodes ((i + 1/2) a, (j + 1/2) a, 2.6 + k a), k outer, j, i inner, filled until n grains;
#   spacing 1.25 > 1.2 = largest diameter so no two mobile grains overlap, and the lowest plane
#   (bottom of a 1.2 grain at 2.0) clears the base. Draw order per grain: D, then vx, vy, vz,
#   each 0.1 (2 u - 1) (uniform in [-0.1, 0.1] (g d)^1/2); angular velocities zero.
# Ids: base grains 1 .. nb, mobile grains nb + 1 .. nb + n, in the order above.

function rnd() {
    rng_s = (rng_s * 16807) % 2147483647
    return rng_s / 2147483647
}

function wrap(x) {
    if (x < 0) return x + L
    if (x >= L) return x - L
    return x
}

BEGIN {
    if (n == "") n = 10000
    if (L == "") L = 20
    if (seed == "") seed = 12345
    rng_s = seed + 0
    if (rng_s < 1 || rng_s > 2147483646) { print "gen_chute.awk: bad seed" > "/dev/stderr"; exit 2 }
    a = 1.25
    m = int(L / a + 0.5)
    if (m < 2 || (m * a - L) > 1e-9 || (L - m * a) > 1e-9) {
        print "gen_chute.awk: L must be a multiple of 1.25" > "/dev/stderr"; exit 2
    }
    p = 0.2
    pi = atan2(0, -1)
    rho = 6 / (pi * (1 + p * p))
    jit = 0.1
    vamp = 0.1
    z0 = 2.6

    nb = 0
    for (layer = 0; layer < 2; layer++) {
        off = (layer == 0) ? 0 : 0.5
        zc = (layer == 0) ? 0.6 : 1.2
        for (j = 0; j < m; j++) for (i = 0; i < m; i++) {
            nb++
            D[nb] = 0.8 + 0.4 * rnd()
            X[nb] = wrap((i + off) * a + jit * (2 * rnd() - 1))
            Y[nb] = wrap((j + off) * a + jit * (2 * rnd() - 1))
            Z[nb] = zc + jit * (2 * rnd() - 1)
        }
    }
    per = m * m
    zmax = 0
    for (q = 1; q <= n; q++) {
        k = int((q - 1) / per); r = (q - 1) % per
        j = int(r / m); i = r % m
        id = nb + q
        D[id] = 0.8 + 0.4 * rnd()
        X[id] = (i + 0.5) * a
        Y[id] = (j + 0.5) * a
        Z[id] = z0 + k * a
        VX[id] = vamp * (2 * rnd() - 1)
        VY[id] = vamp * (2 * rnd() - 1)
        VZ[id] = vamp * (2 * rnd() - 1)
        if (Z[id] > zmax) zmax = Z[id]
    }
    zhi = int(zmax + 2) + 0.0
    tot = nb + n

    printf "cohesim chute benchmark: n=%d mobile, %d base, L=%g, seed=%d (gen_chute.awk)\n\n", n, nb, L, seed
    printf "%d atoms\n2 atom types\n\n", tot
    printf "0 %.1f xlo xhi\n0 %.1f ylo yhi\n0 %.1f zlo zhi\n\n", L, L, zhi
    printf "Atoms # sphere\n\n"
    for (id = 1; id <= tot; id++)
        printf "%d %d %.15f %.15f %.15f %.15f %.15f\n", id, (id <= nb) ? 2 : 1, D[id], rho, X[id], Y[id], Z[id]
    printf "\nVelocities\n\n"
    for (id = 1; id <= tot; id++) {
        if (id <= nb) printf "%d 0 0 0 0 0 0\n", id
        else printf "%d %.15f %.15f %.15f 0 0 0\n", id, VX[id], VY[id], VZ[id]
    }
}
