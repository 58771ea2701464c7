/* pass.c: one pass of the emitted M_f mixed entry point over an array of
 * states, as a C controller calls it: a loop in C, compiled at -O2 in its
 * own translation unit beside delta_f.c (no FFI per call, no inlining
 * across the two files). Built by build.rs with the c-bench feature and
 * called once per pass by benches/paired.rs, so that the C is timed in the
 * same rounds as the Rust it is compared with.
 *
 * Returns the sum of every status and every torque, so that no call's work
 * can be dropped as unused; counts the calls that failed in *failed. */
#include "delta_f.h"

double delta_bench_f_mixed_pass(const delta_f_coeffs *k, const delta_real (*st)[18], int n, int *failed);

double delta_bench_f_mixed_pass(const delta_f_coeffs *k, const delta_real (*st)[18], int n, int *failed)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        const delta_real *v = st[i];
        delta_real tau[3] = {0, 0, 0};
        int status = delta_f_tau_mixed(k, v, v + 3, v + 6, v + 9, v + 12, v + 15, tau);
        *failed += status != DELTA_OK;
        sum += (double)status + (double)tau[0] + (double)tau[1] + (double)tau[2];
    }
    return sum;
}
