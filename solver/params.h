/* params.h: the parameter table of `dem` (visible struct, one field per parameter) and its parser.
 *
 * Every parameter is one row of a table (params.c): name, type, unit, default (optionally per scene),
 * allowed range, the scenes that accept it, and a help line. The same table drives the command-line
 * parser, `--help`, `--describe` (YAML for the orchestrator, schema/dem-cli.md), the `params` file of a
 * run directory, and the validation: every value is checked against its range before anything runs, and
 * a bad value ends the program with status 2 and a message naming the parameter, the value and the range.
 *
 * Units: lengths in d, times in (d/g)^1/2, forces in m g, stiffness k_n in m g/d (Hookean) or m g/d^3/2
 * (Hertz), angles in degrees. */
#ifndef COHESIM_PARAMS_H
#define COHESIM_PARAMS_H
#include <stdint.h>
#include <stdio.h>

/* Exit status table (schema/dem-cli.md); the orchestrator classifies on it. */
enum {
    EXIT_OK = 0,
    /* I/O failure (disk full, write error) while writing a run directory file: the message names the
     * file and the system's reason; checkpoint.h5 holds the last complete checkpoint (or is absent) and no
     * summary.yaml was written. dem-cli.md has no status of its own for this: it is one of "other"
     * (crash: sweep retries from the checkpoint, up to max_attempts), which is what a full disk needs. */
    EXIT_IO = 1,
    EXIT_BADINPUT = 2,
    EXIT_UNSTABLE = 3,
    EXIT_STOPPED = 75, /* EX_TEMPFAIL: stopped by a signal after writing a checkpoint (resumable) */
};

/* Largest run accepted (grains, base included): ~250 bytes of state per grain plus the contact list. */
#define PARAMS_MAX_GRAINS 5e7

enum scene { SCENE_COLLISION, SCENE_INCLINE, SCENE_RAMP, SCENE_PILE, SCENE_COUNT };
enum model { MODEL_HOOKE_JKR, MODEL_HERTZ_DMT, MODEL_HOOKE_DMT_HYST, MODEL_COUNT };
/* ramp: how the pile is brought to rest before the upward ramp (scene_flow.h) */
enum prepare { PREPARE_SETTLE, PREPARE_FLOW, PREPARE_COUNT };

struct params {
    int scene;  /* enum scene */
    int model;  /* enum model */
    double Nc;  /* pull-off (adhesion) force N_c, m g */
    double kn;  /* normal stiffness */
    double Q;   /* quality factor Q = sqrt(k_n/m)/gamma_n (m = mean mass = 1) */
    double mu;  /* interparticle friction coefficient mu_p */
    double theta;          /* inclination, degrees */
    double polydispersity; /* diameters uniform in [1-p, 1+p] d */
    double Lx, Ly, H;      /* box footprint and pile height (d) */
    double base_thickness; /* rough base thickness (d) */
    double dt_factor;      /* n in dt = t_c/n, t_c of the lightest pair */
    double dt;             /* explicit time step (0: from dt_factor); refused beyond the stability bound */
    double skin;           /* Verlet-list skin (d) */
    double t_max;          /* simulated time limit */
    int64_t seed;
    int64_t threads;
    double overlap_limit;     /* largest overlap allowed, as a fraction of the smaller diameter */
    double checkpoint_every;  /* simulated time between checkpoints */
    double checkpoint_wall;   /* wall seconds between checkpoints */
    double snapshot_every;    /* simulated time between ParaView snapshots (0: none) */
    /* collision */
    double v, d1, d2, b;
    /* incline / ramp / pile */
    double theta0;      /* collapse angle of the incline start (deg) */
    double t_collapse;  /* duration of the collapse stage */
    double window;      /* steady-state window length */
    double steady_tol;  /* relative tolerance on window-averaged KE and base traction */
    double t_avg;       /* averaging time once steady */
    double sample_every;/* time between coarse-graining snapshots */
    double cg_width;    /* coarse-graining kernel width c */
    double dtheta;      /* ramp step (deg) */
    double ke_threshold;/* ramp: flow-start threshold on KE per grain (m g d) */
    double ke_rest;     /* pile: at rest below this KE per grain (m g d) for 4 samples */
    double t_step;      /* ramp: minimum hold time per step (up; and down with prepare = flow) */
    double theta_fast;  /* ramp: below this angle (deg) the holds upward last t_step/10 and are never
                           extended: a quick climb from the settling angle (0: none) */
    int prepare;        /* ramp: enum prepare */
    double theta_flow;  /* ramp, prepare = flow: angle of the preparatory flow (deg) */
    double t_flow;      /* ramp, prepare = flow: duration of the preparatory flow */
    double dtheta_down; /* ramp, prepare = flow: lowering step (deg) */
};

/* Parse argv (after the scene word) into p (defaults first). On error returns EXIT_BADINPUT with a
 * message in *cause (caller frees). Flags --help/--describe/--check are not parameters: they are
 * reported through *mode ('h', 'd', 'c' or 0). out_dir receives --out (NULL if absent). */
int params_parse(struct params *p, int scene, int argc, char **argv, char *mode, char **out_dir,
                 char **cause);
void params_defaults(struct params *p, int scene);
/* Check every value against its range; returns EXIT_BADINPUT with a message on the first violation. */
int params_validate(const struct params *p, char **cause);
void params_write(const struct params *p, FILE *f);      /* `key: value` lines, all of the scene's */
void params_describe(int scene, FILE *f);                 /* YAML table per schema/dem-cli.md */
void params_help(int scene, FILE *f);
int params_scene_from_name(const char *name);             /* -1 if unknown */
const char *params_scene_name(int scene);
const char *params_model_name(int model);
const char *params_prepare_name(int prepare);             /* "settle", "flow"; "?" if out of range */

/* Visit every parameter of the scene as (name, value as double, type) for result attributes. */
typedef void (*params_visit_fn)(void *ctx, const char *name, const char *unit, double value,
                                const char *text);
void params_visit(const struct params *p, params_visit_fn fn, void *ctx);
/* Set one parameter from its text (used by `dem resume ... --t-max T`). */
int params_set(struct params *p, const char *name, const char *text, char **cause);

#endif
