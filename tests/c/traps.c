/* Every entry point of every model, called with the invalid-operation and
 * divide-by-zero exceptions trapping (as TwinCAT runs by default): on
 * hostile but legal input (unreachable and singular poses, z = 0, NaN, the
 * infinities, values up to 1e300) and on consistent states, and prepare on
 * hostile parameters. A trap kills the program with SIGFPE; otherwise it
 * prints how many calls returned each status and exits 0 if errno is
 * untouched. TRAP_ROBOT is the robot's parameters, in delta_params order.
 * Where arithmetic is in the type's own precision (FLT_EVAL_METHOD 0, as on
 * every SSE, NEON and VFP target), a signaling NaN is among the hostile
 * values too: x87 arithmetic traps on merely loading one, in any code. */
#define _GNU_SOURCE
#include <errno.h>
#include <fenv.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "delta_f.h"
#include "delta_fp.h"
#include "delta_s.h"

static uint64_t state = 0x9e3779b97f4a7c15u;

static uint64_t next(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
}

static double uniform(double lo, double hi)
{
    return lo + (hi - lo) * ((double)(next() >> 11) / 9007199254740992.0);
}

static const double hostile[] = {0.0, -0.0, 1e-300, -1e-12, 1.0, -3.0, 1e6, -1e8, 9.9e8, -2e9, 1e300, INFINITY, -INFINITY, NAN};

#define HOSTILE (sizeof hostile / sizeof hostile[0])

/* A signaling NaN of type delta_real, made from its bits (a conversion from
 * double would itself raise FE_INVALID). */
static delta_real signaling_nan(void)
{
    delta_real v;
    if (sizeof v == sizeof(uint32_t)) {
        const uint32_t bits = UINT32_C(0x7f800001);
        memcpy(&v, &bits, sizeof v);
    } else {
        const uint64_t bits = UINT64_C(0x7ff0000000000001);
        memcpy(&v, &bits, sizeof v);
    }
    return v;
}

/* Hostile value i: one of the table, or the signaling NaN after it (a quiet
 * one under x87, so that every build draws the same statuses). */
static delta_real hostile_value(size_t i)
{
    if (i == HOSTILE) {
#if FLT_EVAL_METHOD == 0
        return signaling_nan();
#else
        return (delta_real)NAN;
#endif
    }
    return (delta_real)hostile[i];
}

/* A value for slot i: mostly plausible, sometimes hostile. */
static delta_real value(int angle)
{
    uint64_t r = next() % 10u;
    if (r < 2u) {
        return hostile_value((size_t)(next() % (HOSTILE + 1u)));
    }
    return angle ? (delta_real)uniform(-1.0, 2.0) : (delta_real)uniform(-1.2, 1.2);
}

static void fill(delta_real v[3], int angle)
{
    v[0] = value(angle);
    v[1] = value(angle);
    v[2] = value(angle);
}

static long counts[5];

static void count(int status)
{
    if (status >= 0 && status < 5) {
        counts[status] += 1;
    }
}

#define CALLS(M)                                                                          \
    do {                                                                                  \
        M##_coeffs k;                                                                     \
        if (M##_prepare(&p, &k) != DELTA_OK) {                                            \
            fprintf(stderr, #M "_prepare refused the robot\n");                           \
            return 2;                                                                     \
        }                                                                                 \
        for (int trial = 0; trial < trials; trial++) {                                    \
            delta_real th[3], thd[3], thdd[3], x[3], xd[3], xdd[3], h[3], tq[3];          \
            delta_real out[3], m9[9], e2[2], y[51];                                       \
            delta_cartesian_state cart;                                                   \
            delta_joint_state joint;                                                      \
            fill(th, 1);                                                                  \
            fill(thd, 0);                                                                 \
            fill(thdd, 0);                                                                \
            fill(x, 0);                                                                   \
            fill(xd, 0);                                                                  \
            fill(xdd, 0);                                                                 \
            fill(h, 0);                                                                   \
            fill(tq, 0);                                                                  \
            if (trial % 3 == 0) {                                                         \
                x[2] = (trial % 2) ? (delta_real)0.0 : (delta_real)(-1e-150);             \
            }                                                                             \
            const int joint_status = M##_tau_joint(&k, th, thd, thdd, out, &cart);        \
            count(joint_status);                                                          \
            if (trial % 2 == 0 && joint_status == DELTA_OK) {                             \
                /* A consistent mixed state from the joint state's kinematics (which  \
                 * an entry point writes only when it returns DELTA_OK). */               \
                memcpy(x, cart.x, sizeof x);                                              \
                memcpy(xd, cart.xd, sizeof xd);                                           \
                memcpy(xdd, cart.xdd, sizeof xdd);                                        \
            }                                                                             \
            count(M##_tau_joint_ext(&k, th, thd, thdd, h, out, NULL));                    \
            count(M##_tau_mixed(&k, x, xd, xdd, th, thd, thdd, out));                     \
            count(M##_tau_mixed_ext(&k, x, xd, xdd, th, thd, thdd, h, out));              \
            count(M##_tau_cartesian(&k, x, xd, xdd, out, &joint));                        \
            count(M##_tau_cartesian_ext(&k, x, xd, xdd, h, out, NULL));                   \
            count(M##_forward_joint(&k, th, thd, tq, out, &cart));                        \
            count(M##_forward_joint_ext(&k, th, thd, tq, h, out, NULL));                  \
            count(M##_mass_joint(&k, th, m9));                                            \
            count(M##_energy_joint(&k, th, thd, e2));                                     \
            count(M##_regressor_joint(&k, th, thd, thdd, y));                             \
            count(M##_regressor_mixed(&k, x, xd, xdd, th, thd, thdd, y));                 \
        }                                                                                 \
        for (size_t f = 0; f < sizeof(delta_params) / sizeof(delta_real); f++) {          \
            for (size_t v = 0; v <= HOSTILE; v++) {                                       \
                delta_params q = p;                                                       \
                ((delta_real *)&q)[f] = hostile_value(v);                                 \
                if (M##_prepare(&q, &k) == DELTA_OK) {                                    \
                    delta_real th0[3] = {(delta_real)0.3, (delta_real)0.4, (delta_real)0.5};                          \
                    delta_real z3[3] = {(delta_real)0, (delta_real)0, (delta_real)0};                                 \
                    delta_real t3[3];                                                     \
                    count(M##_tau_joint(&k, th0, z3, z3, t3, NULL));                      \
                }                                                                         \
            }                                                                             \
        }                                                                                 \
        if (selftest && M##_selftest() != 0) {                                            \
            fprintf(stderr, #M "_selftest failed under traps\n");                         \
            return 3;                                                                     \
        }                                                                                 \
    } while (0)

int main(int argc, char **argv)
{
    const int trials = argc > 1 ? atoi(argv[1]) : 2000;
    const int selftest = argc > 2 ? atoi(argv[2]) : 1;
    const delta_params p = {TRAP_ROBOT};
    feenableexcept(FE_INVALID | FE_DIVBYZERO);
    errno = 0;
    CALLS(delta_s);
    CALLS(delta_f);
    CALLS(delta_fp);
    printf("ok %ld einval %ld esingular %ld eunreachable %ld einconsistent %ld\n", counts[0], counts[1], counts[2],
           counts[3], counts[4]);
    if (errno != 0) {
        fprintf(stderr, "errno is %d after the calls\n", errno);
        return 4;
    }
    return 0;
}
