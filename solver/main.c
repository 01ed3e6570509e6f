/* main.c: the `dem` command line (contract: schema/dem-cli.md). Dispatches to a scene, writes the run
 * directory files, and maps failures to the exit status table of params.h. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "params.h"
#include "bench.h"
#include "run.h"
#include "util.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: dem SCENE --out RUN_DIR [--key value ...]   (SCENE: collision incline ramp pile)\n"
               "       dem resume RUN_DIR [--t-max T] [--threads N]\n"
               "       dem SCENE --help | --describe | --check [--key value ...]\n"
               "       dem --version | --help\n"
               "units: length d (mean diameter), time (d/g)^1/2, force m g (m: mean grain mass)\n"
               "exit status: 0 done, 1 I/O failure (e.g. disk full; the last checkpoint is intact), "
               "2 bad input, 3 numerical instability, 75 stopped by a signal (checkpoint written, "
               "resumable)\n");
}

int main(int argc, char **argv)
{
    /* a file-size limit (ulimit -f) must surface as a write error with a message, not kill the run */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return EXIT_BADINPUT;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("dem %s (git %s; %s; %s)\n", COHESIM_VERSION, COHESIM_GIT, COHESIM_CC, COHESIM_CFLAGS);
        return 0;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "resume") == 0) {
        if (argc < 3) {
            fprintf(stderr, "dem: resume needs a run directory\n");
            return EXIT_BADINPUT;
        }
        return run_resume(argv[2], argc - 3, argv + 3);
    }
    if (strcmp(argv[1], "bench") == 0) { /* incline parameters plus --lammps-data FILE; see bench.c */
        struct params p;
        char mode = 0, *out = NULL, *cause = NULL, *data = NULL;
        int k = 2, m = 2;
        for (; k < argc; k++) { /* take --lammps-data out before the parameter parser sees it */
            if (strcmp(argv[k], "--lammps-data") == 0 && k + 1 < argc) data = argv[++k];
            else argv[m++] = argv[k];
        }
        int rc = params_parse(&p, SCENE_INCLINE, m - 2, argv + 2, &mode, &out, &cause);
        if (mode == 'h') {
            printf("dem bench [incline parameters] [--lammps-data FILE]: time the standard chute (bench.c)\n");
            params_help(SCENE_INCLINE, stdout);
            return 0;
        }
        if (mode) {
            fprintf(stderr, "dem: bench is not a scene (no --describe or --check)\n");
            return EXIT_BADINPUT;
        }
        if (rc) {
            fprintf(stderr, "dem: %s\n", cause);
            return rc;
        }
        return bench_chute(&p, data);
    }
    int scene = params_scene_from_name(argv[1]);
    if (scene < 0) {
        fprintf(stderr, "dem: unknown scene '%s' (collision, incline, ramp, pile, or resume)\n", argv[1]);
        return EXIT_BADINPUT;
    }
    struct params p;
    char mode = 0, *out = NULL, *cause = NULL;
    int rc = params_parse(&p, scene, argc - 2, argv + 2, &mode, &out, &cause);
    if (mode == 'h') {
        params_help(scene, stdout);
        return 0;
    }
    if (mode == 'd') {
        params_describe(scene, stdout);
        return 0;
    }
    if (rc) {
        fprintf(stderr, "dem: %s\n", cause);
        free(cause);
        return rc;
    }
    if (mode == 'c') return 0;
    if (!out) {
        fprintf(stderr, "dem: --out RUN_DIR is required\n");
        return EXIT_BADINPUT;
    }
    return run_start(&p, out);
}
