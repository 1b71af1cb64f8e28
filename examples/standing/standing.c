/*
 * The joint torques that hold the Solo-12 quadruped standing on its four feet: a least-squares
 * inverse dynamics on the generated floating-base dynamics (issue 30).
 *
 * With the feet on the ground (point contacts, forces f_c, 3 per foot) and the robot at rest
 * (v = 0, a = 0), the equations of motion M a + h = S^T tau + J_c^T f_c reduce to
 *
 *     h_b = J_cb^T f_c             (the base's six rows: no actuator on the base)
 *     tau = h_j - J_cj^T f_c       (the joints' rows)
 *
 * with J_c the feet's linear Jacobians (12 x 18, LOCAL_WORLD_ALIGNED) split into the base's
 * columns J_cb and the joints' J_cj. The six base equations have twelve unknowns: the contact
 * forces of least norm are f_c = J_cb (J_cb^T J_cb)^-1 h_b (a 6 x 6 solve). The program then
 * checks the answer with the forward dynamics: a = FD(q, 0, S^T tau + J_c^T f_c) must be 0, and
 * so must the feet's accelerations J_c a + Jdot_c v.
 *
 * Build and run (from the repository root):
 *   .venv/bin/symdyn derive examples/standing/solo12.yaml -o generated-example --targets c \
 *       --functions dynamics_terms,forward_dynamics,frame_jacobian_FL_FOOT,frame_jacobian_FR_FOOT,frame_jacobian_HL_FOOT,frame_jacobian_HR_FOOT,frame_drift_FL_FOOT,frame_drift_FR_FOOT,frame_drift_HL_FOOT,frame_drift_HR_FOOT
 *   cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I generated-example/solo12 examples/standing/standing.c -o standing -lm
 *   ./standing
 *
 * Prints the torques, the contact forces (their vertical sum is the robot's weight) and the largest
 * acceleration left; exits 0 when every acceleration is below 1e-9.
 */
#include <math.h>
#include <stdio.h>

#include "solo12_dynamics.h"

#define NQ SOLO12_NQ
#define NV SOLO12_NV
#define NJ (NV - 6)
#define NC 12 /* four feet, three force components each */

typedef solo12_real real;

/* Solve A x = b for symmetric positive definite A (n x n, row-major) by Cholesky; 1 if not SPD. */
static int solve_spd(int n, const real *A, const real *b, real *x)
{
    real L[36] = {0}, y[6];
    int i, j, k;
    for (i = 0; i < n; ++i) {
        for (j = 0; j <= i; ++j) {
            real s = A[i * n + j];
            for (k = 0; k < j; ++k)
                s -= L[i * n + k] * L[j * n + k];
            if (i == j) {
                if (s <= 0)
                    return 1;
                L[i * n + i] = sqrt(s);
            } else {
                L[i * n + j] = s / L[j * n + j];
            }
        }
    }
    for (i = 0; i < n; ++i) {
        real s = b[i];
        for (k = 0; k < i; ++k)
            s -= L[i * n + k] * y[k];
        y[i] = s / L[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) {
        real s = y[i];
        for (k = i + 1; k < n; ++k)
            s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
    return 0;
}

/* The feet's linear Jacobians (NC x NV) and drifts (NC) at q, v. */
static void feet(const real q[NQ], const real v[NV], real Jc[NC * NV], real drift[NC])
{
    real J[6 * NV], a[6];
    int f, r, c;
    for (f = 0; f < 4; ++f) {
        switch (f) {
        case 0: solo12_frame_jacobian_FL_FOOT(q, J); solo12_frame_drift_FL_FOOT(q, v, a); break;
        case 1: solo12_frame_jacobian_FR_FOOT(q, J); solo12_frame_drift_FR_FOOT(q, v, a); break;
        case 2: solo12_frame_jacobian_HL_FOOT(q, J); solo12_frame_drift_HL_FOOT(q, v, a); break;
        default: solo12_frame_jacobian_HR_FOOT(q, J); solo12_frame_drift_HR_FOOT(q, v, a); break;
        }
        for (r = 0; r < 3; ++r) { /* the linear rows: a point contact */
            for (c = 0; c < NV; ++c)
                Jc[(3 * f + r) * NV + c] = J[r * NV + c];
            drift[3 * f + r] = a[r];
        }
    }
}

int main(void)
{
    /* the base 0.22 m up, level; each leg bent (hip 0.8 rad, knee -1.6 rad; the hind legs mirrored) */
    real q[NQ] = {0.1, -0.05, 0.22, 0, 0, 0, 1, 0, 0.8, -1.6, 0, 0.8, -1.6, 0, -0.8, 1.6, 0, -0.8, 1.6};
    real v[NV] = {0}, M[NV * NV], h[NV], Jc[NC * NV], drift[NC];
    real A[36], hb[6], y[6], fc[NC], tau[NJ], gen[NV], a[NV], worst = 0, weight = 0;
    int i, j, k, status;

    solo12_dynamics_terms(q, v, M, h);
    feet(q, v, Jc, drift);
    /* f_c = J_cb (J_cb^T J_cb)^-1 h_b: the least-norm contact forces that hold the base */
    for (i = 0; i < 6; ++i) {
        hb[i] = h[i];
        for (j = 0; j < 6; ++j) {
            real s = 0;
            for (k = 0; k < NC; ++k)
                s += Jc[k * NV + i] * Jc[k * NV + j];
            A[i * 6 + j] = s;
        }
    }
    if (solve_spd(6, A, hb, y)) {
        printf("the feet cannot hold the base (J_cb^T J_cb is singular)\n");
        return 1;
    }
    for (k = 0; k < NC; ++k) {
        fc[k] = 0;
        for (i = 0; i < 6; ++i)
            fc[k] += Jc[k * NV + i] * y[i];
    }
    /* tau = h_j - J_cj^T f_c */
    for (j = 0; j < NJ; ++j) {
        tau[j] = h[6 + j];
        for (k = 0; k < NC; ++k)
            tau[j] -= Jc[k * NV + 6 + j] * fc[k];
    }
    /* check: a = FD(q, 0, S^T tau + J_c^T f_c) = 0, and the feet do not accelerate */
    for (i = 0; i < NV; ++i) {
        gen[i] = i < 6 ? 0 : tau[i - 6];
        for (k = 0; k < NC; ++k)
            gen[i] += Jc[k * NV + i] * fc[k];
    }
    status = solo12_forward_dynamics(q, v, gen, a);
    if (status != 0) {
        printf("forward dynamics failed (status %d)\n", status);
        return 1;
    }
    for (i = 0; i < NV; ++i)
        worst = fabs(a[i]) > worst ? fabs(a[i]) : worst;
    for (k = 0; k < NC; ++k) {
        real s = drift[k];
        for (i = 0; i < NV; ++i)
            s += Jc[k * NV + i] * a[i];
        worst = fabs(s) > worst ? fabs(s) : worst;
    }
    printf("joint torques (N m):");
    for (j = 0; j < NJ; ++j)
        printf(" %.6f", tau[j]);
    printf("\ncontact forces (N):");
    for (k = 0; k < NC; ++k) {
        printf(" %.6f", fc[k]);
        if (k % 3 == 2)
            weight += fc[k];
    }
    printf("\nvertical contact force %.9f N\n", weight);
    printf("largest acceleration (base, joints, feet) %.3e\n", worst);
    return worst < 1e-9 ? 0 : 1;
}
