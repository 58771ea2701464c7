/* Test harness for the emitted C: reads parameters and states from stdin,
 * prints statuses and torques. Not part of the generated code (it uses
 * stdio); compiled with the same warnings as the generated files.
 *
 * Input: a line of 21 parameters (docs/model.md order), then lines of
 *   model form ext v1 .. vn [h1 h2 h3]
 * with model 0 = M_s, 1 = M_f, 2 = M_fp; form 0 = mixed (n = 18), 1 = joint
 * (th, thd, thdd), 2 = Cartesian (x, xd, xdd), 3 = forward dynamics (th,
 * thd, tau), 4 = mass matrix and energies (th, thd; ext must be 0), 5 =
 * regressor, joint (th, thd, thdd), 6 = regressor, mixed (n = 18; 5 and 6
 * with ext 0); ext 0 or 1.
 * Output: "prepare s f fp" with the prepare statuses, then per line
 *   status tau1 tau2 tau3 s1 .. s9
 * with s the state the joint (Cartesian) and Cartesian (joint) entry points
 * return; the mixed form prints its first nine inputs there. Forward
 * dynamics prints thdd for tau and the Cartesian state; form 4 prints the
 * mass matrix's status and A[0..2], then A[3..8], T, V and the energies'
 * status; forms 5 and 6 print the status and the 51 entries of Y. */
#include <stdio.h>

#include "delta_f.h"
#include "delta_fp.h"
#include "delta_s.h"

static int read_reals(delta_real *out, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        double v;
        if (scanf("%lf", &v) != 1) {
            return 0;
        }
        out[i] = (delta_real)v;
    }
    return 1;
}

int main(void)
{
    delta_real pv[21];
    delta_params p;
    delta_s_coeffs ks;
    delta_f_coeffs kf;
    delta_fp_coeffs kfp;
    int model, form, ext;
    if (!read_reals(pv, 21)) {
        return 2;
    }
    p.r_f = pv[0]; p.r_e = pv[1]; p.l1 = pv[2]; p.l2 = pv[3]; p.a1 = pv[4];
    p.a2 = pv[5]; p.m0 = pv[6]; p.m1 = pv[7]; p.m2 = pv[8]; p.I1 = pv[9];
    p.I2 = pv[10]; p.I3 = pv[11]; p.kr = pv[12]; p.m_p = pv[13]; p.g = pv[14];
    p.fv1 = pv[15]; p.fv2 = pv[16]; p.fv3 = pv[17];
    p.fc1 = pv[18]; p.fc2 = pv[19]; p.fc3 = pv[20];
    printf("prepare %d %d %d\n", delta_s_prepare(&p, &ks), delta_f_prepare(&p, &kf),
           delta_fp_prepare(&p, &kfp));
    while (scanf("%d %d %d", &model, &form, &ext) == 3) {
        delta_real v[21];
        delta_real tau[3] = {0, 0, 0};
        delta_joint_state js = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        delta_cartesian_state cs = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        const delta_real *h;
        const delta_real *out;
        delta_real a[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
        delta_real e[2] = {0, 0};
        delta_real y[51];
        int n = (form == 0 || form == 6) ? 18 : (form == 4 ? 6 : 9);
        int status, i;
        if (!read_reals(v, ext ? n + 3 : n)) {
            return 2;
        }
        h = v + n;
        if (form == 0) {
            out = v; /* nothing returned: print the input's first values */
            if (model == 0) {
                status = ext ? delta_s_tau_mixed_ext(&ks, v, v + 3, v + 6, v + 9, v + 12, v + 15, h, tau)
                             : delta_s_tau_mixed(&ks, v, v + 3, v + 6, v + 9, v + 12, v + 15, tau);
            } else if (model == 1) {
                status = ext ? delta_f_tau_mixed_ext(&kf, v, v + 3, v + 6, v + 9, v + 12, v + 15, h, tau)
                             : delta_f_tau_mixed(&kf, v, v + 3, v + 6, v + 9, v + 12, v + 15, tau);
            } else {
                status = ext ? delta_fp_tau_mixed_ext(&kfp, v, v + 3, v + 6, v + 9, v + 12, v + 15, h, tau)
                             : delta_fp_tau_mixed(&kfp, v, v + 3, v + 6, v + 9, v + 12, v + 15, tau);
            }
        } else if (form == 1) {
            out = cs.x; /* x, xd, xdd follow each other in the struct */
            if (model == 0) {
                status = ext ? delta_s_tau_joint_ext(&ks, v, v + 3, v + 6, h, tau, &cs)
                             : delta_s_tau_joint(&ks, v, v + 3, v + 6, tau, &cs);
            } else if (model == 1) {
                status = ext ? delta_f_tau_joint_ext(&kf, v, v + 3, v + 6, h, tau, &cs)
                             : delta_f_tau_joint(&kf, v, v + 3, v + 6, tau, &cs);
            } else {
                status = ext ? delta_fp_tau_joint_ext(&kfp, v, v + 3, v + 6, h, tau, &cs)
                             : delta_fp_tau_joint(&kfp, v, v + 3, v + 6, tau, &cs);
            }
        } else if (form == 3) {
            out = cs.x;
            if (model == 0) {
                status = ext ? delta_s_forward_joint_ext(&ks, v, v + 3, v + 6, h, tau, &cs)
                             : delta_s_forward_joint(&ks, v, v + 3, v + 6, tau, &cs);
            } else if (model == 1) {
                status = ext ? delta_f_forward_joint_ext(&kf, v, v + 3, v + 6, h, tau, &cs)
                             : delta_f_forward_joint(&kf, v, v + 3, v + 6, tau, &cs);
            } else {
                status = ext ? delta_fp_forward_joint_ext(&kfp, v, v + 3, v + 6, h, tau, &cs)
                             : delta_fp_forward_joint(&kfp, v, v + 3, v + 6, tau, &cs);
            }
        } else if (form == 4) {
            int energy_status;
            if (model == 0) {
                status = delta_s_mass_joint(&ks, v, a);
                energy_status = delta_s_energy_joint(&ks, v, v + 3, e);
            } else if (model == 1) {
                status = delta_f_mass_joint(&kf, v, a);
                energy_status = delta_f_energy_joint(&kf, v, v + 3, e);
            } else {
                status = delta_fp_mass_joint(&kfp, v, a);
                energy_status = delta_fp_energy_joint(&kfp, v, v + 3, e);
            }
            printf("%d %.17g %.17g %.17g", status, (double)a[0], (double)a[1], (double)a[2]);
            for (i = 3; i < 9; i++) {
                printf(" %.17g", (double)a[i]);
            }
            printf(" %.17g %.17g %d\n", (double)e[0], (double)e[1], energy_status);
            continue;
        } else if (form == 5 || form == 6) {
            if (model == 0) {
                status = form == 5 ? delta_s_regressor_joint(&ks, v, v + 3, v + 6, y)
                                   : delta_s_regressor_mixed(&ks, v, v + 3, v + 6, v + 9, v + 12, v + 15, y);
            } else if (model == 1) {
                status = form == 5 ? delta_f_regressor_joint(&kf, v, v + 3, v + 6, y)
                                   : delta_f_regressor_mixed(&kf, v, v + 3, v + 6, v + 9, v + 12, v + 15, y);
            } else {
                status = form == 5 ? delta_fp_regressor_joint(&kfp, v, v + 3, v + 6, y)
                                   : delta_fp_regressor_mixed(&kfp, v, v + 3, v + 6, v + 9, v + 12, v + 15, y);
            }
            printf("%d", status);
            for (i = 0; i < 51; i++) {
                printf(" %.17g", status == 0 ? (double)y[i] : 0.0);
            }
            printf("\n");
            continue;
        } else {
            out = js.th;
            if (model == 0) {
                status = ext ? delta_s_tau_cartesian_ext(&ks, v, v + 3, v + 6, h, tau, &js)
                             : delta_s_tau_cartesian(&ks, v, v + 3, v + 6, tau, &js);
            } else if (model == 1) {
                status = ext ? delta_f_tau_cartesian_ext(&kf, v, v + 3, v + 6, h, tau, &js)
                             : delta_f_tau_cartesian(&kf, v, v + 3, v + 6, tau, &js);
            } else {
                status = ext ? delta_fp_tau_cartesian_ext(&kfp, v, v + 3, v + 6, h, tau, &js)
                             : delta_fp_tau_cartesian(&kfp, v, v + 3, v + 6, tau, &js);
            }
        }
        printf("%d %.17g %.17g %.17g", status, (double)tau[0], (double)tau[1], (double)tau[2]);
        for (i = 0; i < 9; i++) {
            printf(" %.17g", (double)(i < 3 ? out[i] : (form != 2 ? (i < 6 ? cs.xd[i - 3] : cs.xdd[i - 6])
                                                                   : (i < 6 ? js.thd[i - 3] : js.thdd[i - 6]))));
        }
        printf("\n");
    }
    return 0;
}
