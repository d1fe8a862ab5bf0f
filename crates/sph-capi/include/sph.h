/*
 * sph.h - C API of sph-core: the SP-H modified Smith predictor (Mehallel et
 * al., Actuators 2024, 13, 46) with the friction compensator of eq. 38 and
 * output saturation, for DC-motor actuators with delay.
 *
 * Hand-written to match crates/sph-capi/src (a Rust test checks the
 * constants and struct sizes). Link libsph_capi.a, built by
 *   cargo build -p sph-capi --release                       (host; add -lpthread -ldl -lm)
 *   cargo build -p sph-capi --release --target thumbv7em-none-eabihf \
 *       --no-default-features --features panic-handler      (Cortex-M4F, hard-float ABI)
 *
 * Delay-line capacity: the controller holds sph_capacity() past inputs, 16 by
 * default, 32 or 64 when the library is built with the cargo feature
 * delay-line-32 or delay-line-64 (add `--features delay-line-32`). A model
 * delay delay_s at sample time ts_s needs ceil(delay_s / ts_s) samples
 * (sph_delay_samples); a longer one is SPH_ERR_EXCEEDS_CAPACITY. The state
 * (SPH_STATE_SIZE) is the same size for every capacity.
 *
 * Units: angles are motor-shaft radians (a wheel angle times the gear ratio),
 * voltages volts at the servo-amplifier input, times seconds.
 *
 * No allocation: the caller owns the state (static, stack or heap). One
 * state per motor; a state must not be used from two contexts at once.
 * The step functions use f32 add/multiply/compare only (no division, no
 * library calls; scripts/firmware counts their instructions on a
 * Cortex-M4F); call one of them once per sample period. sph_sph_init does the
 * f64 design work (soft-float on an M4F); sph_sph_init_coeffs builds the same
 * controller from coefficients computed on the host (sph_sph_coeffs, or the
 * initialiser `sph-sim export CONFIG --c` writes) with float operations only:
 * no double, no division, no libm on the target.
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#ifndef SPH_H
#define SPH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this ABI: sph_abi_version() must return it. */
#define SPH_ABI_VERSION 2u

/* Size of sph_sph_t in bytes; 8-byte aligned. */
#define SPH_STATE_SIZE 640u

/* Result codes. */
#define SPH_OK 0
#define SPH_ERR_NOT_FINITE (-1)       /* a parameter is NaN or infinite */
#define SPH_ERR_NOT_POSITIVE (-2)     /* a parameter must be > 0 */
#define SPH_ERR_NEGATIVE (-3)         /* a parameter must be >= 0 */
#define SPH_ERR_EXCEEDS_CAPACITY (-4) /* model delay needs more than sph_capacity() samples */
#define SPH_ERR_UNSTABLE (-5)         /* the design gives an unstable loop */
#define SPH_ERR_OUT_OF_RANGE (-6)     /* a parameter is out of range */
#define SPH_ERR_NULL_POINTER (-7)     /* a pointer argument is NULL */
#define SPH_ERR_BAD_ENUM (-8)         /* unknown h_method / friction_in_band */
#define SPH_ERR_NOT_INITIALISED (-9)  /* state not initialised by sph_sph_init(_coeffs) */

/* sph_config_t.h_method: discretisation of H(s) = k s / (1 + lambda s). */
#define SPH_H_TUSTIN 0
#define SPH_H_BACKWARD_EULER 1
#define SPH_H_MATCHED_POLE 2

/* sph_config_t.friction_in_band: compensator output inside |e| <= e_min. */
#define SPH_IN_BAND_ZERO 0      /* zero (sp-pid) */
#define SPH_IN_BAND_HOLD_LAST 1 /* hold the last output (eq. 38 as printed) */
#define SPH_IN_BAND_HOLD_LOAD 2 /* hold the load voltage -d_hat */
#define SPH_IN_BAND_HOLD_LOAD_PULSE 3 /* hold -d_hat; pulse out of stiction (default) */

/* sph_fault_t.last: why the input stage refused a sample. */
#define SPH_FAULT_NONE 0
#define SPH_FAULT_NON_FINITE_REFERENCE 1
#define SPH_FAULT_NON_FINITE_MEASUREMENT 2
#define SPH_FAULT_ENCODER_JUMP 3     /* moved further than the motor can in a sample */
#define SPH_FAULT_NON_FINITE_STATE 4 /* a state went non-finite: re-initialised */
#define SPH_FAULT_STALL 5 /* no encoder edge under strain: voltage limited until an edge */

/* Opaque controller state. Do not touch its bytes. */
typedef struct sph_sph {
    uint64_t opaque[SPH_STATE_SIZE / 8u];
} sph_sph_t;

/* Controller design. Fill it with sph_config_paper_exact() and adjust. */
typedef struct sph_config {
    double a;                  /* model gain A0, rad/(V s^2) */
    double b;                  /* model pole B0, 1/s */
    double delay_s;            /* model delay L0, s (at most sph_capacity() samples) */
    double ts_s;               /* sample time, s */
    double kp;                 /* C(s) proportional gain, V/rad */
    double kd;                 /* C(s) derivative gain, V s/rad */
    double tf_s;               /* C(s) derivative filter time constant, s */
    double lambda_s;           /* H(s) time constant, s */
    double output_limit_v;     /* saturation +-V, V */
    double friction_min_v;     /* eq. 38 minimum kick V_f^min, V */
    double friction_coulomb_v; /* eq. 38 Coulomb offset V_f^K, V */
    double friction_band_rad;  /* eq. 38 error band e_min, rad */
    int32_t h_method;          /* SPH_H_* */
    int32_t friction_enabled;  /* non-zero: compensator on */
    int32_t friction_in_band;  /* SPH_IN_BAND_* */
    int32_t reserved;          /* set to 0 */
} sph_config_t;

/* Run-time coefficients of the controller (SP-H and its drive), float only:
 * what sph_sph_init_coeffs builds the controller from. Computed on the host
 * by sph_sph_coeffs() or written by `sph-sim export CONFIG --c`. */
typedef struct sph_sph_coeffs {
    float phi12;              /* predictor: Phi12, s */
    float phi22;              /* predictor: Phi22 = exp(-B0 Ts), in [0, 1] */
    float g_th;               /* predictor: Gamma_theta of a sample, rad/V */
    float g_om;               /* predictor: Gamma_omega of a sample, rad/(V s) */
    float ga_th;              /* predictor: weight of u[k-whole] on theta, rad/V */
    float ga_om;              /* predictor: weight of u[k-whole] on omega, rad/(V s) */
    float gb_th;              /* predictor: weight of u[k-whole-1] on theta, rad/V */
    float gb_om;              /* predictor: weight of u[k-whole-1] on omega, rad/(V s) */
    uint32_t delay_whole;     /* whole samples of the model delay (< sph_capacity()) */
    float output_limit_v;     /* SP-H's own output limit, V (> 0) */
    float max_increment_rad;  /* input stage's jump limit per sample, rad (INFINITY: none) */
    float kp;                 /* C(z) proportional gain, V/rad (> 0) */
    float pd_a;               /* C(z) derivative pole, |pd_a| < 1 */
    float pd_b;               /* C(z) derivative gain, V/rad (0: P) */
    float h_a;                /* H(z) pole, |h_a| < 1 */
    float h_b;                /* H(z) gain, V/rad */
    float d_scale;            /* d_hat = d_scale * h */
    float drive_limit_v;      /* drive saturation +-V, V (> 0) */
    float friction_min_v;     /* eq. 38 V_f^min, V */
    float friction_coulomb_v; /* eq. 38 V_f^K, V */
    float friction_band_rad;  /* eq. 38 e_min, rad */
    int32_t friction_enabled; /* non-zero: compensator on */
    int32_t friction_in_band; /* SPH_IN_BAND_* */
    int32_t friction_rest_samples; /* samples without an edge: held (>= 1) */
} sph_sph_coeffs_t;

/* One sample from increments: exact for encoder counts however far the
 * robot drives (only error and increments are used by the control law). */
typedef struct sph_sample {
    float reference_rad;           /* theta*, rad (diagnostic only) */
    float measured_rad;            /* theta, rad (diagnostic only) */
    float error_rad;               /* theta* - theta, rad */
    float reference_increment_rad; /* theta*[k] - theta*[k-1], rad */
    float measured_increment_rad;  /* theta[k] - theta[k-1], rad */
} sph_sample_t;

/* Internal signals of the last step. */
typedef struct sph_signals {
    float reference_rad;          /* theta*, rad */
    float measured_rad;           /* theta, rad */
    float prediction_rad;         /* predicted delay-free output, rad */
    float model_error_rad;        /* m = theta - y_L, rad */
    float h_v;                    /* output of H, V */
    float command_v;              /* linear command V_r, V */
    float applied_v;              /* voltage applied, V */
    float linear_v;               /* linear-equivalent voltage fed to the models, V */
    float disturbance_estimate_v; /* input-disturbance estimate d_hat, V (climb: < 0) */
} sph_signals_t;

/* Fault state of the input stage and the drive. While active after a refused
 * sample, the steps output 0 V and leave the controller untouched; the next
 * valid sample resumes bumplessly. While stalled (last == SPH_FAULT_STALL),
 * the voltage is limited to +-V_f^min until the next encoder edge or reset. */
typedef struct sph_fault {
    int32_t active;   /* non-zero while the last sample was refused or stalled */
    uint32_t count;   /* refused samples since init (saturating) */
    int32_t last;     /* SPH_FAULT_* */
    int32_t reserved; /* 0 */
} sph_fault_t;

/* SPH_ABI_VERSION of the linked library. */
uint32_t sph_abi_version(void);

/* Samples the controller's delay line holds: 16, 32 or 64 (the library's
 * delay-line-* build feature). */
size_t sph_capacity(void);

/* The samples a model delay of delay_s at sample time ts_s needs the delay
 * line to hold, ceil(delay_s / ts_s), into *out: a design fits when
 * *out <= sph_capacity(). Returns SPH_OK or SPH_ERR_*. */
int32_t sph_delay_samples(double delay_s, double ts_s, uint32_t *out);

/* sizeof(sph_sph_t) as the library sees it (SPH_STATE_SIZE). */
size_t sph_sph_state_size(void);

/* Bytes of the state in use; the rest is padding for growth. */
size_t sph_sph_state_used(void);

/* Static description of a result code. */
const char *sph_strerror(int32_t code);

/* The paper's plant (Table 1) with its exact 53.9 ms delay, Ts = 25 ms,
 * paper tuning, friction compensator on (SPH_IN_BAND_HOLD_LOAD_PULSE). */
int32_t sph_config_paper_exact(sph_config_t *out);

/* The same with the 2-sample model delay that eq. 37's printed H implies. */
int32_t sph_config_paper(sph_config_t *out);

/* Builds the controller into *state (which may be uninitialised memory).
 * Returns SPH_OK or SPH_ERR_*; on error the state is marked uninitialised. */
int32_t sph_sph_init(sph_sph_t *state, const sph_config_t *config);

/* The run-time coefficients of *config (the double design work, as
 * sph_sph_init does it): a host computes them once, a target stores them.
 * Returns SPH_OK or SPH_ERR_*. */
int32_t sph_sph_coeffs(const sph_config_t *config, sph_sph_coeffs_t *out);

/* Builds the controller into *state from run-time coefficients, with float
 * operations only (no double, no division, no libm): the same controller
 * sph_sph_init builds from the config they were computed from. The record is
 * checked (finite values, a delay within sph_capacity(), limits > 0, stable
 * poles). Returns SPH_OK or SPH_ERR_*; on error the state is marked
 * uninitialised. */
int32_t sph_sph_init_coeffs(sph_sph_t *state, const sph_sph_coeffs_t *coeffs);

/* One sample from absolute angles (rad); returns the voltage to apply (V).
 * Returns 0 if state is NULL or not initialised, or if the sample is refused
 * (NaN/infinite input, encoder jump: see sph_sph_fault). Absolute float
 * angles lose resolution far from 0 (2e6 rad ~ 0.25 rad): prefer
 * sph_sph_step_counts. */
float sph_sph_step(sph_sph_t *state, float reference_rad, float measured_rad);

/* One sample from encoder pulses, exact however far the robot drives: the
 * reference is reference_counts + reference_frac pulses (0 <= frac < 1), the
 * measurement measured_counts pulses, each rad_per_count rad at the motor
 * (pi/2 for the paper's 4-pulse encoder). Returns the voltage to apply (V);
 * 0 as sph_sph_step does. */
float sph_sph_step_counts(sph_sph_t *state, int64_t reference_counts, float reference_frac,
                          int64_t measured_counts, float rad_per_count);

/* One prepared sample straight into the control law: no input stage (no NaN
 * or jump guard). Returns the voltage to apply (V), or 0 if a pointer is
 * NULL or the state is not initialised. */
float sph_sph_step_sample(sph_sph_t *state, const sph_sample_t *sample);

/* Copies the fault state of the input stage into *out. */
int32_t sph_sph_fault(const sph_sph_t *state, sph_fault_t *out);

/* Back to the state right after sph_sph_init. */
int32_t sph_sph_reset(sph_sph_t *state);

/* Copies the signals of the last step into *out. */
int32_t sph_sph_signals(const sph_sph_t *state, sph_signals_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SPH_H */
