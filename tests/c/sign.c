/* Reads values (one per line) and prints delta_sign of each as the build's
 * type: the generated friction direction against the Rust's, bit for bit,
 * at zero of either sign, NaN and the infinities (tests/it/emitted_c.rs). */
#include <stdio.h>
#include "delta_common.h"

int main(void)
{
    double v;
    while (scanf("%lf", &v) == 1) {
        printf("%.17g\n", (double)delta_sign((delta_real)v));
    }
    return 0;
}
