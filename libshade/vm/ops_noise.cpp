// noise(), pnoise(), cellnoise(): our own gradient noise with RenderMan's ranges.
//
// noise is Perlin-style gradient noise: a pseudo-random gradient at each integer
// lattice point (chosen by permutation tables built from a fixed seed), blended with
// the quintic fade 6t^5 - 15t^4 + 10t^3, in 1, 2, 3 and 4 dimensions. The signed value
// (about -1..1, zero at every lattice point) is mapped to 0..1 with mean 0.5, as RSL
// requires; colour/point/vector results use an independent table per component.
// pnoise wraps the lattice with the given integer periods. cellnoise is one uniform
// [0,1) value per integer cell. Values are not PRMan's (its tables are not public), so
// images with noise differ from PRMan's in detail, not in character.
#include "libshade/vm/vm_pvt.h"

#include <atomic>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace ribbon::vm {

namespace {

struct Tables {
    uint8_t perm[4][512];
    Tables() {
        for (int t = 0; t < 4; ++t) {
            uint8_t p[256];
            for (int i = 0; i < 256; ++i) p[i] = uint8_t(i);
            uint64_t state = 0x5eed0000ull + uint64_t(t) * 0x1234567ull;
            for (int i = 255; i > 0; --i) {
                state = hash64(state);
                int j = int(state % uint64_t(i + 1));
                std::swap(p[i], p[j]);
            }
            for (int i = 0; i < 512; ++i) perm[t][i] = p[i & 255];
        }
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

// floor() as an integer without a library call (SSE2 has no rounding instruction).
// Coordinates beyond +-2^30 (and NaN) are taken as 0: noise there has no meaning.
// A select, not a branch, so the batched loops vectorise.
inline int lattice(float& x) {
    x = (x > -1073741824.0f) & (x < 1073741824.0f) ? x : 0.0f;
    int i = int(x);
    i -= x < float(i);
    x -= float(i);
    return i;
}

inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }

// Lattice coordinate wrapped by a period (period <= 0: no wrap), as a table index.
inline int wrap(int i, int period) {
    if (period > 0) {
        i %= period;
        if (i < 0) i += period;
    }
    return i & 255;
}

inline float grad1(int h, float x) { return (float(h & 15) * (2.0f / 15.0f) - 1.0f) * x; }
inline float grad2(int h, float x, float y) {
    static const float g[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                  {0.70710678f, 0.70710678f}, {-0.70710678f, 0.70710678f},
                                  {0.70710678f, -0.70710678f}, {-0.70710678f, -0.70710678f}};
    const float* v = g[h & 7];
    return v[0] * x + v[1] * y;
}
// The 12 edge directions of a cube (4 of them repeated to fill 16 slots): two of x, y, z
// with signs, as selects (no branch, no table), so the batched form vectorises.
inline float grad3(int h, float x, float y, float z) {
    h &= 15;
    float a = h < 8 ? x : y;
    float b = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) ? -a : a) + ((h & 2) ? -b : b);
}

inline float grad4(int h, float x, float y, float z, float w) {
    // 32 directions (+-1, +-1, +-1, 0) and their permutations.
    h &= 31;
    float a = h < 24 ? x : y, b = h < 16 ? y : z, c = h < 8 ? z : w;
    return ((h & 1) ? -a : a) + ((h & 2) ? -b : b) + ((h & 4) ? -c : c);
}

struct Period {
    int p[4] = {0, 0, 0, 0};
};

float signed1(const uint8_t* P, float x, const Period& per) {
    int ix = lattice(x);
    int a = P[wrap(ix, per.p[0])], b = P[wrap(ix + 1, per.p[0])];
    return 2.0f * lerp(fade(x), grad1(a, x), grad1(b, x - 1.0f));
}

float signed2(const uint8_t* P, float x, float y, const Period& per) {
    int ix = lattice(x), iy = lattice(y);
    int x0 = wrap(ix, per.p[0]), x1 = wrap(ix + 1, per.p[0]);
    int y0 = wrap(iy, per.p[1]), y1 = wrap(iy + 1, per.p[1]);
    float u = fade(x), v = fade(y);
    float n00 = grad2(P[P[x0] + y0], x, y), n10 = grad2(P[P[x1] + y0], x - 1, y);
    float n01 = grad2(P[P[x0] + y1], x, y - 1), n11 = grad2(P[P[x1] + y1], x - 1, y - 1);
    return 1.4142f * lerp(v, lerp(u, n00, n10), lerp(u, n01, n11));
}

template <bool Periodic> float signed3(const uint8_t* P, float x, float y, float z, const Period& per) {
    int ix = lattice(x), iy = lattice(y), iz = lattice(z);
    int x0, x1, y0, y1, z0, z1;
    if (Periodic) {
        x0 = wrap(ix, per.p[0]), x1 = wrap(ix + 1, per.p[0]);
        y0 = wrap(iy, per.p[1]), y1 = wrap(iy + 1, per.p[1]);
        z0 = wrap(iz, per.p[2]), z1 = wrap(iz + 1, per.p[2]);
    } else {
        x0 = ix & 255, x1 = (ix + 1) & 255, y0 = iy & 255, y1 = (iy + 1) & 255, z0 = iz & 255, z1 = (iz + 1) & 255;
    }
    float u = fade(x), v = fade(y), w = fade(z);
    int a0 = P[x0], a1 = P[x1];
    int b00 = P[a0 + y0], b10 = P[a1 + y0], b01 = P[a0 + y1], b11 = P[a1 + y1];
    float n000 = grad3(P[b00 + z0], x, y, z), n100 = grad3(P[b10 + z0], x - 1, y, z);
    float n010 = grad3(P[b01 + z0], x, y - 1, z), n110 = grad3(P[b11 + z0], x - 1, y - 1, z);
    float n001 = grad3(P[b00 + z1], x, y, z - 1), n101 = grad3(P[b10 + z1], x - 1, y, z - 1);
    float n011 = grad3(P[b01 + z1], x, y - 1, z - 1), n111 = grad3(P[b11 + z1], x - 1, y - 1, z - 1);
    return 0.9f * lerp(w, lerp(v, lerp(u, n000, n100), lerp(u, n010, n110)),
                       lerp(v, lerp(u, n001, n101), lerp(u, n011, n111)));
}

// signed3<false> of `count` points at once, for `ntables` permutations (one per result
// component), the same values. Two forms, chosen once at run time (the build targets
// any x86-64): with AVX-512 VBMI a block of 16 points is one vector per coordinate and
// the 14 permutation look-ups per point and table are byte permutes of the 256-entry
// table held in four registers; elsewhere, loops over blocks of 16 points. All form
// the same floating-point operations in the same order as signed3, and this file is
// compiled with -ffp-contract=off (libshade/CMakeLists.txt: no fused multiply-adds), so
// every form gives the same bits.
constexpr int kMaxTables = 3;

// The portable form also as an AVX2 build of the same loops, picked at load time (GCC's
// function versions, which need the GNU C library's indirect functions): 1.4x faster on
// processors with AVX2 but not AVX-512 VBMI.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__GLIBC__)
#define RIBBON_NOISE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RIBBON_NOISE_CLONES
#endif

RIBBON_NOISE_CLONES
void signed3ManyPortable(const uint8_t* const* tables, int ntables, const float* xs, const float* ys,
                         const float* zs, int count, float* const* outs) {
    constexpr int B = 16;
    for (int start = 0; start < count; start += B) {
        const int m = std::min(B, count - start);
        float x[B], y[B], z[B], u[B], v[B], w[B];
        int ix[B], iy[B], iz[B];
        for (int k = 0; k < m; ++k) {
            x[k] = xs[start + k], y[k] = ys[start + k], z[k] = zs[start + k];
            ix[k] = lattice(x[k]), iy[k] = lattice(y[k]), iz[k] = lattice(z[k]);
            u[k] = fade(x[k]), v[k] = fade(y[k]), w[k] = fade(z[k]);
        }
        for (int t = 0; t < ntables; ++t) {
            const uint8_t* P = tables[t];
            int h[8][B];
            for (int k = 0; k < m; ++k) {
                int x0 = ix[k] & 255, x1 = (ix[k] + 1) & 255, y0 = iy[k] & 255, y1 = (iy[k] + 1) & 255;
                int z0 = iz[k] & 255, z1 = (iz[k] + 1) & 255;
                int a0 = P[x0], a1 = P[x1];
                int b00 = P[a0 + y0], b10 = P[a1 + y0], b01 = P[a0 + y1], b11 = P[a1 + y1];
                h[0][k] = P[b00 + z0], h[1][k] = P[b10 + z0], h[2][k] = P[b01 + z0], h[3][k] = P[b11 + z0];
                h[4][k] = P[b00 + z1], h[5][k] = P[b10 + z1], h[6][k] = P[b01 + z1], h[7][k] = P[b11 + z1];
            }
            float* out = outs[t] + start;
            for (int k = 0; k < m; ++k) {
                float X = x[k], Y = y[k], Z = z[k];
                float n000 = grad3(h[0][k], X, Y, Z), n100 = grad3(h[1][k], X - 1, Y, Z);
                float n010 = grad3(h[2][k], X, Y - 1, Z), n110 = grad3(h[3][k], X - 1, Y - 1, Z);
                float n001 = grad3(h[4][k], X, Y, Z - 1), n101 = grad3(h[5][k], X - 1, Y, Z - 1);
                float n011 = grad3(h[6][k], X, Y - 1, Z - 1), n111 = grad3(h[7][k], X - 1, Y - 1, Z - 1);
                out[k] = 0.9f * lerp(w[k], lerp(v[k], lerp(u[k], n000, n100), lerp(u[k], n010, n110)),
                                     lerp(v[k], lerp(u[k], n001, n101), lerp(u[k], n011, n111)));
            }
        }
    }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RIBBON_NOISE_VBMI 1
#define RIBBON_VBMI __attribute__((target("avx512f,avx512bw,avx512vl,avx512vbmi")))
// GCC 12's AVX-512 headers start some conversions from _mm512_undefined and then warn
// about it where they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// The 256-entry table as four 64-byte registers.
struct ByteTable {
    __m512i q[4];
};

// P[i & 255] for each of the 64 bytes of `i`: bits 0-6 pick a byte of a 128-byte half,
// bit 7 the half.
RIBBON_VBMI inline __m512i lookup(const ByteTable& T, __m512i i) {
    __m512i lo = _mm512_permutex2var_epi8(T.q[0], i, T.q[1]);
    __m512i hi = _mm512_permutex2var_epi8(T.q[2], i, T.q[3]);
    return _mm512_mask_blend_epi8(_mm512_movepi8_mask(i), lo, hi);
}

// Lattice and fraction of 16 coordinates, as lattice(): out-of-range and NaN taken as 0.
RIBBON_VBMI inline __m512i lattice16(__m512& x) {
    const __m512 lim = _mm512_set1_ps(1073741824.0f);
    __mmask16 ok = _mm512_cmp_ps_mask(x, _mm512_sub_ps(_mm512_setzero_ps(), lim), _CMP_GT_OQ) &
                   _mm512_cmp_ps_mask(x, lim, _CMP_LT_OQ);
    x = _mm512_maskz_mov_ps(ok, x);
    __m512i i = _mm512_cvttps_epi32(x);
    __mmask16 below = _mm512_cmp_ps_mask(x, _mm512_cvtepi32_ps(i), _CMP_LT_OQ);
    i = _mm512_mask_sub_epi32(i, below, i, _mm512_set1_epi32(1));
    x = _mm512_sub_ps(x, _mm512_cvtepi32_ps(i));
    return i;
}

RIBBON_VBMI inline __m512 fade16(__m512 t) {
    __m512 t3 = _mm512_mul_ps(_mm512_mul_ps(t, t), t);
    __m512 p = _mm512_sub_ps(_mm512_mul_ps(t, _mm512_set1_ps(6.0f)), _mm512_set1_ps(15.0f));
    return _mm512_mul_ps(t3, _mm512_add_ps(_mm512_mul_ps(t, p), _mm512_set1_ps(10.0f)));
}

RIBBON_VBMI inline __m512 lerp16(__m512 t, __m512 a, __m512 b) {
    return _mm512_add_ps(a, _mm512_mul_ps(t, _mm512_sub_ps(b, a)));
}

RIBBON_VBMI inline __m512 negateWhere(__mmask16 k, __m512 a) {
    __m512i bits = _mm512_castps_si512(a);
    return _mm512_castsi512_ps(_mm512_mask_xor_epi32(bits, k, bits, _mm512_set1_epi32(int(0x80000000u))));
}

// grad3 for four corners of 16 points: corner j's hashes are bytes 16j..16j+15 of `h`.
// The selects and signs as bit masks of all 64 bytes at once; grad(j, ...) takes corner
// j's 16 bits of each with that corner's offsets.
struct GradMasks {
    uint64_t hiA, hiB, bx, negA, negB;
    RIBBON_VBMI explicit GradMasks(__m512i h) {
        hiA = _mm512_test_epi8_mask(h, _mm512_set1_epi8(8));     // h & 15 >= 8: a is y
        hiB = _mm512_test_epi8_mask(h, _mm512_set1_epi8(12));    // h & 15 >= 4: b is not y
        bx = _mm512_cmpeq_epi8_mask(_mm512_and_si512(h, _mm512_set1_epi8(13)), _mm512_set1_epi8(12));  // 12, 14
        negA = _mm512_test_epi8_mask(h, _mm512_set1_epi8(1));
        negB = _mm512_test_epi8_mask(h, _mm512_set1_epi8(2));
    }
    RIBBON_VBMI __m512 grad(int j, __m512 x, __m512 y, __m512 z) const {
        auto part = [j](uint64_t m) { return __mmask16(m >> (16 * j)); };
        __m512 a = _mm512_mask_blend_ps(part(hiA), x, y);
        __m512 b = _mm512_mask_blend_ps(part(hiB), y, _mm512_mask_blend_ps(part(bx), z, x));
        return _mm512_add_ps(negateWhere(part(negA), a), negateWhere(part(negB), b));
    }
};

RIBBON_VBMI void signed3ManyVbmi(const uint8_t* const* tables, int ntables, const float* xs, const float* ys,
                                 const float* zs, int count, float* const* outs) {
    ByteTable T[kMaxTables];
    for (int t = 0; t < ntables; ++t)
        for (int q = 0; q < 4; ++q) T[t].q[q] = _mm512_loadu_si512(tables[t] + 64 * q);
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m128i one8 = _mm_set1_epi8(1);
    for (int start = 0; start < count; start += 16) {
        const int m = std::min(16, count - start);
        const __mmask16 live = __mmask16((1u << m) - 1u);
        __m512 x = _mm512_maskz_loadu_ps(live, xs + start);
        __m512 y = _mm512_maskz_loadu_ps(live, ys + start);
        __m512 z = _mm512_maskz_loadu_ps(live, zs + start);
        __m128i x0 = _mm512_cvtepi32_epi8(lattice16(x)), y0 = _mm512_cvtepi32_epi8(lattice16(y));
        __m128i z0 = _mm512_cvtepi32_epi8(lattice16(z));
        __m128i x1 = _mm_add_epi8(x0, one8), y1 = _mm_add_epi8(y0, one8), z1 = _mm_add_epi8(z0, one8);
        const __m512 u = fade16(x), v = fade16(y), w = fade16(z);
        const __m512 xm = _mm512_sub_ps(x, one), ym = _mm512_sub_ps(y, one), zm = _mm512_sub_ps(z, one);
        // Bytes as four 16-point lanes: [x0 x1 x0 x1] and [y0 y0 y1 y1].
        const __m256i xx = _mm256_inserti128_si256(_mm256_castsi128_si256(x0), x1, 1);
        const __m512i xIdx = _mm512_inserti64x4(_mm512_castsi256_si512(xx), xx, 1);
        const __m512i yAdd = _mm512_inserti64x4(
            _mm512_castsi256_si512(_mm256_inserti128_si256(_mm256_castsi128_si256(y0), y0, 1)),
            _mm256_inserti128_si256(_mm256_castsi128_si256(y1), y1, 1), 1);
        const __m512i z0All = _mm512_broadcast_i32x4(z0), z1All = _mm512_broadcast_i32x4(z1);
        for (int t = 0; t < ntables; ++t) {
            // [a0 a1 a0 a1] + [y0 y0 y1 y1] -> [b00 b10 b01 b11]; + z0 and + z1 -> the 8 corners.
            __m512i b = lookup(T[t], _mm512_add_epi8(lookup(T[t], xIdx), yAdd));
            GradMasks g0(lookup(T[t], _mm512_add_epi8(b, z0All)));
            GradMasks g1(lookup(T[t], _mm512_add_epi8(b, z1All)));
            __m512 n000 = g0.grad(0, x, y, z), n100 = g0.grad(1, xm, y, z);
            __m512 n010 = g0.grad(2, x, ym, z), n110 = g0.grad(3, xm, ym, z);
            __m512 n001 = g1.grad(0, x, y, zm), n101 = g1.grad(1, xm, y, zm);
            __m512 n011 = g1.grad(2, x, ym, zm), n111 = g1.grad(3, xm, ym, zm);
            __m512 r = lerp16(w, lerp16(v, lerp16(u, n000, n100), lerp16(u, n010, n110)),
                              lerp16(v, lerp16(u, n001, n101), lerp16(u, n011, n111)));
            _mm512_mask_storeu_ps(outs[t] + start, live, _mm512_mul_ps(_mm512_set1_ps(0.9f), r));
        }
    }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The processor's features (and the system's saving of the AVX-512 registers, which the
// compiler's check includes), read once.
bool haveVbmi() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
               __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512vbmi");
    }();
    return yes;
}
#endif

std::atomic<bool> vectorNoiseAllowed{true};

void signed3Many(const uint8_t* const* tables, int ntables, const float* xs, const float* ys, const float* zs,
                 int count, float* const* outs) {
#ifdef RIBBON_NOISE_VBMI
    if (haveVbmi() && vectorNoiseAllowed.load(std::memory_order_relaxed))
        return signed3ManyVbmi(tables, ntables, xs, ys, zs, count, outs);
#endif
    signed3ManyPortable(tables, ntables, xs, ys, zs, count, outs);
}

float signed4(const uint8_t* P, float x, float y, float z, float w, const Period& per) {
    float f[4] = {std::floor(x), std::floor(y), std::floor(z), std::floor(w)};
    int i0[4], i1[4];
    for (int k = 0; k < 4; ++k) {
        i0[k] = wrap(int(f[k]), per.p[k]);
        i1[k] = wrap(int(f[k]) + 1, per.p[k]);
    }
    float r[4] = {x - f[0], y - f[1], z - f[2], w - f[3]};
    float fa[4] = {fade(r[0]), fade(r[1]), fade(r[2]), fade(r[3])};
    float corner[16];
    for (int c = 0; c < 16; ++c) {
        int bx = c & 1, by = (c >> 1) & 1, bz = (c >> 2) & 1, bw = (c >> 3) & 1;
        int hsh = P[P[P[P[bx ? i1[0] : i0[0]] + (by ? i1[1] : i0[1])] + (bz ? i1[2] : i0[2])] + (bw ? i1[3] : i0[3])];
        corner[c] = grad4(hsh, r[0] - bx, r[1] - by, r[2] - bz, r[3] - bw);
    }
    for (int axis = 0, size = 16; axis < 4; ++axis, size /= 2)
        for (int c = 0; c < size / 2; ++c) corner[c] = lerp(fa[axis], corner[2 * c], corner[2 * c + 1]);
    return 0.85f * corner[0];
}

inline float toUnit(float s) { return clampf(0.5f + 0.5f * s, 0.0f, 1.0f); }

// Cell noise: a hash of the integer cell, per component table.
inline float cell(int table, const float* x, int dims) {
    uint64_t h = 0x9e3779b97f4a7c15ull * uint64_t(table + 1);
    for (int k = 0; k < dims; ++k) h = hash64(h ^ uint64_t(int64_t(std::floor(x[k]))));
    return hashToUnit(h);
}

enum class Kind { Noise, Periodic, Cell };

std::vector<float>& noiseScratch() {
    thread_local std::vector<float> scratch;
    return scratch;
}

// One implementation for every noise form: `dims` input components gathered from the
// operands (a point contributes 3, a float 1), and for pnoise the periods after them.
template <Kind K> void noiseOp(Exec& ex, const Instr& in) {
    const Reg& d = ex.reg(in, 0);
    int inputs = 0, dims = 0;
    const Reg* ops[2] = {nullptr, nullptr};
    int argc = in.nargs - 1;
    int valueArgs = K == Kind::Periodic ? argc / 2 : argc;
    for (int a = 0; a < valueArgs && a < 2; ++a) {
        ops[inputs++] = &ex.reg(in, 1 + a);
        dims += ops[inputs - 1]->comps;
    }
    Period per;
    if (K == Kind::Periodic) {
        int k = 0;
        for (int a = valueArgs; a < argc; ++a) {
            const Reg& p = ex.reg(in, 1 + a);
            for (int c = 0; c < p.comps && k < 4; ++c) per.p[k++] = int(std::lround(p.at(c, 0)));
        }
    }
    const Tables& T = tables();
    // The common case, noise of a varying point over the grid: batched.
    if (K == Kind::Noise && inputs == 1 && dims == 3 && d.comps <= kMaxTables && d.varying() &&
        ops[0]->varying() && d.ps == 1 &&
        ops[0]->ps == 1) {
        const int n = ex.n(), nt = d.comps;
        std::vector<float>& tmp = noiseScratch();
        tmp.resize(size_t(n) * size_t(nt));
        const uint8_t* P[kMaxTables];
        float* outs[kMaxTables];
        for (int c = 0; c < nt; ++c) {
            P[c] = T.perm[d.comps == 1 ? 3 : c];
            outs[c] = tmp.data() + size_t(c) * size_t(n);
        }
        signed3Many(P, nt, ops[0]->comp(0), ops[0]->comp(1), ops[0]->comp(2), n, outs);
        for (int c = 0; c < nt; ++c) {
            float* out = d.comp(c);
            const float* s = outs[c];
            ex.forActive([&](int i) { out[i] = toUnit(s[i]); });
        }
        return;
    }
    ex.each(d, [&](int i) {
        float x[4] = {0, 0, 0, 0};
        int k = 0;
        for (int a = 0; a < inputs; ++a)
            for (int c = 0; c < ops[a]->comps; ++c) x[k++] = ops[a]->at(c, i);
        for (int c = 0; c < d.comps; ++c) {
            int table = d.comps == 1 ? 3 : c;
            float v;
            if (K == Kind::Cell) {
                v = cell(table, x, dims);
            } else {
                const uint8_t* P = T.perm[table];
                float s = dims == 1   ? signed1(P, x[0], per)
                          : dims == 2 ? signed2(P, x[0], x[1], per)
                          : dims == 3 ? (K == Kind::Periodic ? signed3<true>(P, x[0], x[1], x[2], per)
                                                             : signed3<false>(P, x[0], x[1], x[2], per))
                                      : signed4(P, x[0], x[1], x[2], x[3], per);
                v = toUnit(s);
            }
            d.at(c, i) = v;
        }
    });
}

}  // namespace

void allowVectorNoise(bool allow) { vectorNoiseAllowed.store(allow, std::memory_order_relaxed); }

void registerNoiseOps(OpRegistry& r) {
    for (const char* t : {"float", "color", "point", "vector"}) {
        for (const char* a : {"float", "float float", "point", "point float"}) {
            r.add("noise", t, a, &noiseOp<Kind::Noise>);
            r.add("cellnoise", t, a, &noiseOp<Kind::Cell>);
        }
        r.add("pnoise", t, "float float", &noiseOp<Kind::Periodic>);
        r.add("pnoise", t, "float float float float", &noiseOp<Kind::Periodic>);
        r.add("pnoise", t, "point point", &noiseOp<Kind::Periodic>);
        r.add("pnoise", t, "point float point float", &noiseOp<Kind::Periodic>);
    }
}

}  // namespace ribbon::vm
