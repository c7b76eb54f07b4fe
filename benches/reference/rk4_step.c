/*
 * Reference for `cargo bench --bench core`: the same RK4 step as ballpass's healthy Hertz
 * model, written as tight scalar C (the "about 7 million steps per second on one core" figure
 * of the issue is for code of this kind). Same equations, same cage-frame trick, same constants
 * as the default preset: Z = 10, K = 1.1117e8 N/m^1.5, M = 0.61458 kg, c = 30 N s/m,
 * dt = 1e-5 s, 3050 rpm, gravity along x. sin/cos of the cage angle are taken at t + dt/2 and
 * t + dt each step (the straightforward way; ballpass advances them by a cached rotation).
 *
 * Prints: steps_per_s=<best of 5> x=<final x> (the final state keeps the compiler honest).
 * Build: cc -O2 -o rk4_step rk4_step.c -lm
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define Z 10

static double cj[Z], sj[Z];
static const double K = 1.1117e8, M = 0.61458, C = 30.0, G = 9.81, DT = 1e-5;

static void rhs(const double *s, double c, double sn, double *out) {
    double xr = s[0] * c + s[1] * sn, yr = s[1] * c - s[0] * sn;
    double fx = 0.0, fy = 0.0;
    for (int j = 0; j < Z; j++) {
        double d = xr * cj[j] + yr * sj[j];
        if (d > 0.0) {
            double q = K * d * sqrt(d);
            fx += q * cj[j];
            fy += q * sj[j];
        }
    }
    double fxw = c * fx - sn * fy, fyw = sn * fx + c * fy;
    out[0] = s[2];
    out[1] = s[3];
    out[2] = (M * G - C * s[2] - fxw) / M;
    out[3] = (-C * s[3] - fyw) / M;
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 3000000;
    const double pi = 3.14159265358979323846;
    for (int j = 0; j < Z; j++) {
        cj[j] = cos(2 * pi * j / Z);
        sj[j] = sin(2 * pi * j / Z);
    }
    double gamma = 4.26 / 25.995;
    double ws = 3050.0 * 2 * pi / 60.0, wc = 0.5 * ws * (1 - gamma);
    double best = 1e30, s[4];
    for (int rep = 0; rep < 5; rep++) {
        s[0] = 8.2623e-6; s[1] = 0; s[2] = 0; s[3] = 0;
        double a = 0.0, c0 = 1.0, s0 = 0.0;
        double t0 = now();
        for (long i = 0; i < steps; i++) {
            double k1[4], k2[4], k3[4], k4[4], y[4];
            double c1 = cos(a + 0.5 * wc * DT), s1 = sin(a + 0.5 * wc * DT);
            double c2 = cos(a + wc * DT), s2 = sin(a + wc * DT);
            rhs(s, c0, s0, k1);
            for (int k = 0; k < 4; k++) y[k] = s[k] + 0.5 * DT * k1[k];
            rhs(y, c1, s1, k2);
            for (int k = 0; k < 4; k++) y[k] = s[k] + 0.5 * DT * k2[k];
            rhs(y, c1, s1, k3);
            for (int k = 0; k < 4; k++) y[k] = s[k] + DT * k3[k];
            rhs(y, c2, s2, k4);
            for (int k = 0; k < 4; k++) s[k] += DT / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
            a += wc * DT;
            if (a >= 2 * pi) a -= 2 * pi;
            c0 = c2; s0 = s2;
        }
        double el = now() - t0;
        if (el < best) best = el;
    }
    printf("steps_per_s=%.0f x=%.9e\n", steps / best, s[0]);
    return 0;
}
