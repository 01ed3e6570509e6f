/* contact.c: per-run set-up of the contact law and its scalar helpers; the pair loop is in force.c. */
#include "contact.h"

#include "params.h"

void contact_setup(struct contact_params *cp, int model, double kn, double Nc, double Q, double mu)
{
    cp->model = model;
    cp->kn = kn;
    cp->kt_ratio = 2.0 / 7.0;
    cp->Nc = Nc;
    cp->gamma_n = isinf(Q) ? 0.0 : sqrt(kn / 1.0) / Q; /* m = 1, the mean grain mass */
    cp->mu = mu;
    cp->sqrt_knNc = sqrt(kn * Nc);
}

double contact_normal_static(const struct contact_params *cp, double delta)
{
    if (delta <= 0) return 0.0;
    switch (cp->model) {
    case MODEL_HOOKE_JKR: return cp->kn * delta - 2.0 * cp->sqrt_knNc * sqrt(delta);
    case MODEL_HERTZ_DMT: return cp->kn * delta * sqrt(delta) - cp->Nc;
    default: return cp->kn * delta; /* hysteretic DMT: no attraction at rest */
    }
}

double contact_energy(const struct contact_params *cp, double delta)
{
    if (delta <= 0) return 0.0;
    switch (cp->model) {
    case MODEL_HOOKE_JKR: /* U = k delta^2/2 - (4/3) sqrt(k N_c) delta^3/2 (REFERENCE 2.1) */
        return 0.5 * cp->kn * delta * delta - (4.0 / 3.0) * cp->sqrt_knNc * delta * sqrt(delta);
    case MODEL_HERTZ_DMT: return 0.4 * cp->kn * delta * delta * sqrt(delta) - cp->Nc * delta;
    default: return 0.5 * cp->kn * delta * delta;
    }
}

double contact_delta_eq(const struct contact_params *cp)
{
    switch (cp->model) {
    case MODEL_HOOKE_JKR: return 4.0 * cp->Nc / cp->kn;
    case MODEL_HERTZ_DMT: return pow(cp->Nc / cp->kn, 2.0 / 3.0);
    default: return 0.0;
    }
}

double contact_time(const struct contact_params *cp, double meff)
{
    if (cp->model == MODEL_HERTZ_DMT) return 3.2145 * pow(meff / cp->kn, 0.4);
    double w2 = cp->kn / meff - 0.25 * cp->gamma_n * cp->gamma_n;
    return w2 > 0 ? M_PI / sqrt(w2) : INFINITY;
}

double contact_dt_stable(const struct contact_params *cp, double meff_min, double delta_max)
{
    double k = cp->kn;
    if (cp->model == MODEL_HERTZ_DMT) k = 1.5 * cp->kn * sqrt(delta_max); /* tangent stiffness */
    double w = sqrt(k / meff_min);
    double damp = cp->gamma_n * (cp->model == MODEL_HERTZ_DMT ? sqrt(delta_max) : 1.0);
    double z = damp / w;
    return CONTACT_DT_SAFETY * (2.0 / w) * (sqrt(1.0 + z * z) - z);
}
