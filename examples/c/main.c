/*
 * A C program using the record `sph-sim export` wrote for a motor
 * (motor_coeffs.h, from examples/template/motor.toml: A = 500 rad/(V s^2),
 * B = 8 1/s, L = 0.12 s, Ts = 25 ms, +-12 V, a 1,024-count encoder):
 * the controller is built from the record with sph_sph_init_coeffs (float
 * only), checked against the library's delay-line capacity, and run every
 * sample period from encoder counts against a simulated motor.
 *
 * The motor is simulated here on the host, in double: the exact solution
 * of theta'' = -B theta' + A (u(t - L) - friction) over 1/200 of a sample,
 * with the voltage arriving L after the sample that computed it, Coulomb
 * friction and stiction as voltages, and a truncating encoder. The run
 * moves 4,096 counts (4 turns), holds, and comes back; the program prints
 * one line per phase and exits non-zero if the motor does not end within
 * the compensator's band of the target (one count without a compensator).
 *
 * Build (from the repository root; the C tests of crates/sph-capi do this):
 *   cargo build -p sph-capi --release
 *   gcc -std=c11 -Wall -Wextra -Werror -pedantic -O2 -Icrates/sph-capi/include \
 *       examples/c/main.c target/release/libsph_capi.a -lpthread -ldl -lm -o motor
 *   ./motor
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "motor_coeffs.h" /* sph-sim export examples/template/motor.toml --c */
#include "sph.h"

/* The motor being controlled (the template's motor.toml). */
#define MOTOR_A 500.0          /* rad/(V s^2) */
#define MOTOR_B 8.0            /* 1/s */
#define MOTOR_DELAY_S 0.12     /* s */
#define MOTOR_COULOMB_V 0.2    /* V */
#define MOTOR_STICTION_V 0.3   /* V */
#define SUBSTEPS 200           /* integration steps per sample */
#define SAMPLES 800            /* 20 s at 25 ms */
#define MOVE_COUNTS 4096       /* 4 turns of the 1,024-count encoder */
#define HISTORY 64             /* past samples of applied voltage kept */

/* The motor: angle, velocity, and the voltages applied at past samples. */
typedef struct {
    double theta_rad;
    double omega_rad_s;
    float applied_v[HISTORY]; /* applied_v[k % HISTORY]: computed at sample k */
} motor_t;

/* Advances the motor by h seconds under a constant net voltage. */
static void motor_advance(motor_t *m, double net_v, double h) {
    double e = exp(-MOTOR_B * h);
    double g = (1.0 - e) / MOTOR_B;
    double w0 = m->omega_rad_s;
    m->theta_rad += g * w0 + MOTOR_A / MOTOR_B * (h - g) * net_v;
    m->omega_rad_s = e * w0 + MOTOR_A * g * net_v;
}

/* One sample period of the motor from sample k to k + 1 (voltage u[j]
 * reaches the motor L after sample j); Coulomb friction opposes motion,
 * stiction holds a stopped motor below its break-away voltage. */
static void motor_sample(motor_t *m, long k, double ts) {
    double h = ts / SUBSTEPS;
    int i;
    for (i = 0; i < SUBSTEPS; i++) {
        double t = (double)k * ts + (i + 0.5) * h;
        long j = (long)floor((t - MOTOR_DELAY_S) / ts);
        double u = j < 0 ? 0.0 : (double)m->applied_v[j % HISTORY];
        double w = m->omega_rad_s;
        if (w == 0.0 && fabs(u) <= MOTOR_STICTION_V) {
            continue; /* stuck */
        }
        {
            double dir = w != 0.0 ? (w > 0.0 ? 1.0 : -1.0) : (u > 0.0 ? 1.0 : -1.0);
            motor_advance(m, u - MOTOR_COULOMB_V * dir, h);
            if (m->omega_rad_s * dir < 0.0) {
                m->omega_rad_s = 0.0; /* friction stops it: no reversal */
            }
        }
    }
}

int main(void) {
    static sph_sph_t ctl; /* the controller's state: static, no heap */
    motor_t motor = {0.0, 0.0, {0.0f}};
    double ts = SPH_COEFFS_TS_S;
    int32_t rc;
    long k;
    int64_t target = 0;
    float max_abs_v = 0.0f;
    int failed = 0;

    /* The record needs SPH_COEFFS_DELAY_SAMPLES past inputs: the library
     * must hold them (16 in the default build). */
    if (sph_capacity() < SPH_COEFFS_DELAY_SAMPLES) {
        printf("the record needs a delay line of %u samples; this library holds %u: "
               "rebuild sph-capi with --features delay-line-32\n",
               (unsigned)SPH_COEFFS_DELAY_SAMPLES, (unsigned)sph_capacity());
        return 1;
    }
    rc = sph_sph_init_coeffs(&ctl, &sph_coeffs);
    if (rc != SPH_OK) {
        printf("sph_sph_init_coeffs: %s\n", sph_strerror(rc));
        return 1;
    }
    printf("delay line: %u of %u samples; Ts = %g s; %g rad per count\n",
           (unsigned)SPH_COEFFS_DELAY_SAMPLES, (unsigned)sph_capacity(), ts,
           (double)SPH_COEFFS_RAD_PER_COUNT);

    for (k = 0; k < SAMPLES; k++) {
        /* Out at 0.5 s, back at 10.5 s. */
        int64_t measured = (int64_t)floor(motor.theta_rad / (double)SPH_COEFFS_RAD_PER_COUNT);
        float v;
        target = (k >= 20 && k < 420) ? MOVE_COUNTS : 0;
        v = sph_sph_step_counts(&ctl, target, 0.0f, measured, SPH_COEFFS_RAD_PER_COUNT);
        motor.applied_v[k % HISTORY] = v;
        if (fabsf(v) > max_abs_v) {
            max_abs_v = fabsf(v);
        }
        if (k == 419 || k == SAMPLES - 1) {
            int64_t err = target - measured;
            /* The compensator's band, or one count without it. */
            double band = sph_coeffs.friction_enabled
                              ? (double)sph_coeffs.friction_band_rad / (double)SPH_COEFFS_RAD_PER_COUNT
                              : 1.0;
            printf("t = %5.2f s: target %lld counts, at %lld counts, error %lld counts "
                   "(band %.0f), %.3f V\n",
                   (double)k * ts, (long long)target, (long long)measured, (long long)err, band,
                   (double)v);
            if (fabs((double)err) > band) {
                failed = 1;
            }
        }
        motor_sample(&motor, k, ts);
    }
    {
        sph_fault_t f;
        sph_sph_fault(&ctl, &f);
        printf("largest |voltage| %.3f V (limit %.1f V); refused samples %u\n", (double)max_abs_v,
               (double)sph_coeffs.drive_limit_v, (unsigned)f.count);
        if (max_abs_v > sph_coeffs.drive_limit_v || f.count != 0) {
            failed = 1;
        }
    }
    printf(failed ? "FAILED\n" : "ok: settled within the band after each move\n");
    return failed;
}
