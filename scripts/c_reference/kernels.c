/* Hand-written C of the engine's own algorithms, the yardstick of scripts/bench_engine.py --c-reference.
 *
 * The same arithmetic per realisation as simulator/engine/_kernels.py (exact_modal_chunk, rk4_chunk with
 * the three default outputs): GCC vector extensions, VW realisations per vector, the state held in
 * registers over the whole chunk (time loop inside the vector loop), OpenMP over vectors. Built by the
 * benchmark with -O3 -march=native -ffp-contract=fast (FMA contraction only, no other fast-math).
 * Flop per realisation-step (mul and add counted apart, as the FMA units do them in one):
 *   exact modal: 3 outputs x 27 + 3 x 2 (sums of squares) + 12 x 7 (2x2 blocks and input) = 171;
 *   exact dense: 3 x 27 + 3 x 2 + 12 x 27 (the 12 x 12 map and input) = 411;
 *   rk4: 4 stages x 6 x 27 + 3 x 12 x 2 (stage states) + 12 x 7 (update) + 87 (outputs) = 891.
 */
#include <stdint.h>
#include <string.h>

#ifndef VW
#define VW 4
#endif
typedef double vd __attribute__((vector_size(VW * 8), aligned(8)));

static inline vd load(const double *p) { vd v; memcpy(&v, p, sizeof v); return v; }
static inline void store(double *p, vd v) { memcpy(p, &v, sizeof v); }

/* z (12, L): modal state, advanced in place; eta (rows, L), front at row k + n_a, rear at row k;
   lam, gz (12, 2); ct (3, 12); dw (3, 2); out (n_steps, 3, L) or NULL; sumsq (3, L) accumulated. */
void exact_modal(int64_t L, int64_t n_steps, int64_t n_a, const double *eta, double *z, const double *lam,
                 const double *gz, const double *ct, const double *dw, double *out, double *sumsq, int threads)
{
    /* the coefficients broadcast once into vectors: the FMAs then take them as memory operands
       (one fused load each, as the numba kernels' code does) instead of a broadcast per use */
    vd LAM[24], GZ[24], CT[36], DW[6];
    for (int i = 0; i < 24; i++) { LAM[i] = (vd){} + lam[i]; GZ[i] = (vd){} + gz[i]; }
    for (int i = 0; i < 36; i++) CT[i] = (vd){} + ct[i];
    for (int i = 0; i < 6; i++) DW[i] = (vd){} + dw[i];
    #pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t v = 0; v < L / VW; v++) {
        const int64_t o = v * VW;
        vd s[12], q0, q1, q2;
        for (int i = 0; i < 12; i++) s[i] = load(z + i * L + o);
        q0 = load(sumsq + o); q1 = load(sumsq + L + o); q2 = load(sumsq + 2 * L + o);
        for (int64_t k = 0; k < n_steps; k++) {
            const vd uf = load(eta + (k + n_a) * L + o), ur = load(eta + k * L + o);
            vd y[3];
            for (int j = 0; j < 3; j++) {
                vd a = CT[j * 12] * s[0];
                for (int i = 1; i < 12; i++) a += CT[j * 12 + i] * s[i];
                y[j] = a + DW[j * 2] * uf + DW[j * 2 + 1] * ur;
            }
            q0 += y[0] * y[0]; q1 += y[1] * y[1]; q2 += y[2] * y[2];
            if (out) for (int j = 0; j < 3; j++) store(out + (k * 3 + j) * L + o, y[j]);
            vd t[12];
            for (int i = 0; i < 12; i++) {
                const int b = i & ~1;
                t[i] = LAM[i * 2] * s[b] + LAM[i * 2 + 1] * s[b + 1] + GZ[i * 2] * uf + GZ[i * 2 + 1] * ur;
            }
            for (int i = 0; i < 12; i++) s[i] = t[i];
        }
        for (int i = 0; i < 12; i++) store(z + i * L + o, s[i]);
        store(sumsq + o, q0); store(sumsq + L + o, q1); store(sumsq + 2 * L + o, q2);
    }
}

/* The dense fallback: w (12, L) = x - g1 u, advanced in place; phi (12, 12), gw (12, 2); c (3, 12),
   dw (3, 2): y = c w + dw u, w <- phi w + gw u. */
void exact_dense(int64_t L, int64_t n_steps, int64_t n_a, const double *eta, double *w, const double *phi,
                 const double *gw, const double *c, const double *dw, double *out, double *sumsq, int threads)
{
    vd PHI[144], GW[24], C[36], DW[6];
    for (int i = 0; i < 144; i++) PHI[i] = (vd){} + phi[i];
    for (int i = 0; i < 24; i++) GW[i] = (vd){} + gw[i];
    for (int i = 0; i < 36; i++) C[i] = (vd){} + c[i];
    for (int i = 0; i < 6; i++) DW[i] = (vd){} + dw[i];
    #pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t v = 0; v < L / VW; v++) {
        const int64_t o = v * VW;
        vd s[12], q0, q1, q2;
        for (int i = 0; i < 12; i++) s[i] = load(w + i * L + o);
        q0 = load(sumsq + o); q1 = load(sumsq + L + o); q2 = load(sumsq + 2 * L + o);
        for (int64_t k = 0; k < n_steps; k++) {
            const vd uf = load(eta + (k + n_a) * L + o), ur = load(eta + k * L + o);
            vd y[3];
            for (int j = 0; j < 3; j++) {
                vd a = C[j * 12] * s[0];
                for (int i = 1; i < 12; i++) a += C[j * 12 + i] * s[i];
                y[j] = a + DW[j * 2] * uf + DW[j * 2 + 1] * ur;
            }
            q0 += y[0] * y[0]; q1 += y[1] * y[1]; q2 += y[2] * y[2];
            if (out) for (int j = 0; j < 3; j++) store(out + (k * 3 + j) * L + o, y[j]);
            vd t[12];
            for (int i = 0; i < 12; i++) {
                vd a = PHI[i * 12] * s[0];
                for (int j = 1; j < 12; j++) a += PHI[i * 12 + j] * s[j];
                t[i] = a + GW[i * 2] * uf + GW[i * 2 + 1] * ur;
            }
            for (int i = 0; i < 12; i++) s[i] = t[i];
        }
        for (int i = 0; i < 12; i++) store(w + i * L + o, s[i]);
        store(sumsq + o, q0); store(sumsq + L + o, q1); store(sumsq + 2 * L + o, q2);
    }
}

/* x (12, L) = [q, q'] advanced in place; eta (rows, L) on the half-step grid (front 2k + n_a, rear 2k);
   ka, ca (6, 6), bv (6, 2); c (3, 12), d (3, 2); out, sumsq as above. */
void rk4(int64_t L, int64_t n_steps, int64_t n_a, const double *eta, double *x, const double *ka, const double *ca,
         const double *bv, const double *c, const double *d, double dt, double *out, double *sumsq, int threads)
{
    const double h = dt, h2 = 0.5 * dt, h6 = dt / 6.0;
    vd KA[36], CA[36], BV[12], C[36], D[6];
    for (int i = 0; i < 36; i++) { KA[i] = (vd){} + ka[i]; CA[i] = (vd){} + ca[i]; C[i] = (vd){} + c[i]; }
    for (int i = 0; i < 12; i++) BV[i] = (vd){} + bv[i];
    for (int i = 0; i < 6; i++) D[i] = (vd){} + d[i];
    #pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t v = 0; v < L / VW; v++) {
        const int64_t o = v * VW;
        vd q[6], p[6], s0, s1, s2;
        for (int i = 0; i < 6; i++) { q[i] = load(x + i * L + o); p[i] = load(x + (i + 6) * L + o); }
        s0 = load(sumsq + o); s1 = load(sumsq + L + o); s2 = load(sumsq + 2 * L + o);
        for (int64_t k = 0; k < n_steps; k++) {
            const vd uf0 = load(eta + (2 * k + n_a) * L + o), ur0 = load(eta + 2 * k * L + o);
            const vd ufh = load(eta + (2 * k + 1 + n_a) * L + o), urh = load(eta + (2 * k + 1) * L + o);
            const vd uf1 = load(eta + (2 * k + 2 + n_a) * L + o), ur1 = load(eta + (2 * k + 2) * L + o);
            vd y[3];
            for (int j = 0; j < 3; j++) {
                vd a = C[j * 12] * q[0];
                for (int i = 1; i < 6; i++) a += C[j * 12 + i] * q[i];
                for (int i = 0; i < 6; i++) a += C[j * 12 + 6 + i] * p[i];
                y[j] = a + D[j * 2] * uf0 + D[j * 2 + 1] * ur0;
            }
            s0 += y[0] * y[0]; s1 += y[1] * y[1]; s2 += y[2] * y[2];
            if (out) for (int j = 0; j < 3; j++) store(out + (k * 3 + j) * L + o, y[j]);
            vd a1[6], a2[6], a3[6], a4[6], Q[6], V2[6], V3[6], V4[6];
#define ACCEL(A, QQ, VV, UF, UR)                                                  \
            for (int i = 0; i < 6; i++) {                                        \
                vd a = KA[i * 6] * QQ[0];                                        \
                for (int j = 1; j < 6; j++) a += KA[i * 6 + j] * QQ[j];          \
                for (int j = 0; j < 6; j++) a += CA[i * 6 + j] * VV[j];          \
                A[i] = a + BV[i * 2] * UF + BV[i * 2 + 1] * UR;                  \
            }
            ACCEL(a1, q, p, uf0, ur0)
            for (int i = 0; i < 6; i++) { Q[i] = q[i] + h2 * p[i]; V2[i] = p[i] + h2 * a1[i]; }
            ACCEL(a2, Q, V2, ufh, urh)
            for (int i = 0; i < 6; i++) { Q[i] = q[i] + h2 * V2[i]; V3[i] = p[i] + h2 * a2[i]; }
            ACCEL(a3, Q, V3, ufh, urh)
            for (int i = 0; i < 6; i++) { Q[i] = q[i] + h * V3[i]; V4[i] = p[i] + h * a3[i]; }
            ACCEL(a4, Q, V4, uf1, ur1)
#undef ACCEL
            for (int i = 0; i < 6; i++) {
                q[i] = q[i] + h6 * (p[i] + 2.0 * V2[i] + 2.0 * V3[i] + V4[i]);
                p[i] = p[i] + h6 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
            }
        }
        for (int i = 0; i < 6; i++) { store(x + i * L + o, q[i]); store(x + (i + 6) * L + o, p[i]); }
        store(sumsq + o, s0); store(sumsq + L + o, s1); store(sumsq + 2 * L + o, s2);
    }
}

/* The machine's FP64 peak: 12 independent chains of vector FMA per thread (enough to cover the FMA
   latency on both pipes), held in registers, n iterations; returns a checksum so that nothing is
   optimised away. */
double fma_peak(int64_t n, int threads)
{
    double total = 0.0;
    #pragma omp parallel num_threads(threads) reduction(+:total)
    {
        const vd b = (vd){} + 0.999999, c = (vd){} + 1e-7;
        vd a0 = (vd){} + 1.00, a1 = (vd){} + 1.01, a2 = (vd){} + 1.02, a3 = (vd){} + 1.03, a4 = (vd){} + 1.04,
           a5 = (vd){} + 1.05, a6 = (vd){} + 1.06, a7 = (vd){} + 1.07, a8 = (vd){} + 1.08, a9 = (vd){} + 1.09,
           a10 = (vd){} + 1.10, a11 = (vd){} + 1.11;
        for (int64_t k = 0; k < n; k++) {
            a0 = a0 * b + c; a1 = a1 * b + c; a2 = a2 * b + c; a3 = a3 * b + c; a4 = a4 * b + c; a5 = a5 * b + c;
            a6 = a6 * b + c; a7 = a7 * b + c; a8 = a8 * b + c; a9 = a9 * b + c; a10 = a10 * b + c; a11 = a11 * b + c;
        }
        const vd s = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7)) + ((a8 + a9) + (a10 + a11));
        for (int i = 0; i < VW; i++) total += s[i];
    }
    return total;
}
