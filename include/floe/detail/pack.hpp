// SPDX-License-Identifier: MIT
/// @file
/// `pack2<S>`: two lanes of a scalar, for the pair and bond loops that handle two pairs (or
/// bonds) per iteration. Every operation is the lane-wise IEEE operation (+, -, *, /, sqrt are
/// correctly rounded), so a lane gives bit for bit what the scalar code gives; the packed form
/// only halves the instruction count and, on SSE2, the cost of the square roots and divisions
/// (one sqrtpd costs what one sqrtsd does).
///
/// With SSE2 (every x86-64 target) `pack2<double>` is one `__m128d` and `pack2<float>` the low
/// half of an `__m128`; other scalars and targets get the plain two-element fallback.
///
/// Masks: comparisons give a `pack2_mask<S>`; `select(m, a, b)` takes a where m is set.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2)
#include <emmintrin.h>
#define FLOE_PACK2_SSE2 1
#else
#define FLOE_PACK2_SSE2 0
#endif

namespace floe::detail {

/// Lane-wise mask of a `pack2<S>` comparison.
template <class S>
struct pack2_mask {
    bool bits[2];
    [[nodiscard]] bool lane(int l) const noexcept { return bits[l]; }
    [[nodiscard]] bool any() const noexcept { return bits[0] || bits[1]; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {{a.bits[0] && b.bits[0], a.bits[1] && b.bits[1]}}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {{a.bits[0] || b.bits[0], a.bits[1] || b.bits[1]}}; }
    [[nodiscard]] static pack2_mask from(bool a, bool b) noexcept { return {{a, b}}; }
};

/// Two lanes of S (portable fallback).
template <class S>
struct pack2 {
    using scalar = S;
    using mask = pack2_mask<S>;
    S raw[2];

    pack2() noexcept = default;
    pack2(S a) noexcept : raw{a, a} {} // NOLINT: a scalar broadcasts, so `p * S(2)` reads as maths
    pack2(S a, S b) noexcept : raw{a, b} {}
    /// Lanes p[0], p[1].
    [[nodiscard]] static pack2 load(const S* p) noexcept { return {p[0], p[1]}; }
    /// Lanes p[i], p[j].
    [[nodiscard]] static pack2 gather(const S* p, std::size_t i, std::size_t j) noexcept { return {p[i], p[j]}; }
    void store(S* p) const noexcept {
        p[0] = raw[0];
        p[1] = raw[1];
    }
    [[nodiscard]] S lane(int l) const noexcept { return raw[l]; }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return {a.raw[0] + b.raw[0], a.raw[1] + b.raw[1]}; }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return {a.raw[0] - b.raw[0], a.raw[1] - b.raw[1]}; }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return {a.raw[0] * b.raw[0], a.raw[1] * b.raw[1]}; }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return {a.raw[0] / b.raw[0], a.raw[1] / b.raw[1]}; }
    friend pack2 operator-(pack2 a) noexcept { return {-a.raw[0], -a.raw[1]}; }
    friend pack2_mask<S> operator<(pack2 a, pack2 b) noexcept { return {{a.raw[0] < b.raw[0], a.raw[1] < b.raw[1]}}; }
    friend pack2_mask<S> operator>(pack2 a, pack2 b) noexcept { return {{a.raw[0] > b.raw[0], a.raw[1] > b.raw[1]}}; }
    friend pack2_mask<S> operator<=(pack2 a, pack2 b) noexcept { return {{a.raw[0] <= b.raw[0], a.raw[1] <= b.raw[1]}}; }
    friend pack2_mask<S> operator!=(pack2 a, pack2 b) noexcept { return {{a.raw[0] != b.raw[0], a.raw[1] != b.raw[1]}}; }
    friend pack2 sqrt(pack2 a) noexcept { return {std::sqrt(a.raw[0]), std::sqrt(a.raw[1])}; }
    friend pack2 abs(pack2 a) noexcept { return {std::abs(a.raw[0]), std::abs(a.raw[1])}; }
    /// |mag| with the sign of sgn.
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        return {std::copysign(mag.raw[0], sgn.raw[0]), std::copysign(mag.raw[1], sgn.raw[1])};
    }
    friend pack2 select(pack2_mask<S> m, pack2 a, pack2 b) noexcept {
        return {m.bits[0] ? a.raw[0] : b.raw[0], m.bits[1] ? a.raw[1] : b.raw[1]};
    }
};

#if FLOE_PACK2_SSE2

template <>
struct pack2_mask<double> {
    __m128d bits;
    [[nodiscard]] bool lane(int l) const noexcept { return (_mm_movemask_pd(bits) >> l) & 1; }
    [[nodiscard]] bool any() const noexcept { return _mm_movemask_pd(bits) != 0; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {_mm_and_pd(a.bits, b.bits)}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {_mm_or_pd(a.bits, b.bits)}; }
    [[nodiscard]] static pack2_mask from(bool a, bool b) noexcept {
        return {_mm_castsi128_pd(_mm_set_epi64x(b ? -1 : 0, a ? -1 : 0))};
    }
};

/// Two doubles in one SSE2 register.
template <>
struct pack2<double> {
    using scalar = double;
    using mask = pack2_mask<double>;
    __m128d raw;

    pack2() noexcept = default;
    pack2(__m128d x) noexcept : raw(x) {}
    pack2(double a) noexcept : raw(_mm_set1_pd(a)) {} // NOLINT: broadcast, as in the fallback
    pack2(double a, double b) noexcept : raw(_mm_set_pd(b, a)) {}
    [[nodiscard]] static pack2 load(const double* p) noexcept { return _mm_loadu_pd(p); }
    [[nodiscard]] static pack2 gather(const double* p, std::size_t i, std::size_t j) noexcept {
        return _mm_loadh_pd(_mm_load_sd(p + i), p + j);
    }
    void store(double* p) const noexcept { _mm_storeu_pd(p, raw); }
    [[nodiscard]] double lane(int l) const noexcept {
        return l == 0 ? _mm_cvtsd_f64(raw) : _mm_cvtsd_f64(_mm_unpackhi_pd(raw, raw));
    }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return _mm_add_pd(a.raw, b.raw); }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return _mm_sub_pd(a.raw, b.raw); }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return _mm_mul_pd(a.raw, b.raw); }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return _mm_div_pd(a.raw, b.raw); }
    friend pack2 operator-(pack2 a) noexcept { return _mm_xor_pd(a.raw, _mm_set1_pd(-0.0)); }
    friend pack2_mask<double> operator<(pack2 a, pack2 b) noexcept { return {_mm_cmplt_pd(a.raw, b.raw)}; }
    friend pack2_mask<double> operator>(pack2 a, pack2 b) noexcept { return {_mm_cmpgt_pd(a.raw, b.raw)}; }
    friend pack2_mask<double> operator<=(pack2 a, pack2 b) noexcept { return {_mm_cmple_pd(a.raw, b.raw)}; }
    friend pack2_mask<double> operator!=(pack2 a, pack2 b) noexcept { return {_mm_cmpneq_pd(a.raw, b.raw)}; }
    friend pack2 sqrt(pack2 a) noexcept { return _mm_sqrt_pd(a.raw); }
    friend pack2 abs(pack2 a) noexcept { return _mm_andnot_pd(_mm_set1_pd(-0.0), a.raw); }
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        const __m128d sign = _mm_set1_pd(-0.0);
        return _mm_or_pd(_mm_andnot_pd(sign, mag.raw), _mm_and_pd(sign, sgn.raw));
    }
    friend pack2 select(pack2_mask<double> m, pack2 a, pack2 b) noexcept {
        return _mm_or_pd(_mm_and_pd(m.bits, a.raw), _mm_andnot_pd(m.bits, b.raw));
    }
};

template <>
struct pack2_mask<float> {
    __m128 bits;
    [[nodiscard]] bool lane(int l) const noexcept { return (_mm_movemask_ps(bits) >> l) & 1; }
    [[nodiscard]] bool any() const noexcept { return (_mm_movemask_ps(bits) & 3) != 0; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {_mm_and_ps(a.bits, b.bits)}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {_mm_or_ps(a.bits, b.bits)}; }
    [[nodiscard]] static pack2_mask from(bool a, bool b) noexcept {
        const int x = a ? -1 : 0, y = b ? -1 : 0;
        return {_mm_castsi128_ps(_mm_setr_epi32(x, y, x, y))};
    }
};

/// Two floats in the low half of an SSE register; the high half holds a copy of them, so it
/// never computes on stale data (no spurious NaN or denormal operands).
template <>
struct pack2<float> {
    using scalar = float;
    using mask = pack2_mask<float>;
    __m128 raw;

    pack2() noexcept = default;
    pack2(__m128 x) noexcept : raw(x) {}
    pack2(float a) noexcept : raw(_mm_set1_ps(a)) {} // NOLINT: broadcast, as in the fallback
    pack2(float a, float b) noexcept : raw(_mm_setr_ps(a, b, a, b)) {}
    [[nodiscard]] static pack2 load(const float* p) noexcept {
        const __m128 lo = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p));
        return _mm_movelh_ps(lo, lo);
    }
    [[nodiscard]] static pack2 gather(const float* p, std::size_t i, std::size_t j) noexcept {
        const __m128 lo = _mm_unpacklo_ps(_mm_load_ss(p + i), _mm_load_ss(p + j));
        return _mm_movelh_ps(lo, lo);
    }
    void store(float* p) const noexcept { _mm_storel_pi(reinterpret_cast<__m64*>(p), raw); }
    [[nodiscard]] float lane(int l) const noexcept {
        return l == 0 ? _mm_cvtss_f32(raw) : _mm_cvtss_f32(_mm_shuffle_ps(raw, raw, _MM_SHUFFLE(1, 1, 1, 1)));
    }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return _mm_add_ps(a.raw, b.raw); }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return _mm_sub_ps(a.raw, b.raw); }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return _mm_mul_ps(a.raw, b.raw); }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return _mm_div_ps(a.raw, b.raw); }
    friend pack2 operator-(pack2 a) noexcept { return _mm_xor_ps(a.raw, _mm_set1_ps(-0.0f)); }
    friend pack2_mask<float> operator<(pack2 a, pack2 b) noexcept { return {_mm_cmplt_ps(a.raw, b.raw)}; }
    friend pack2_mask<float> operator>(pack2 a, pack2 b) noexcept { return {_mm_cmpgt_ps(a.raw, b.raw)}; }
    friend pack2_mask<float> operator<=(pack2 a, pack2 b) noexcept { return {_mm_cmple_ps(a.raw, b.raw)}; }
    friend pack2_mask<float> operator!=(pack2 a, pack2 b) noexcept { return {_mm_cmpneq_ps(a.raw, b.raw)}; }
    friend pack2 sqrt(pack2 a) noexcept { return _mm_sqrt_ps(a.raw); }
    friend pack2 abs(pack2 a) noexcept { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a.raw); }
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        const __m128 sign = _mm_set1_ps(-0.0f);
        return _mm_or_ps(_mm_andnot_ps(sign, mag.raw), _mm_and_ps(sign, sgn.raw));
    }
    friend pack2 select(pack2_mask<float> m, pack2 a, pack2 b) noexcept {
        return _mm_or_ps(_mm_and_ps(m.bits, a.raw), _mm_andnot_ps(m.bits, b.raw));
    }
};

#endif

/// a^b lane by lane (std::pow: no packed form; laws that need it pay for two calls).
template <class S>
[[nodiscard]] inline pack2<S> pow(pack2<S> a, pack2<S> b) noexcept {
    return pack2<S>(std::pow(a.lane(0), b.lane(0)), std::pow(a.lane(1), b.lane(1)));
}

} // namespace floe::detail
