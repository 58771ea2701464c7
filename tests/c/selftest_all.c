/* Runs every model's self-test and prints the three counts; exits 0 when
 * all are 0. Built by .ci/cross for each foreign target. */
#include <stdio.h>

#include "delta_f.h"
#include "delta_fp.h"
#include "delta_s.h"

int main(void)
{
    const int s = delta_s_selftest();
    const int f = delta_f_selftest();
    const int fp = delta_fp_selftest();
    printf("%d %d %d\n", s, f, fp);
    return (s == 0 && f == 0 && fp == 0) ? 0 : 1;
}
