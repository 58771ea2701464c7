/* bench.c: times every emitted entry point as a C caller sees it, with no
 * FFI per call: the generated sources compiled into one program with it, or
 * included header-only (delta generate --c-inline) so that the compiler can
 * inline them. Built and run by benches/c_program.rs.
 *
 * Input on stdin: the 21 parameters (docs/model.md order), the number of states,
 * then per state the 18 mixed-form values x, xd, xdd, th, thd, thdd.
 * Arguments: passes per round, rounds. Output: per entry point
 *   <model> <form> <median ns per evaluation> <failed calls>
 * Every call's torques and status go into a volatile sink, so that no work
 * can be dropped as unused. */
/* clock_gettime: POSIX, beyond C99's library. */
#define _POSIX_C_SOURCE 199309L

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "delta_f.h"
#include "delta_fp.h"
#include "delta_s.h"

#define MAX_STATES 4096
#define MAX_ROUNDS 101

static delta_real st[MAX_STATES][18];
static int n_states;
static volatile double sink;
static int failed;

static delta_s_coeffs ks;
static delta_f_coeffs kf;
static delta_fp_coeffs kfp;

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static void consume(int status, const delta_real tau[3])
{
    failed += status != DELTA_OK;
    sink = sink + (double)status + (double)tau[0] + (double)tau[1] + (double)tau[2];
}

/* One pass over the states through one entry point, a function per entry
 * point: with the header-only form each is inlined into its own loop. */
#define MIXED_PASS(name, fn, k)                                                       \
    static void name(void)                                                            \
    {                                                                                 \
        int i;                                                                        \
        for (i = 0; i < n_states; i++) {                                              \
            const delta_real *v = st[i];                                              \
            delta_real tau[3] = {0, 0, 0};                                            \
            consume(fn(&k, v, v + 3, v + 6, v + 9, v + 12, v + 15, tau), tau);       \
        }                                                                             \
    }
#define HALF_PASS(name, fn, k, offset)                                                \
    static void name(void)                                                            \
    {                                                                                 \
        int i;                                                                        \
        for (i = 0; i < n_states; i++) {                                              \
            const delta_real *v = st[i] + (offset);                                   \
            delta_real tau[3] = {0, 0, 0};                                            \
            consume(fn(&k, v, v + 3, v + 6, tau, NULL), tau);                         \
        }                                                                             \
    }
MIXED_PASS(s_mixed, delta_s_tau_mixed, ks)
HALF_PASS(s_joint, delta_s_tau_joint, ks, 9)
HALF_PASS(s_cartesian, delta_s_tau_cartesian, ks, 0)
MIXED_PASS(f_mixed, delta_f_tau_mixed, kf)
HALF_PASS(f_joint, delta_f_tau_joint, kf, 9)
HALF_PASS(f_cartesian, delta_f_tau_cartesian, kf, 0)
MIXED_PASS(fp_mixed, delta_fp_tau_mixed, kfp)
HALF_PASS(fp_joint, delta_fp_tau_joint, kfp, 9)
HALF_PASS(fp_cartesian, delta_fp_tau_cartesian, kfp, 0)

/* Entry point `which`: model which / 3 (M_s, M_f, M_fp), form which % 3
 * (mixed, joint, Cartesian). */
static void (*const passes_of[9])(void) = {s_mixed, s_joint, s_cartesian, f_mixed,     f_joint,
                                           f_cartesian, fp_mixed, fp_joint, fp_cartesian};

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int read_real(delta_real *out)
{
    double v;
    if (scanf("%lf", &v) != 1) {
        return 0;
    }
    *out = (delta_real)v;
    return 1;
}

int main(int argc, char **argv)
{
    static const char *models[3] = {"M_s", "M_f", "M_fp"};
    static const char *forms[3] = {"mixed", "joint", "cartesian"};
    delta_real pv[21];
    delta_params p;
    double times[MAX_ROUNDS];
    int i, j, which, passes, rounds;
    passes = argc > 1 ? atoi(argv[1]) : 100;
    rounds = argc > 2 ? atoi(argv[2]) : 11;
    if (passes < 1 || rounds < 1 || rounds > MAX_ROUNDS) {
        fprintf(stderr, "bench: passes must be at least 1 and rounds 1 to %d\n", MAX_ROUNDS);
        return 2;
    }
    for (i = 0; i < 21; i++) {
        if (!read_real(&pv[i])) {
            return 2;
        }
    }
    p.r_f = pv[0]; p.r_e = pv[1]; p.l1 = pv[2]; p.l2 = pv[3]; p.a1 = pv[4];
    p.a2 = pv[5]; p.m0 = pv[6]; p.m1 = pv[7]; p.m2 = pv[8]; p.I1 = pv[9];
    p.I2 = pv[10]; p.I3 = pv[11]; p.kr = pv[12]; p.m_p = pv[13]; p.g = pv[14];
    p.fv1 = pv[15]; p.fv2 = pv[16]; p.fv3 = pv[17];
    p.fc1 = pv[18]; p.fc2 = pv[19]; p.fc3 = pv[20];
    if (scanf("%d", &n_states) != 1 || n_states < 1 || n_states > MAX_STATES) {
        return 2;
    }
    for (i = 0; i < n_states; i++) {
        for (j = 0; j < 18; j++) {
            if (!read_real(&st[i][j])) {
                return 2;
            }
        }
    }
    if (delta_s_prepare(&p, &ks) || delta_f_prepare(&p, &kf) || delta_fp_prepare(&p, &kfp)) {
        fprintf(stderr, "bench: prepare failed\n");
        return 2;
    }
    for (which = 0; which < 9; which++) {
        passes_of[which](); /* warm-up */
        failed = 0;
        for (j = 0; j < rounds; j++) {
            double t0 = now_ns();
            for (i = 0; i < passes; i++) {
                passes_of[which]();
            }
            times[j] = (now_ns() - t0) / ((double)passes * (double)n_states);
        }
        qsort(times, (size_t)rounds, sizeof times[0], cmp);
        printf("%s %s %.2f %d\n", models[which / 3], forms[which % 3], times[rounds / 2], failed);
    }
    return 0;
}
