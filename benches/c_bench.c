/* ns per evaluation (every output) of generated C: build with one generated file, e.g.
 *   cc -O2 -Igenerated/c -DNAME=altitude_eval benches/c_bench.c generated/c/altitude_eval.c -lm -o c_bench && ./c_bench
 *   cc -O2 -Itests/golden -DNAME=mamdani3_eval benches/c_bench.c tests/golden/mamdani3_eval.c -lm -o c_bench && ./c_bench
 * Inputs sweep the first two inputs' ranges (read from the header comment is not needed:
 * out-of-range inputs are clamped, so a wide sweep exercises edges and interior). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define STR2(a) #a
#define STR(a) STR2(a)
#include STR(NAME.h)

int main(void)
{
    enum { N = 1024, REPS = 200 };
    float out[32]; /* at most 32 outputs (anfis::fis::MAX_OUTPUTS) */
    static float in[N][8];
    struct timespec t0, t1;
    volatile float sink = 0.0f;
    int i, r;
    for (i = 0; i < N; ++i) {
        int k;
        for (k = 0; k < 8; ++k) {
            in[i][k] = (float)((i * (k + 3)) % 97) / 97.0f * 10.0f - 5.0f;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (r = 0; r < REPS; ++r) {
        for (i = 0; i < N; ++i) {
            CAT(NAME, _eval_all)(in[i], out);
            sink += out[0];
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("%s: %.1f ns per evaluation\n", STR(NAME),
           ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / ((double)N * REPS));
    (void)sink;
    return 0;
}
