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
    bool m[2];
    [[nodiscard]] bool lane(int l) const noexcept { return m[l]; }
    [[nodiscard]] bool any() const noexcept { return m[0] || m[1]; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {{a.m[0] && b.m[0], a.m[1] && b.m[1]}}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {{a.m[0] || b.m[0], a.m[1] || b.m[1]}}; }
    [[nodiscard]] static pack2_mask from(bool a, bool b) noexcept { return {{a, b}}; }
};

/// Two lanes of S (portable fallback).
template <class S>
struct pack2 {
    using scalar = S;
    using mask = pack2_mask<S>;
    S v[2];

    pack2() noexcept = default;
    pack2(S a) noexcept : v{a, a} {} // NOLINT: a scalar broadcasts, so `p * S(2)` reads as maths
    pack2(S a, S b) noexcept : v{a, b} {}
    /// Lanes p[0], p[1].
    [[nodiscard]] static pack2 load(const S* p) noexcept { return {p[0], p[1]}; }
    /// Lanes p[i], p[j].
    [[nodiscard]] static pack2 gather(const S* p, std::size_t i, std::size_t j) noexcept { return {p[i], p[j]}; }
    void store(S* p) const noexcept {
        p[0] = v[0];
        p[1] = v[1];
    }
    [[nodiscard]] S lane(int l) const noexcept { return v[l]; }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return {a.v[0] + b.v[0], a.v[1] + b.v[1]}; }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return {a.v[0] - b.v[0], a.v[1] - b.v[1]}; }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return {a.v[0] * b.v[0], a.v[1] * b.v[1]}; }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return {a.v[0] / b.v[0], a.v[1] / b.v[1]}; }
    friend pack2 operator-(pack2 a) noexcept { return {-a.v[0], -a.v[1]}; }
    friend pack2_mask<S> operator<(pack2 a, pack2 b) noexcept { return {{a.v[0] < b.v[0], a.v[1] < b.v[1]}}; }
    friend pack2_mask<S> operator>(pack2 a, pack2 b) noexcept { return {{a.v[0] > b.v[0], a.v[1] > b.v[1]}}; }
    friend pack2_mask<S> operator<=(pack2 a, pack2 b) noexcept { return {{a.v[0] <= b.v[0], a.v[1] <= b.v[1]}}; }
    friend pack2_mask<S> operator!=(pack2 a, pack2 b) noexcept { return {{a.v[0] != b.v[0], a.v[1] != b.v[1]}}; }
    friend pack2 sqrt(pack2 a) noexcept { return {std::sqrt(a.v[0]), std::sqrt(a.v[1])}; }
    friend pack2 abs(pack2 a) noexcept { return {std::abs(a.v[0]), std::abs(a.v[1])}; }
    /// |mag| with the sign of sgn.
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        return {std::copysign(mag.v[0], sgn.v[0]), std::copysign(mag.v[1], sgn.v[1])};
    }
    friend pack2 select(pack2_mask<S> m, pack2 a, pack2 b) noexcept {
        return {m.m[0] ? a.v[0] : b.v[0], m.m[1] ? a.v[1] : b.v[1]};
    }
};

#if FLOE_PACK2_SSE2

template <>
struct pack2_mask<double> {
    __m128d m;
    [[nodiscard]] bool lane(int l) const noexcept { return (_mm_movemask_pd(m) >> l) & 1; }
    [[nodiscard]] bool any() const noexcept { return _mm_movemask_pd(m) != 0; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {_mm_and_pd(a.m, b.m)}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {_mm_or_pd(a.m, b.m)}; }
    [[nodiscard]] static pack2_mask from(bool a, bool b) noexcept {
        return {_mm_castsi128_pd(_mm_set_epi64x(b ? -1 : 0, a ? -1 : 0))};
    }
};

/// Two doubles in one SSE2 register.
template <>
struct pack2<double> {
    using scalar = double;
    using mask = pack2_mask<double>;
    __m128d v;

    pack2() noexcept = default;
    pack2(__m128d x) noexcept : v(x) {}
    pack2(double a) noexcept : v(_mm_set1_pd(a)) {} // NOLINT: broadcast, as in the fallback
    pack2(double a, double b) noexcept : v(_mm_set_pd(b, a)) {}
    [[nodiscard]] static pack2 load(const double* p) noexcept { return _mm_loadu_pd(p); }
    [[nodiscard]] static pack2 gather(const double* p, std::size_t i, std::size_t j) noexcept {
        return _mm_loadh_pd(_mm_load_sd(p + i), p + j);
    }
    void store(double* p) const noexcept { _mm_storeu_pd(p, v); }
    [[nodiscard]] double lane(int l) const noexcept {
        return l == 0 ? _mm_cvtsd_f64(v) : _mm_cvtsd_f64(_mm_unpackhi_pd(v, v));
    }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return _mm_add_pd(a.v, b.v); }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return _mm_sub_pd(a.v, b.v); }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return _mm_mul_pd(a.v, b.v); }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return _mm_div_pd(a.v, b.v); }
    friend pack2 operator-(pack2 a) noexcept { return _mm_xor_pd(a.v, _mm_set1_pd(-0.0)); }
    friend pack2_mask<double> operator<(pack2 a, pack2 b) noexcept { return {_mm_cmplt_pd(a.v, b.v)}; }
    friend pack2_mask<double> operator>(pack2 a, pack2 b) noexcept { return {_mm_cmpgt_pd(a.v, b.v)}; }
    friend pack2_mask<double> operator<=(pack2 a, pack2 b) noexcept { return {_mm_cmple_pd(a.v, b.v)}; }
    friend pack2_mask<double> operator!=(pack2 a, pack2 b) noexcept { return {_mm_cmpneq_pd(a.v, b.v)}; }
    friend pack2 sqrt(pack2 a) noexcept { return _mm_sqrt_pd(a.v); }
    friend pack2 abs(pack2 a) noexcept { return _mm_andnot_pd(_mm_set1_pd(-0.0), a.v); }
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        const __m128d sign = _mm_set1_pd(-0.0);
        return _mm_or_pd(_mm_andnot_pd(sign, mag.v), _mm_and_pd(sign, sgn.v));
    }
    friend pack2 select(pack2_mask<double> m, pack2 a, pack2 b) noexcept {
        return _mm_or_pd(_mm_and_pd(m.m, a.v), _mm_andnot_pd(m.m, b.v));
    }
};

template <>
struct pack2_mask<float> {
    __m128 m;
    [[nodiscard]] bool lane(int l) const noexcept { return (_mm_movemask_ps(m) >> l) & 1; }
    [[nodiscard]] bool any() const noexcept { return (_mm_movemask_ps(m) & 3) != 0; }
    friend bool any(pack2_mask a) noexcept { return a.any(); }
    friend pack2_mask operator&(pack2_mask a, pack2_mask b) noexcept { return {_mm_and_ps(a.m, b.m)}; }
    friend pack2_mask operator|(pack2_mask a, pack2_mask b) noexcept { return {_mm_or_ps(a.m, b.m)}; }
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
    __m128 v;

    pack2() noexcept = default;
    pack2(__m128 x) noexcept : v(x) {}
    pack2(float a) noexcept : v(_mm_set1_ps(a)) {} // NOLINT: broadcast, as in the fallback
    pack2(float a, float b) noexcept : v(_mm_setr_ps(a, b, a, b)) {}
    [[nodiscard]] static pack2 load(const float* p) noexcept {
        const __m128 lo = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p));
        return _mm_movelh_ps(lo, lo);
    }
    [[nodiscard]] static pack2 gather(const float* p, std::size_t i, std::size_t j) noexcept {
        const __m128 lo = _mm_unpacklo_ps(_mm_load_ss(p + i), _mm_load_ss(p + j));
        return _mm_movelh_ps(lo, lo);
    }
    void store(float* p) const noexcept { _mm_storel_pi(reinterpret_cast<__m64*>(p), v); }
    [[nodiscard]] float lane(int l) const noexcept {
        return l == 0 ? _mm_cvtss_f32(v) : _mm_cvtss_f32(_mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1)));
    }

    friend pack2 operator+(pack2 a, pack2 b) noexcept { return _mm_add_ps(a.v, b.v); }
    friend pack2 operator-(pack2 a, pack2 b) noexcept { return _mm_sub_ps(a.v, b.v); }
    friend pack2 operator*(pack2 a, pack2 b) noexcept { return _mm_mul_ps(a.v, b.v); }
    friend pack2 operator/(pack2 a, pack2 b) noexcept { return _mm_div_ps(a.v, b.v); }
    friend pack2 operator-(pack2 a) noexcept { return _mm_xor_ps(a.v, _mm_set1_ps(-0.0f)); }
    friend pack2_mask<float> operator<(pack2 a, pack2 b) noexcept { return {_mm_cmplt_ps(a.v, b.v)}; }
    friend pack2_mask<float> operator>(pack2 a, pack2 b) noexcept { return {_mm_cmpgt_ps(a.v, b.v)}; }
    friend pack2_mask<float> operator<=(pack2 a, pack2 b) noexcept { return {_mm_cmple_ps(a.v, b.v)}; }
    friend pack2_mask<float> operator!=(pack2 a, pack2 b) noexcept { return {_mm_cmpneq_ps(a.v, b.v)}; }
    friend pack2 sqrt(pack2 a) noexcept { return _mm_sqrt_ps(a.v); }
    friend pack2 abs(pack2 a) noexcept { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a.v); }
    friend pack2 copysign(pack2 mag, pack2 sgn) noexcept {
        const __m128 sign = _mm_set1_ps(-0.0f);
        return _mm_or_ps(_mm_andnot_ps(sign, mag.v), _mm_and_ps(sign, sgn.v));
    }
    friend pack2 select(pack2_mask<float> m, pack2 a, pack2 b) noexcept {
        return _mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v));
    }
};

#endif

/// a^b lane by lane (std::pow: no packed form; laws that need it pay for two calls).
template <class S>
[[nodiscard]] inline pack2<S> pow(pack2<S> a, pack2<S> b) noexcept {
    return pack2<S>(std::pow(a.lane(0), b.lane(0)), std::pow(a.lane(1), b.lane(1)));
}

} // namespace floe::detail
