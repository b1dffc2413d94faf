/* The plain dense kernel that the batched sweep is measured against (benches/dense_c.rs):
 * the paper's 471-speed sweep, each speed's run on its own, its 28 states stepped by the exact
 * map x[k+1] = Phi x[k] + G0 u[k] + G1 u[k+1] as dense products, the 28 peaks max |q_i| and
 * max |q_i''| (q'' = A_q x + B_q u) taken at every sample, the speeds spread over the cores by
 * OpenMP. `model.h`, written by the driver, holds the matrices and the road; the driver also
 * checks this program's peaks against the library's. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "model.h"

#define DOF (N / 2)

static double height(double x, double lag) {
    double along = x - lag;
    return (along >= 0.0 && along <= LENGTH) ? AMPLITUDE * sin(M_PI * along / LAMBDA) : 0.0;
}

static void run(double speed, double peaks[2 * DOF]) {
    double x[N], next[N], u0[W], u1[W];
    memset(x, 0, sizeof x);
    for (int i = 0; i < 2 * DOF; i++) peaks[i] = 0.0;
    for (int w = 0; w < W; w++) u0[w] = height(0.0, LAGS[w]);
    for (int k = 0; k <= STEPS; k++) {
        for (int i = 0; i < DOF; i++) {
            double q = fabs(x[i]);
            if (q > peaks[i]) peaks[i] = q;
            double a = 0.0;
            for (int j = 0; j < N; j++) a += ACC_X[i][j] * x[j];
            for (int w = 0; w < W; w++) a += ACC_U[i][w] * u0[w];
            a = fabs(a);
            if (a > peaks[DOF + i]) peaks[DOF + i] = a;
        }
        if (k == STEPS) break;
        double x_road = speed * (k + 1) * DT;
        for (int w = 0; w < W; w++) u1[w] = height(x_road, LAGS[w]);
        for (int i = 0; i < N; i++) {
            double s = 0.0;
            for (int j = 0; j < N; j++) s += PHI[i][j] * x[j];
            for (int w = 0; w < W; w++) s += G0[i][w] * u0[w] + G1[i][w] * u1[w];
            next[i] = s;
        }
        memcpy(x, next, sizeof x);
        memcpy(u0, u1, sizeof u0);
    }
}

static double peaks[SPEEDS][2 * DOF];

int main(void) {
    struct timespec start, end;
    clock_gettime(CLOCK_MONOTONIC, &start);
#pragma omp parallel for schedule(dynamic)
    for (int s = 0; s < SPEEDS; s++) run(SPEED[s], peaks[s]);
    clock_gettime(CLOCK_MONOTONIC, &end);
    printf("%.9f\n", (end.tv_sec - start.tv_sec) + 1e-9 * (end.tv_nsec - start.tv_nsec));
    for (int s = 0; s < SPEEDS; s++)
        for (int i = 0; i < 2 * DOF; i++) printf("%.17g\n", peaks[s][i]);
    return 0;
}
