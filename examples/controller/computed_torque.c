/*
 * Computed-torque control of the three-link planar arm (Craig, Programming Exercise Part 6)
 * on the generated closed-form dynamics: the plant is simulated by solving
 * M(q) qdd = tau - V(q, qd) - G(q) - F(qd) (6.115) with a small Cholesky solve, the
 * controller is tau = M(q) (qdd_d + Kv e_dot + Kp e) + V + G + F (Craig, ch. 10).
 *
 * Build and run (from the repository root):
 *   cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I generated/planar_3r \
 *      examples/controller/computed_torque.c -o computed_torque -lm && ./computed_torque
 *
 * Prints the tracking error over time; exits 0 when the final error is below 1e-3 rad (what remains is the
 * discretisation of the 1 kHz loop).
 */
#include <math.h>
#include <stdio.h>

#include "planar_3r_dynamics.h"

#define N PLANAR_3R_DOF

typedef planar_3r_real real;

/* Solve A x = b for symmetric positive definite A (N x N, row-major) by Cholesky; 1 if not SPD. */
static int solve_spd(const real A[N * N], const real b[N], real x[N])
{
    real L[N * N] = {0};
    real y[N];
    int i, j, k;
    for (i = 0; i < N; ++i) {
        for (j = 0; j <= i; ++j) {
            real s = A[i * N + j];
            for (k = 0; k < j; ++k)
                s -= L[i * N + k] * L[j * N + k];
            if (i == j) {
                if (s <= 0)
                    return 1;
                L[i * N + i] = sqrt(s);
            } else {
                L[i * N + j] = s / L[j * N + j];
            }
        }
    }
    for (i = 0; i < N; ++i) {
        real s = b[i];
        for (k = 0; k < i; ++k)
            s -= L[i * N + k] * y[k];
        y[i] = s / L[i * N + i];
    }
    for (i = N - 1; i >= 0; --i) {
        real s = y[i];
        for (k = i + 1; k < N; ++k)
            s -= L[k * N + i] * x[k];
        x[i] = s / L[i * N + i];
    }
    return 0;
}

/* Desired trajectory: q_d(t) = a + b sin(w t) per joint, with its derivatives. */
static void desired(real t, real q[N], real qd[N], real qdd[N])
{
    static const real a[N] = {0.3, -0.5, 0.2}, b[N] = {0.4, 0.3, 0.5}, w[N] = {1.0, 1.5, 2.0};
    int i;
    for (i = 0; i < N; ++i) {
        q[i] = a[i] + b[i] * sin(w[i] * t);
        qd[i] = b[i] * w[i] * cos(w[i] * t);
        qdd[i] = -b[i] * w[i] * w[i] * sin(w[i] * t);
    }
}

/* Plant: qdd = M^-1 (tau - V - G - F). */
static int plant(const real q[N], const real qd[N], const real tau[N], real qdd[N])
{
    real M[N * N], V[N], G[N], F[N], rhs[N];
    int i;
    planar_3r_mass_matrix(q, M);
    planar_3r_velocity_terms(q, qd, V);
    planar_3r_gravity_terms(q, G);
    planar_3r_friction_terms(qd, F);
    for (i = 0; i < N; ++i)
        rhs[i] = tau[i] - V[i] - G[i] - F[i];
    return solve_spd(M, rhs, qdd);
}

int main(void)
{
    const real dt = 1e-3, t_end = 5.0, kp = 100.0, kv = 20.0; /* critically damped, wn = 10 rad/s */
    real q[N] = {0.0, 0.0, 0.0}, qd[N] = {0.0, 0.0, 0.0};
    real t = 0, err = 0;
    int step, i, steps = (int)(t_end / dt + 0.5);
    printf("computed-torque control of planar_3r: Kp = %g, Kv = %g, dt = %g s\n", kp, kv, dt);
    printf("%8s %14s\n", "t (s)", "|q_d - q| (rad)");
    for (step = 0; step <= steps; ++step) {
        real q_d[N], qd_d[N], qdd_d[N], a[N], tau[N], Ma[N], M[N * N], V[N], G[N], F[N], qdd[N];
        t = step * dt;
        desired(t, q_d, qd_d, qdd_d);
        err = 0;
        for (i = 0; i < N; ++i)
            err += (q_d[i] - q[i]) * (q_d[i] - q[i]);
        err = sqrt(err);
        if (step % 500 == 0)
            printf("%8.3f %14.3e\n", t, err);
        if (step == steps)
            break;
        /* control law: tau = M (qdd_d + Kv e_dot + Kp e) + V + G + F */
        for (i = 0; i < N; ++i)
            a[i] = qdd_d[i] + kv * (qd_d[i] - qd[i]) + kp * (q_d[i] - q[i]);
        planar_3r_mass_matrix(q, M);
        planar_3r_velocity_terms(q, qd, V);
        planar_3r_gravity_terms(q, G);
        planar_3r_friction_terms(qd, F);
        for (i = 0; i < N; ++i) {
            int j;
            Ma[i] = 0;
            for (j = 0; j < N; ++j)
                Ma[i] += M[i * N + j] * a[j];
            tau[i] = Ma[i] + V[i] + G[i] + F[i];
        }
        /* plant step: semi-implicit Euler */
        if (plant(q, qd, tau, qdd)) {
            printf("mass matrix not positive definite at t = %g\n", t);
            return 2;
        }
        for (i = 0; i < N; ++i) {
            qd[i] += qdd[i] * dt;
            q[i] += qd[i] * dt;
        }
    }
    printf("final tracking error %.3e rad after %g s\n", err, t_end);
    return err < 1e-3 ? 0 : 1;
}
