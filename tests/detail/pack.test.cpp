// SPDX-License-Identifier: MIT
// pack2 lanes give bit for bit what the scalar operations give (float and double, SSE and the
// portable fallback alike), on random operands of mixed signs and magnitudes, zeros included;
// loads, stores, gathers, masks and select move the right lanes.
#include <floe/detail/pack.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace {

template <class S>
bool same_bits(S a, S b) {
    return std::memcmp(&a, &b, sizeof(S)) == 0 || (std::isnan(a) && std::isnan(b));
}

template <class S>
void check_lanes() {
    using P = floe::detail::pack2<S>;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> mant(-1.0, 1.0);
    std::uniform_int_distribution<int> expo(-30, 30);
    const auto draw = [&] { return S(std::ldexp(mant(rng), expo(rng))); };
    int mismatches = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        S a[2] = {draw(), draw()}, b[2] = {draw(), draw()};
        if (trial % 50 == 0) a[1] = S(0);
        const P pa = P::load(a), pb(b[0], b[1]);
        const P r[] = {pa + pb, pa - pb, pa * pb, pa / pb, -pa, sqrt(abs(pa)), abs(pb), copysign(pa, pb)};
        for (int l = 0; l < 2; ++l) {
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

    const S data[5] = {S(1), S(2), S(3), S(4), S(5)};
    const P g = P::gather(data, 4, 1);
    CHECK(g.lane(0) == S(5));
    CHECK(g.lane(1) == S(2));
    S out[3] = {S(0), S(0), S(-7)};
    P::load(data + 2).store(out);
    CHECK(out[0] == S(3));
    CHECK(out[1] == S(4));
    CHECK(out[2] == S(-7)); // a store writes two lanes only
    using M = typename P::mask;
    CHECK(M::from(true, false).lane(0));
    CHECK(!M::from(true, false).lane(1));
    CHECK(!M::from(false, false).any());
    CHECK((M::from(true, false) | M::from(false, true)).any());
    CHECK(!(M::from(true, false) & M::from(false, true)).any());
}

} // namespace

TEST_CASE("pack2: double lanes match scalar double bit for bit") { check_lanes<double>(); }
TEST_CASE("pack2: float lanes match scalar float bit for bit") { check_lanes<float>(); }
