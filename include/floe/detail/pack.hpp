// SPDX-License-Identifier: MIT
/// @file
/// `pack<S, N>`: N lanes of a scalar, for the pair and bond loops that handle N pairs (or bonds)
/// per iteration. Every operation is the lane-wise IEEE operation (+, -, *, /, sqrt are
/// correctly rounded), so a lane gives bit for bit what the scalar code gives; the packed form
/// divides the instruction count by N, and with it the cost of the square roots and divisions
/// (one vsqrtpd of a full register costs about what a few scalar ones do).
///
/// Built on `std::experimental::simd` (the Parallelism TS 2, in libstdc++ since GCC 11): with
/// `simd_abi::deduce_t<S, N>` a width the target has in one register is that register (SSE2:
/// 2 doubles, 4 floats; AVX2: 4 and 8; AVX-512: 8 and 16), any other width a fixed-size
/// emulation with the same lane-wise results (the tests run every width in one build). The
/// width of the loops is `native_pack<S>`, `floe::simd_lanes<S>` lanes (core/simd.hpp): the
/// compile target picks it, FLOE_SIMD sets the target in floe's own builds.
///
/// Why the TS rather than xsimd or Highway: it ships with the compiler floe already needs (no
/// dependency), it is the form C++26 standardises (std::simd), it covers every x86 level and
/// other targets alike, and the loops need only arithmetic, sqrt, comparisons, masks and lane
/// access, which it has; gathers are written lane by lane (the compiler turns them into
/// inserts, which on this machine's Zen 4 are as fast as its gather instruction).
///
/// Masks: comparisons give a `pack_mask<S, N>`; `select(m, a, b)` takes a where m is set.
#pragma once

#include <floe/core/simd.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <experimental/simd>
#include <type_traits>
#include <utility>

#if defined(__SSE2__) || defined(_M_X64)
#include <immintrin.h>
#define FLOE_PACK_X86 1
#else
#define FLOE_PACK_X86 0
#endif

/// Pack operations inline into the loops (a call would pass the lanes through memory).
#if defined(__GNUC__) || defined(__clang__)
#define FLOE_PACK_INLINE [[gnu::always_inline]] inline
#else
#define FLOE_PACK_INLINE inline
#endif

namespace floe::detail {

namespace stdx = std::experimental;

/// Lane-wise mask of a `pack<S, N>` comparison.
template <class S, int N>
struct pack_mask {
    using simd_mask = stdx::simd_mask<S, stdx::simd_abi::deduce_t<S, N>>;
    static constexpr int lanes = N;
    simd_mask bits;

    [[nodiscard]] bool lane(int l) const noexcept { return bits[std::size_t(l)]; }
    [[nodiscard]] bool any() const noexcept { return stdx::any_of(bits); }
    [[nodiscard]] bool all() const noexcept { return stdx::all_of(bits); }
    /// Bit l set where lane l is.
    [[nodiscard]] unsigned to_bits() const noexcept {
        unsigned out = 0;
        for (int l = 0; l < N; ++l) out |= unsigned(bits[std::size_t(l)]) << l;
        return out;
    }
    friend bool any(pack_mask a) noexcept { return a.any(); }
    friend pack_mask operator&(pack_mask a, pack_mask b) noexcept { return {a.bits && b.bits}; }
    friend pack_mask operator|(pack_mask a, pack_mask b) noexcept { return {a.bits || b.bits}; }
    /// Lane l set where bit l of `b` is.
    [[nodiscard]] static pack_mask from_bits(unsigned b) noexcept {
        bool v[N];
        for (int l = 0; l < N; ++l) v[l] = ((b >> l) & 1u) != 0;
        return {simd_mask(v, stdx::element_aligned)};
    }
    /// The lanes, one bool each.
    template <class... B>
        requires(sizeof...(B) == std::size_t(N))
    [[nodiscard]] static pack_mask from(B... b) noexcept {
        const bool v[N] = {bool(b)...};
        return {simd_mask(v, stdx::element_aligned)};
    }
};

/// N lanes of S.
template <class S, int N>
struct pack {
    using scalar = S;
    using mask = pack_mask<S, N>;
    using simd = stdx::simd<S, stdx::simd_abi::deduce_t<S, N>>;
    static constexpr int lanes = N;
    simd raw;

    pack() noexcept = default;
    pack(simd x) noexcept : raw(x) {}
    pack(S a) noexcept : raw(a) {} // NOLINT: a scalar broadcasts, so `p * S(2)` reads as maths
    /// The lanes, one value each.
    template <class... T>
        requires(N > 1 && sizeof...(T) == std::size_t(N) && (std::is_same_v<T, S> && ...))
    pack(T... a) noexcept {
        const S v[N] = {a...};
        raw = simd(v, stdx::element_aligned);
    }
    /// Lane l = f(l).
    template <class F>
    [[nodiscard]] static pack generate(F&& f) noexcept {
        return simd([&f](auto l) { return S(f(int(l))); });
    }
    /// Lanes p[0], ..., p[N - 1].
    [[nodiscard]] static pack load(const S* p) noexcept { return simd(p, stdx::element_aligned); }
    /// Lanes p[idx[0]], ..., p[idx[N - 1]]: N loads put into the register lane by lane (on x86
    /// at the native widths: `_mm*_setr_*`, which the compiler turns into loads and inserts; the
    /// gather instructions of AVX2 and AVX-512 are slower than that on Zen 4, and a store of the
    /// lanes to memory and a load of the vector stall on store forwarding).
    template <class I>
        requires std::is_integral_v<I>
    [[nodiscard]] FLOE_PACK_INLINE static pack gather(const S* p, const I* idx) noexcept {
#if FLOE_PACK_X86
        const auto at = [p, idx](int l) { return p[idx[l]]; };
        if constexpr (std::is_same_v<S, double> && N == 2)
            return simd(_mm_loadh_pd(_mm_load_sd(p + idx[0]), p + idx[1]));
        if constexpr (std::is_same_v<S, float> && N == 4) return simd(_mm_setr_ps(at(0), at(1), at(2), at(3)));
#if defined(__AVX__)
        if constexpr (std::is_same_v<S, double> && N == 4) return simd(_mm256_setr_pd(at(0), at(1), at(2), at(3)));
        if constexpr (std::is_same_v<S, float> && N == 8)
            return simd(_mm256_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)));
#endif
#if defined(__AVX512F__)
        if constexpr (std::is_same_v<S, double> && N == 8)
            return simd(_mm512_setr_pd(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)));
        if constexpr (std::is_same_v<S, float> && N == 16)
            return simd(_mm512_setr_ps(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7), at(8), at(9), at(10),
                                       at(11), at(12), at(13), at(14), at(15)));
#endif
#endif
        alignas(64) S v[N];
        for (int l = 0; l < N; ++l) v[l] = p[idx[l]];
        return simd(v, stdx::element_aligned);
    }
    /// Lanes p[i...] (one index a lane).
    template <class... I>
        requires(sizeof...(I) == std::size_t(N) && (std::is_integral_v<I> && ...))
    [[nodiscard]] static pack gather(const S* p, I... i) noexcept {
        const std::size_t idx[N] = {std::size_t(i)...};
        return gather(p, idx);
    }
    /// Writes the N lanes to p[0], ..., p[N - 1].
    void store(S* p) const noexcept { raw.copy_to(p, stdx::element_aligned); }
    [[nodiscard]] S lane(int l) const noexcept { return raw[std::size_t(l)]; }

    friend pack operator+(pack a, pack b) noexcept { return a.raw + b.raw; }
    friend pack operator-(pack a, pack b) noexcept { return a.raw - b.raw; }
    friend pack operator*(pack a, pack b) noexcept { return a.raw * b.raw; }
    friend pack operator/(pack a, pack b) noexcept { return a.raw / b.raw; }
    friend pack operator-(pack a) noexcept { return -a.raw; }
    friend mask operator<(pack a, pack b) noexcept { return {a.raw < b.raw}; }
    friend mask operator>(pack a, pack b) noexcept { return {a.raw > b.raw}; }
    friend mask operator<=(pack a, pack b) noexcept { return {a.raw <= b.raw}; }
    friend mask operator!=(pack a, pack b) noexcept { return {a.raw != b.raw}; }
    friend pack sqrt(pack a) noexcept { return stdx::sqrt(a.raw); }
    friend pack abs(pack a) noexcept { return stdx::abs(a.raw); }
    /// |mag| with the sign of sgn.
    friend pack copysign(pack mag, pack sgn) noexcept { return stdx::copysign(mag.raw, sgn.raw); }
    friend pack select(mask m, pack a, pack b) noexcept {
        simd r = b.raw;
        stdx::where(m.bits, r) = a.raw;
        return r;
    }
};

/// Two lanes (the width of SSE2 doubles).
template <class S>
using pack2 = pack<S, 2>;
template <class S>
using pack2_mask = pack_mask<S, 2>;

/// The lanes of the loops at this compile target: one native register.
template <class S>
using native_pack = pack<S, simd_lanes<S>>;

/// a^b lane by lane (std::pow: no packed form; laws that need it pay for N calls).
template <class S, int N>
[[nodiscard]] inline pack<S, N> pow(pack<S, N> a, pack<S, N> b) noexcept {
    return pack<S, N>::generate([&](int l) { return std::pow(a.lane(l), b.lane(l)); });
}

} // namespace floe::detail
