// SPDX-License-Identifier: MIT
// pack<S, N> lanes give bit for bit what the scalar operations give (float and double, at every
// width: the native ones of the compile target and the fixed-size emulation of the others), on
// random operands of mixed signs and magnitudes, zeros included; loads, stores, gathers, masks
// and select move the right lanes.
#include <floe/detail/pack.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

namespace {

template <class S>
bool same_bits(S a, S b) {
    return std::memcmp(&a, &b, sizeof(S)) == 0 || (std::isnan(a) && std::isnan(b));
}

template <class S, int N>
void check_lanes() {
    using P = floe::detail::pack<S, N>;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> mant(-1.0, 1.0);
    std::uniform_int_distribution<int> expo(-30, 30);
    const auto draw = [&] { return S(std::ldexp(mant(rng), expo(rng))); };
    int mismatches = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        S a[N], b[N];
        for (int l = 0; l < N; ++l) {
            a[l] = draw();
            b[l] = draw();
        }
        if (trial % 50 == 0) a[N - 1] = S(0);
        const P pa = P::load(a), pb = P::generate([&](int l) { return b[l]; });
        const P r[] = {pa + pb, pa - pb, pa * pb, pa / pb, -pa, sqrt(abs(pa)), abs(pb), copysign(pa, pb)};
        for (int l = 0; l < N; ++l) {
            const S want[] = {a[l] + b[l], a[l] - b[l], a[l] * b[l], a[l] / b[l], -a[l],
                              std::sqrt(std::abs(a[l])), std::abs(b[l]), std::copysign(a[l], b[l])};
            for (int k = 0; k < 8; ++k) mismatches += !same_bits(r[k].lane(l), want[k]);
            mismatches += (pa < pb).lane(l) != (a[l] < b[l]);
            mismatches += (pa > pb).lane(l) != (a[l] > b[l]);
            mismatches += (pa <= pb).lane(l) != (a[l] <= b[l]);
            mismatches += (pa != pb).lane(l) != (a[l] != b[l]);
            mismatches += !same_bits(select(pa < pb, pa, pb).lane(l), a[l] < b[l] ? a[l] : b[l]);
        }
    }
    CHECK(mismatches == 0);

    // gathers by 32- and 64-bit indices, in reverse order; a store writes N lanes only
    S data[N + 3];
    for (int l = 0; l < N + 3; ++l) data[l] = S(l + 1);
    std::uint32_t idx32[N];
    std::size_t idx64[N];
    for (int l = 0; l < N; ++l) idx64[l] = idx32[l] = std::uint32_t(N + 2 - l);
    const P g32 = P::gather(data, idx32), g64 = P::gather(data, idx64);
    int wrong = 0;
    for (int l = 0; l < N; ++l) wrong += (g32.lane(l) != S(N + 3 - l)) + (g64.lane(l) != S(N + 3 - l));
    CHECK(wrong == 0);
    S out[N + 1];
    out[N] = S(-7);
    P::load(data + 2).store(out);
    for (int l = 0; l < N; ++l) wrong += out[l] != S(l + 3);
    CHECK(wrong == 0);
    CHECK(out[N] == S(-7));

    using M = typename P::mask;
    const unsigned all = N == 32 ? ~0u : (1u << N) - 1u;
    const unsigned odd = 0xAAAAAAAAu & all, low = 1u;
    CHECK(M::from_bits(low).lane(0));
    CHECK(M::from_bits(low).to_bits() == low);
    CHECK(M::from_bits(odd).to_bits() == odd);
    CHECK(M::from_bits(all).all());
    CHECK(!M::from_bits(0).any());
    CHECK((M::from_bits(low) | M::from_bits(odd)).to_bits() == (low | odd));
    CHECK((M::from_bits(low) & M::from_bits(odd)).to_bits() == 0u);
    if constexpr (N > 1) CHECK(!M::from_bits(odd).all());
}

} // namespace

TEST_CASE("pack: double lanes match scalar double bit for bit at every width") {
    check_lanes<double, 1>();
    check_lanes<double, 2>();
    check_lanes<double, 4>();
    check_lanes<double, 8>();
}
TEST_CASE("pack: float lanes match scalar float bit for bit at every width") {
    check_lanes<float, 1>();
    check_lanes<float, 2>();
    check_lanes<float, 4>();
    check_lanes<float, 8>();
    check_lanes<float, 16>();
}
TEST_CASE("pack: the loops' width is one register of the compile target") {
    CHECK(floe::detail::native_pack<double>::lanes == floe::simd_lanes<double>);
    CHECK(floe::simd_lanes<float> == 2 * floe::simd_lanes<double>);
    const std::string level = floe::simd_level;
    if (level == "avx512") CHECK(floe::simd_lanes<double> == 8);
    else if (level == "avx2") CHECK(floe::simd_lanes<double> == 4);
    else if (level == "sse2") CHECK(floe::simd_lanes<double> == 2);
}
