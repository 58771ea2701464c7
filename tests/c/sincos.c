/* Reads angles (one per line) and prints delta_sincos of each as the build's
 * type, to the digits that identify it: the generated kernel against the
 * Rust's, bit for bit (tests/it/emitted_c.rs). */
#include <stdio.h>
#include "delta_common.h"

int main(void)
{
    double x;
    while (scanf("%lf", &x) == 1) {
        delta_real s, c;
        delta_sincos((delta_real)x, &s, &c);
        printf("%.17g %.17g\n", (double)s, (double)c);
    }
    return 0;
}
