/*
 * C test of the sph C API: links libsph_capi.a and checks sph_sph_step
 * (and sph_sph_step_sample, reset, signals, errors) against the values
 * sph-core computed in Rust (vectors.h), bit for bit.
 *
 * Built twice by scripts/firmware: with the host gcc (platform_host.c) and
 * with arm-none-eabi-gcc for the Cortex-M4F (arm/startup.c, semihosting),
 * run under QEMU mps2-an386. Freestanding: no libc calls here, so the same
 * file serves both.
 *
 * Also reports how many bytes of the opaque state the steps ever change:
 * an outside measurement of the controller's mutable state.
 */
#include <stddef.h>
#include <stdint.h>

#include "sph.h"
#include "vectors.h"
#include "coeffs_paper.h" /* written by `sph-sim export --c` (sph_design::export) */

/* Provided by the platform file. */
void platform_write(const char *s);
void platform_exit(int failed);

static int failures;
static int checks;

static void put(const char *s) { platform_write(s); }

static void put_u(uint32_t v) {
    char buf[12];
    int i = 11;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u && i > 0);
    put(&buf[i]);
}

static void put_i(int32_t v) {
    if (v < 0) {
        put("-");
        put_u((uint32_t)(-(v + 1)) + 1u);
    } else {
        put_u((uint32_t)v);
    }
}

static void put_hex(uint32_t v) {
    char buf[11];
    static const char digits[] = "0123456789abcdef";
    int i;
    buf[0] = '0';
    buf[1] = 'x';
    for (i = 0; i < 8; i++) {
        buf[2 + i] = digits[(v >> (28 - 4 * i)) & 0xfu];
    }
    buf[10] = '\0';
    put(buf);
}

static uint32_t bits(float f) {
    union {
        float f;
        uint32_t u;
    } x;
    x.f = f;
    return x.u;
}

static float from_bits(uint32_t u) {
    union {
        float f;
        uint32_t u;
    } x;
    x.u = u;
    return x.f;
}

static void check(int ok, const char *what) {
    checks++;
    if (!ok) {
        failures++;
        put("FAIL: ");
        put(what);
        put("\n");
    }
}

static void check_eq_i(int32_t got, int32_t want, const char *what) {
    checks++;
    if (got != want) {
        failures++;
        put("FAIL: ");
        put(what);
        put(": got ");
        put_i(got);
        put(", want ");
        put_i(want);
        put("\n");
    }
}

static void check_bits(float got, uint32_t want, const char *what, int step) {
    checks++;
    if (bits(got) != want) {
        failures++;
        put("FAIL: ");
        put(what);
        if (step >= 0) {
            put(" step ");
            put_i(step);
        }
        put(": got ");
        put_hex(bits(got));
        put(", want ");
        put_hex(want);
        put("\n");
    }
}

/* The state lives in static storage, as in most firmware. */
static sph_sph_t state;
static unsigned char initial[SPH_STATE_SIZE];
static unsigned char changed[SPH_STATE_SIZE];

static const unsigned char *state_bytes(void) { return (const unsigned char *)&state; }

static void snapshot(void) {
    size_t i;
    for (i = 0; i < SPH_STATE_SIZE; i++) {
        initial[i] = state_bytes()[i];
        changed[i] = 0;
    }
}

static void mark_changes(void) {
    size_t i;
    for (i = 0; i < SPH_STATE_SIZE; i++) {
        if (state_bytes()[i] != initial[i]) {
            changed[i] = 1;
        }
    }
}

static void run_vectors(const char *what) {
    int k;
    for (k = 0; k < SPH_VEC_STEPS; k++) {
        float v = sph_sph_step(&state, from_bits(sph_vec_reference[k]),
                               from_bits(sph_vec_measured[k]));
        check_bits(v, sph_vec_applied[k], what, k);
        mark_changes();
    }
}

static void check_last_signals(void) {
    sph_signals_t s;
    check_eq_i(sph_sph_signals(&state, &s), SPH_OK, "sph_sph_signals");
    check_bits(s.prediction_rad, SPH_VEC_LAST_PREDICTION, "signals.prediction_rad", -1);
    check_bits(s.model_error_rad, SPH_VEC_LAST_MODEL_ERROR, "signals.model_error_rad", -1);
    check_bits(s.h_v, SPH_VEC_LAST_H, "signals.h_v", -1);
    check_bits(s.command_v, SPH_VEC_LAST_COMMAND, "signals.command_v", -1);
    check_bits(s.linear_v, SPH_VEC_LAST_LINEAR, "signals.linear_v", -1);
    check_bits(s.disturbance_estimate_v, SPH_VEC_LAST_D_HAT, "signals.disturbance_estimate_v", -1);
    check_bits(s.applied_v, sph_vec_applied[SPH_VEC_STEPS - 1], "signals.applied_v", -1);
}

static void test_layout(void) {
    check(sph_abi_version() == SPH_ABI_VERSION, "sph_abi_version() == SPH_ABI_VERSION");
    check(sph_sph_state_size() == SPH_STATE_SIZE, "sph_sph_state_size() == SPH_STATE_SIZE");
    check(sizeof(sph_sph_t) == SPH_STATE_SIZE, "sizeof(sph_sph_t) == SPH_STATE_SIZE");
    check(_Alignof(sph_sph_t) == 8, "_Alignof(sph_sph_t) == 8");
    check(sph_sph_state_used() <= SPH_STATE_SIZE, "state used <= SPH_STATE_SIZE");
    check(sph_capacity() >= 16u, "sph_capacity() >= 16");
    check(sizeof(sph_config_t) == SPH_RUST_SIZEOF_CONFIG, "sizeof(sph_config_t)");
    check(sizeof(sph_sample_t) == SPH_RUST_SIZEOF_SAMPLE, "sizeof(sph_sample_t)");
    check(sizeof(sph_signals_t) == SPH_RUST_SIZEOF_SIGNALS, "sizeof(sph_signals_t)");
    check(sizeof(sph_fault_t) == SPH_RUST_SIZEOF_FAULT, "sizeof(sph_fault_t)");
    check(sizeof(sph_sph_coeffs_t) == SPH_RUST_SIZEOF_COEFFS, "sizeof(sph_sph_coeffs_t)");
    check(offsetof(sph_config_t, h_method) == SPH_RUST_OFFSETOF_CONFIG_H_METHOD,
          "offsetof(sph_config_t, h_method)");
    check(offsetof(sph_config_t, reserved) == SPH_RUST_OFFSETOF_CONFIG_RESERVED,
          "offsetof(sph_config_t, reserved)");
    check(offsetof(sph_signals_t, disturbance_estimate_v) == SPH_RUST_OFFSETOF_SIGNALS_D_HAT,
          "offsetof(sph_signals_t, disturbance_estimate_v)");
}

static void test_errors(void) {
    sph_config_t cfg;
    sph_sph_t bad;
    size_t i;
    unsigned char *b = (unsigned char *)&bad;
    for (i = 0; i < sizeof bad; i++) {
        b[i] = 0;
    }
    check(sph_sph_step(&bad, 1.0f, 0.0f) == 0.0f, "step on a zeroed state returns 0");
    check_eq_i(sph_sph_reset(&bad), SPH_ERR_NOT_INITIALISED, "reset of a zeroed state");
    check(sph_sph_step(NULL, 1.0f, 0.0f) == 0.0f, "step on NULL returns 0");
    check(sph_sph_step_sample(&state, NULL) == 0.0f, "step_sample with NULL sample returns 0");
    check_eq_i(sph_config_paper_exact(NULL), SPH_ERR_NULL_POINTER, "paper_exact(NULL)");
    check_eq_i(sph_config_paper_exact(&cfg), SPH_OK, "paper_exact");
    check_eq_i(sph_sph_init(NULL, &cfg), SPH_ERR_NULL_POINTER, "init(NULL, cfg)");
    check_eq_i(sph_sph_init(&bad, NULL), SPH_ERR_NULL_POINTER, "init(state, NULL)");
    cfg.ts_s = 0.0;
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_ERR_NOT_POSITIVE, "init with ts_s = 0");
    sph_config_paper_exact(&cfg);
    cfg.delay_s = cfg.ts_s * (double)sph_capacity() + 0.01;
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_ERR_EXCEEDS_CAPACITY,
               "init with a delay one sample beyond sph_capacity()");
    {
        uint32_t need = 0u;
        check_eq_i(sph_delay_samples(cfg.delay_s, cfg.ts_s, &need), SPH_OK, "sph_delay_samples");
        check(need == (uint32_t)sph_capacity() + 1u, "sph_delay_samples = capacity + 1");
        check_eq_i(sph_delay_samples(0.12, 0.025, &need), SPH_OK, "sph_delay_samples(0.12, 0.025)");
        check(need == 5u, "0.12 s at 25 ms needs 5 samples");
        check_eq_i(sph_delay_samples(0.1, 0.025, NULL), SPH_ERR_NULL_POINTER,
                   "sph_delay_samples(..., NULL)");
    }
    cfg.delay_s = cfg.ts_s * (double)sph_capacity();
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_OK, "init with a delay of exactly sph_capacity()");
    sph_config_paper_exact(&cfg);
    cfg.a = 500.0;
    cfg.b = 8.0;
    cfg.delay_s = 0.12;
    cfg.output_limit_v = 12.0;
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_OK, "init with A = 500, B = 8, L = 0.12 s");
    sph_config_paper_exact(&cfg);
    cfg.delay_s = 0.2;
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_OK, "init with an 8-sample delay");
    sph_config_paper_exact(&cfg);
    cfg.friction_in_band = 9;
    check_eq_i(sph_sph_init(&bad, &cfg), SPH_ERR_BAD_ENUM, "init with a bad in-band rule");
    check(sph_sph_step(&bad, 1.0f, 0.0f) == 0.0f, "step after a failed init returns 0");
    check(sph_strerror(SPH_ERR_EXCEEDS_CAPACITY) != NULL, "sph_strerror");
    sph_config_paper(&cfg);
    check(cfg.delay_s == 0.05 && cfg.ts_s == 0.025, "sph_config_paper: 2-sample model delay");
    {
        sph_sph_coeffs_t k = sph_paper_coeffs;
        check_eq_i(sph_sph_coeffs(NULL, &k), SPH_ERR_NULL_POINTER, "sph_sph_coeffs(NULL, k)");
        check_eq_i(sph_sph_init_coeffs(NULL, &k), SPH_ERR_NULL_POINTER, "init_coeffs(NULL, k)");
        check_eq_i(sph_sph_init_coeffs(&bad, NULL), SPH_ERR_NULL_POINTER, "init_coeffs(state, NULL)");
        k.friction_in_band = 9;
        check_eq_i(sph_sph_init_coeffs(&bad, &k), SPH_ERR_BAD_ENUM, "init_coeffs with a bad rule");
        k = sph_paper_coeffs;
        k.delay_whole = (uint32_t)sph_capacity();
        check_eq_i(sph_sph_init_coeffs(&bad, &k), SPH_ERR_EXCEEDS_CAPACITY,
                   "init_coeffs with capacity + 1 samples");
        k = sph_paper_coeffs;
        k.h_a = 1.5f;
        check_eq_i(sph_sph_init_coeffs(&bad, &k), SPH_ERR_UNSTABLE, "init_coeffs with |h_a| > 1");
        k = sph_paper_coeffs;
        k.kp = from_bits(0x7fc00000u);
        check_eq_i(sph_sph_init_coeffs(&bad, &k), SPH_ERR_NOT_FINITE, "init_coeffs with kp = NaN");
        check(sph_sph_step(&bad, 1.0f, 0.0f) == 0.0f, "step after a failed init_coeffs returns 0");
    }
}

/* The controller from coefficients: those sph_sph_coeffs computes and the
 * exported initialiser are the same bits, and both run the vectors exactly. */
static void test_coeffs(const sph_config_t *cfg) {
    sph_sph_coeffs_t k;
    size_t i;
    const unsigned char *a = (const unsigned char *)&k;
    const unsigned char *b = (const unsigned char *)&sph_paper_coeffs;
    int same = 1;
    check_eq_i(sph_sph_coeffs(cfg, &k), SPH_OK, "sph_sph_coeffs");
    for (i = 0; i < sizeof k; i++) {
        same &= a[i] == b[i];
    }
    check(same, "sph_sph_coeffs(paper_exact) == the exported sph_paper_coeffs, bit for bit");
    check_eq_i(sph_sph_init_coeffs(&state, &k), SPH_OK, "sph_sph_init_coeffs");
    run_vectors("sph_sph_step after sph_sph_init_coeffs");
    check_last_signals();
    check_eq_i(sph_sph_init_coeffs(&state, &sph_paper_coeffs), SPH_OK,
               "sph_sph_init_coeffs(exported initialiser)");
    run_vectors("sph_sph_step from the exported initialiser");
    check_last_signals();
}

int main(void) {
    sph_config_t cfg;
    size_t i, n_changed = 0;
    int k;
    float prev_r = 0.0f, prev_y = 0.0f;

    test_layout();

    check_eq_i(sph_config_paper_exact(&cfg), SPH_OK, "sph_config_paper_exact");
    check(cfg.ts_s == 0.025 && cfg.delay_s == 0.0539 && cfg.friction_enabled != 0 &&
              cfg.friction_in_band == SPH_IN_BAND_HOLD_LOAD_PULSE,
          "paper_exact defaults");
    check_eq_i(sph_sph_init(&state, &cfg), SPH_OK, "sph_sph_init");
    snapshot();

    /* 1. The vectors through sph_sph_step. */
    run_vectors("sph_sph_step");
    check_last_signals();

    /* 2. After a reset: the same again. */
    check_eq_i(sph_sph_reset(&state), SPH_OK, "sph_sph_reset");
    run_vectors("sph_sph_step after reset");
    check_last_signals();

    /* 3. sph_sph_step_sample with increments formed in float. */
    check_eq_i(sph_sph_reset(&state), SPH_OK, "sph_sph_reset");
    for (k = 0; k < SPH_VEC_STEPS; k++) {
        sph_sample_t s;
        float r = from_bits(sph_vec_reference[k]);
        float y = from_bits(sph_vec_measured[k]);
        s.reference_rad = r;
        s.measured_rad = y;
        s.error_rad = r - y;
        s.reference_increment_rad = k == 0 ? 0.0f : r - prev_r;
        s.measured_increment_rad = k == 0 ? 0.0f : y - prev_y;
        prev_r = r;
        prev_y = y;
        check_bits(sph_sph_step_sample(&state, &s), sph_vec_applied[k], "sph_sph_step_sample", k);
        mark_changes();
    }

    /* 4. sph_sph_step_counts with encoder pulses. */
    check_eq_i(sph_sph_reset(&state), SPH_OK, "sph_sph_reset");
    for (k = 0; k < SPH_VEC_STEPS; k++) {
        float v = sph_sph_step_counts(&state, sph_vec_reference_counts[k],
                                      from_bits(sph_vec_reference_frac[k]),
                                      sph_vec_measured_counts[k], from_bits(SPH_VEC_RAD_PER_COUNT));
        check_bits(v, sph_vec_applied_counts[k], "sph_sph_step_counts", k);
        mark_changes();
    }
    for (i = 0; i < SPH_STATE_SIZE; i++) {
        n_changed += changed[i];
    }

    /* 4b. The same controller from coefficients (no double on the target). */
    test_coeffs(&cfg);

    /* 5. Faults: a NaN reference and an encoder jump are refused (0 V),
     * the next valid sample resumes. */
    {
        sph_fault_t f;
        check_eq_i(sph_sph_fault(&state, &f), SPH_OK, "sph_sph_fault");
        check(f.active == 0 && f.count == 0 && f.last == SPH_FAULT_NONE, "no fault on the vectors");
        check(sph_sph_step(&state, from_bits(0x7fc00000u), 0.0f) == 0.0f, "NaN reference gives 0 V");
        sph_sph_fault(&state, &f);
        check(f.active != 0 && f.count == 1 && f.last == SPH_FAULT_NON_FINITE_REFERENCE,
              "NaN reference is a NON_FINITE_REFERENCE fault");
        (void)sph_sph_step_counts(&state, 200, 0.0f, 150, from_bits(SPH_VEC_RAD_PER_COUNT));
        sph_sph_fault(&state, &f);
        check(f.active == 0 && f.count == 1, "a valid sample clears the fault");
        check(sph_sph_step_counts(&state, 200, 0.0f, 100000, from_bits(SPH_VEC_RAD_PER_COUNT)) == 0.0f,
              "encoder jump gives 0 V");
        sph_sph_fault(&state, &f);
        check(f.active != 0 && f.count == 2 && f.last == SPH_FAULT_ENCODER_JUMP,
              "a 1e5-pulse jump is an ENCODER_JUMP fault");
        (void)sph_sph_step_counts(&state, 200, 0.0f, 150, from_bits(SPH_VEC_RAD_PER_COUNT));
        sph_sph_fault(&state, &f);
        check(f.active == 0 && f.count == 2, "a valid sample clears the fault");
        check_eq_i(sph_sph_fault(NULL, &f), SPH_ERR_NULL_POINTER, "sph_sph_fault(NULL)");
    }

    test_errors();

    put("c-test: ");
    put_i(checks - failures);
    put("/");
    put_i(checks);
    put(" checks passed; state bytes changed by the steps: ");
    put_u((uint32_t)n_changed);
    put(" of ");
    put_u((uint32_t)sph_sph_state_used());
    put(" used (");
    put_u((uint32_t)SPH_STATE_SIZE);
    put(" reserved); delay line: ");
    put_u((uint32_t)sph_capacity());
    put(" samples\n");
    platform_exit(failures != 0);
    return failures != 0;
}
