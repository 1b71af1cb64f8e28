/*
 * iLQR on the PUMA 560 with symdyn's generated C (generated/puma560/puma560_dynamics.h).
 *
 * The arm starts at rest at q = 0 and must reach q_goal at rest in T = 0.5 s. The state is
 * x = (q, qd) (12), the control u = tau (6); the dynamics x' = f(x, u) = (qd, qdd) with
 * qdd = puma560_forward_dynamics(q, qd, tau), discretised by explicit Euler:
 *     x_{k+1} = x_k + dt f(x_k, u_k),   A_k = I + dt df/dx,   B_k = dt df/du,
 * with df/dx = [[0, I], [dqdd_dq, dqdd_dqd]] and df/du = [[0], [M^-1]] from
 * puma560_forward_dynamics_derivatives (closed form, no finite differences).
 * Cost: sum_k dt (1/2 e_k' Q e_k + 1/2 u_k' R u_k) + 1/2 e_N' Qf e_N, e = x - x_goal.
 *
 * Each iteration: a backward Riccati pass over the linearisation about the current trajectory
 * (feedforward k_k and feedback K_k), then a forward rollout u = u_k + a k_k + K_k (x - x_k) with
 * a line search on a. The initial controls hold the arm against gravity (puma560_gravity_terms).
 * Prints the cost of each iteration (each accepted one lowers it); exits 0 when the cost fell by a
 * factor of 100 or more and every call of the generated code returned status 0.
 *
 * Build: cc -std=c99 -O2 -I generated/puma560 examples/ilqr/puma_ilqr.c -o puma_ilqr -lm
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "puma560_dynamics.h"

#define NQ 6
#define NX 12
#define NU 6
#define N 50
#define DT 0.01
#define ITERATIONS 8

static const double Q_GOAL[NQ] = {0.3, -0.4, 0.5, 0.2, -0.3, 0.1};
static const double W_Q = 10.0, W_QD = 0.1, W_U = 1e-3, W_FINAL = 1000.0;

static int failures = 0;

/* x_{k+1} = x_k + dt f(x_k, u_k) */
static void step(const double x[NX], const double u[NU], double next[NX])
{
    double qdd[NQ];
    int i;
    if (puma560_forward_dynamics(x, x + NQ, u, qdd) != 0)
        ++failures;
    for (i = 0; i < NQ; ++i) {
        next[i] = x[i] + DT * x[NQ + i];
        next[NQ + i] = x[NQ + i] + DT * qdd[i];
    }
}

static double weight(int i) { return i < NQ ? W_Q : W_QD; }

static double goal(int i) { return i < NQ ? Q_GOAL[i] : 0.0; }

static double cost(double X[N + 1][NX], double U[N][NU])
{
    double c = 0.0;
    int k, i;
    for (k = 0; k < N; ++k) {
        for (i = 0; i < NX; ++i)
            c += DT * 0.5 * weight(i) * (X[k][i] - goal(i)) * (X[k][i] - goal(i));
        for (i = 0; i < NU; ++i)
            c += DT * 0.5 * W_U * U[k][i] * U[k][i];
    }
    for (i = 0; i < NX; ++i)
        c += 0.5 * W_FINAL * (X[N][i] - goal(i)) * (X[N][i] - goal(i));
    return c;
}

/* A = I + dt [[0, I], [dqdd_dq, dqdd_dqd]], B = dt [[0], [M^-1]] at (x, u) */
static void linearise(const double x[NX], const double u[NU], double A[NX][NX], double B[NX][NU])
{
    double dq[NQ * NQ], dqd[NQ * NQ], minv[NQ * NQ];
    int i, j;
    if (puma560_forward_dynamics_derivatives(x, x + NQ, u, dq, dqd, minv) != 0)
        ++failures;
    memset(A, 0, sizeof(double) * NX * NX);
    memset(B, 0, sizeof(double) * NX * NU);
    for (i = 0; i < NX; ++i)
        A[i][i] = 1.0;
    for (i = 0; i < NQ; ++i) {
        A[i][NQ + i] += DT;
        for (j = 0; j < NQ; ++j) {
            A[NQ + i][j] += DT * dq[i * NQ + j];
            A[NQ + i][NQ + j] += DT * dqd[i * NQ + j];
            B[NQ + i][j] = DT * minv[i * NQ + j];
        }
    }
}

/* Solve S X = Y for the symmetric positive definite S (NU x NU) by Cholesky, cols columns */
static int solve_spd(double S[NU][NU], double *Y, int cols)
{
    double L[NU][NU];
    int i, j, k, c;
    for (i = 0; i < NU; ++i)
        for (j = 0; j <= i; ++j) {
            double s = S[i][j];
            for (k = 0; k < j; ++k)
                s -= L[i][k] * L[j][k];
            if (i == j) {
                if (!(s > 0))
                    return 1;
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    for (c = 0; c < cols; ++c) {
        double z[NU];
        for (i = 0; i < NU; ++i) {
            double s = Y[i * cols + c];
            for (k = 0; k < i; ++k)
                s -= L[i][k] * z[k];
            z[i] = s / L[i][i];
        }
        for (i = NU - 1; i >= 0; --i) {
            double s = z[i];
            for (k = i + 1; k < NU; ++k)
                s -= L[k][i] * Y[k * cols + c];
            Y[i * cols + c] = s / L[i][i];
        }
    }
    return 0;
}

int main(void)
{
    static double X[N + 1][NX], U[N][NU], Xn[N + 1][NX], Un[N][NU];
    static double A[N][NX][NX], B[N][NX][NU], kff[N][NU], K[N][NU][NX];
    double first, previous;
    int it, k, i, j, l, decreased = 1;

    memset(X[0], 0, sizeof X[0]);
    for (k = 0; k < N; ++k) {
        puma560_gravity_terms(X[0], U[k]); /* hold the start against gravity */
        step(X[k], U[k], X[k + 1]);
    }
    first = previous = cost(X, U);
    printf("iteration 0: cost %.12g\n", first);
    for (it = 1; it <= ITERATIONS; ++it) {
        double Vx[NX], Vxx[NX][NX];
        double alpha;
        /* backward pass */
        for (k = 0; k < N; ++k)
            linearise(X[k], U[k], A[k], B[k]);
        for (i = 0; i < NX; ++i) {
            Vx[i] = W_FINAL * (X[N][i] - goal(i));
            for (j = 0; j < NX; ++j)
                Vxx[i][j] = i == j ? W_FINAL : 0.0;
        }
        for (k = N - 1; k >= 0; --k) {
            double Qx[NX], Qu[NU], Qxx[NX][NX], Quu[NU][NU], Qux[NU][NX], VA[NX][NX], VB[NX][NU], rhs[NU * (NX + 1)];
            for (i = 0; i < NX; ++i)
                for (j = 0; j < NX; ++j) {
                    VA[i][j] = 0.0;
                    for (l = 0; l < NX; ++l)
                        VA[i][j] += Vxx[i][l] * A[k][l][j];
                }
            for (i = 0; i < NX; ++i)
                for (j = 0; j < NU; ++j) {
                    VB[i][j] = 0.0;
                    for (l = 0; l < NX; ++l)
                        VB[i][j] += Vxx[i][l] * B[k][l][j];
                }
            for (i = 0; i < NX; ++i) {
                Qx[i] = DT * weight(i) * (X[k][i] - goal(i));
                for (l = 0; l < NX; ++l)
                    Qx[i] += A[k][l][i] * Vx[l];
                for (j = 0; j < NX; ++j) {
                    Qxx[i][j] = i == j ? DT * weight(i) : 0.0;
                    for (l = 0; l < NX; ++l)
                        Qxx[i][j] += A[k][l][i] * VA[l][j];
                }
            }
            for (i = 0; i < NU; ++i) {
                Qu[i] = DT * W_U * U[k][i];
                for (l = 0; l < NX; ++l)
                    Qu[i] += B[k][l][i] * Vx[l];
                for (j = 0; j < NU; ++j) {
                    Quu[i][j] = i == j ? DT * W_U : 0.0;
                    for (l = 0; l < NX; ++l)
                        Quu[i][j] += B[k][l][i] * VB[l][j];
                }
                for (j = 0; j < NX; ++j) {
                    Qux[i][j] = 0.0;
                    for (l = 0; l < NX; ++l)
                        Qux[i][j] += B[k][l][i] * VA[l][j];
                }
            }
            /* [k K] = -Quu^-1 [Qu Qux] */
            for (i = 0; i < NU; ++i) {
                rhs[i * (NX + 1)] = -Qu[i];
                for (j = 0; j < NX; ++j)
                    rhs[i * (NX + 1) + 1 + j] = -Qux[i][j];
            }
            if (solve_spd(Quu, rhs, NX + 1)) {
                printf("Quu not positive definite at step %d\n", k);
                return 1;
            }
            for (i = 0; i < NU; ++i) {
                kff[k][i] = rhs[i * (NX + 1)];
                for (j = 0; j < NX; ++j)
                    K[k][i][j] = rhs[i * (NX + 1) + 1 + j];
            }
            /* Vx = Qx + Qux' k, Vxx = Qxx + Qux' K (with Quu K = -Qux) */
            for (i = 0; i < NX; ++i) {
                Vx[i] = Qx[i];
                for (l = 0; l < NU; ++l)
                    Vx[i] += Qux[l][i] * kff[k][l];
                for (j = 0; j < NX; ++j) {
                    Vxx[i][j] = Qxx[i][j];
                    for (l = 0; l < NU; ++l)
                        Vxx[i][j] += Qux[l][i] * K[k][l][j];
                }
            }
            for (i = 0; i < NX; ++i)
                for (j = 0; j < i; ++j)
                    Vxx[i][j] = Vxx[j][i] = 0.5 * (Vxx[i][j] + Vxx[j][i]);
        }
        /* forward pass with a line search */
        for (alpha = 1.0; alpha > 1e-4; alpha *= 0.5) {
            double c;
            memcpy(Xn[0], X[0], sizeof X[0]);
            for (k = 0; k < N; ++k) {
                for (i = 0; i < NU; ++i) {
                    Un[k][i] = U[k][i] + alpha * kff[k][i];
                    for (j = 0; j < NX; ++j)
                        Un[k][i] += K[k][i][j] * (Xn[k][j] - X[k][j]);
                }
                step(Xn[k], Un[k], Xn[k + 1]);
            }
            c = cost(Xn, Un);
            if (c < previous) {
                memcpy(X, Xn, sizeof X);
                memcpy(U, Un, sizeof U);
                printf("iteration %d: cost %.12g (step %g)\n", it, c, alpha);
                previous = c;
                break;
            }
        }
        if (!(alpha > 1e-4)) { /* no step lowers the cost: converged (or stuck before the first step) */
            decreased = it > 1;
            printf("iteration %d: no further decrease: converged\n", it);
            break;
        }
    }
    printf("final q:");
    for (i = 0; i < NQ; ++i)
        printf(" %.4f", X[N][i]);
    printf("  (goal:");
    for (i = 0; i < NQ; ++i)
        printf(" %.4f", Q_GOAL[i]);
    printf(")\ncost %.6g -> %.6g, failed calls %d\n", first, previous, failures);
    return (decreased && failures == 0 && previous < first / 100) ? 0 : 1;
}
