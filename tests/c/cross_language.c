/* The C leg of the cross-language test (tests/cross_language.rs): SP-H and
 * its drive from the committed paper record (coeffs_paper.h, what
 * `sph-sim export paper --c` writes), stepped through sph_sph_step_counts.
 *
 * stdin, one sample a line: reference_counts reference_frac_bits
 * measured_counts (the fraction as the hex bits of a float).
 * stdout, one line a sample: measured_counts and the hex bits of command_v,
 * applied_v, linear_v, h_v and disturbance_estimate_v. Exit status 1 on a
 * refused record or unreadable input. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "coeffs_paper.h"

static uint32_t bits(float x) {
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

int main(void) {
    static sph_sph_t ctl;
    int32_t rc = sph_sph_init_coeffs(&ctl, &sph_paper_coeffs);
    if (rc != SPH_OK) {
        fprintf(stderr, "sph_sph_init_coeffs: %s\n", sph_strerror(rc));
        return 1;
    }
    int64_t reference_counts, measured_counts;
    uint32_t frac_bits;
    int n;
    while ((n = scanf("%" SCNd64 " %" SCNx32 " %" SCNd64, &reference_counts, &frac_bits,
                      &measured_counts)) == 3) {
        float frac;
        memcpy(&frac, &frac_bits, sizeof frac);
        float applied = sph_sph_step_counts(&ctl, reference_counts, frac, measured_counts,
                                            SPH_PAPER_COEFFS_RAD_PER_COUNT);
        sph_signals_t s;
        rc = sph_sph_signals(&ctl, &s);
        if (rc != SPH_OK) {
            fprintf(stderr, "sph_sph_signals: %s\n", sph_strerror(rc));
            return 1;
        }
        printf("%" PRId64 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32
               "\n",
               measured_counts, bits(s.command_v), bits(applied), bits(s.linear_v), bits(s.h_v),
               bits(s.disturbance_estimate_v));
    }
    if (n != EOF) {
        fprintf(stderr, "cross_language: unreadable input line\n");
        return 1;
    }
    return 0;
}
