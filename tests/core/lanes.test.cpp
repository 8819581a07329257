// SPDX-License-Identifier: MIT
/// @file
/// Lane types (core/lanes.hpp): the scalar forms of `select` and `any`, the traits that name a
/// lane type's scalar and mask, and the promise the SIMD loops rest on: a formula written once
/// over `V`, as a law writes it, gives in each lane of a `pack2` the bits the scalar code gives
/// for that lane's operands. Checked for + - * / and sqrt one by one and composed, with select
/// and any, on random operands of mixed signs and magnitudes, float and double.
#include <floe/core/lanes.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>

namespace {

using floe::detail::pack2;

static_assert(std::is_same_v<floe::lane_scalar<double>, double>);
static_assert(std::is_same_v<floe::lane_scalar<pack2<float>>, float>);
static_assert(std::is_same_v<floe::lane_mask<float>, bool>);
static_assert(std::is_same_v<floe::lane_mask<pack2<double>>, floe::detail::pack2_mask<double>>);
static_assert(floe::select(true, 1.0, 2.0) == 1.0);
static_assert(floe::select(false, 1.0f, 2.0f) == 2.0f);
static_assert(floe::any(true) && !floe::any(false));

/// Same bits, or both NaN (a NaN's payload is not part of the promise).
template <class S>
bool same_bits(S a, S b) {
    return std::memcmp(&a, &b, sizeof(S)) == 0 || (std::isnan(a) && std::isnan(b));
}

/// A law-like formula over a lane type: a Hertz-like force with a dashpot, capped, zero where
/// the pair does not touch, written with only what lanes.hpp promises both lane types have.
template <class V>
V law(V delta, V r, V v) {
    using S = floe::lane_scalar<V>;
    using std::sqrt;
    using floe::select;
    const V a = sqrt(r * delta);
    const V f = V(S(4)) / V(S(3)) * a * delta - V(S(0.5)) * v * a;
    const V cap = V(S(2)) * r * r / (delta - V(S(1)));
    return select(delta > V(S(0)), select(f < cap, f, cap), V(S(0)));
}

template <class S>
void check_lanes_match_scalars() {
    using P = pack2<S>;
    std::mt19937_64 rng(29);
    std::uniform_real_distribution<double> mant(-1.0, 1.0);
    std::uniform_int_distribution<int> expo(-20, 20);
    const auto draw = [&] { return S(std::ldexp(mant(rng), expo(rng))); };
    int mismatches = 0, masks = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const S a[2] = {draw(), draw()}, b[2] = {draw(), draw()}, c[2] = {draw(), draw()};
        const P pa(a[0], a[1]), pb(b[0], b[1]), pc(c[0], c[1]);
        const P r[] = {pa + pb, pa - pb, pa * pb, pa / pb, sqrt(pa), law(pa, pb, pc)};
        for (int l = 0; l < 2; ++l) {
            using std::sqrt;
            const S want[] = {a[l] + b[l], a[l] - b[l], a[l] * b[l], a[l] / b[l], sqrt(a[l]), law(a[l], b[l], c[l])};
            for (int k = 0; k < 6; ++k) mismatches += !same_bits(r[k].lane(l), want[k]);
        }
        // any over the lanes of a mask (found by ADL, as in a law) is the scalar any of either lane
        using floe::any;
        masks += any(pa < pb) != (any(a[0] < b[0]) || any(a[1] < b[1]));
    }
    CHECK(mismatches == 0);
    CHECK(masks == 0);
    // the formula is not trivially zero: a touching lane takes it, a separated one is zero
    const P touching(S(1e-4), S(-1e-4));
    const P f = law(touching, P(S(5e-3)), P(S(0.1)));
    CHECK(f.lane(0) != S(0));
    CHECK(f.lane(1) == S(0));
}

} // namespace

TEST_SUITE("core") {

TEST_CASE("lanes: select and any on scalars take the value the mask picks") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(floe::select(1.0 < 2.0, -0.0, 3.0) == 0.0);
    CHECK(std::signbit(floe::select(true, -0.0, 3.0))); // the value itself, sign of zero included
    CHECK(std::isnan(floe::select(true, nan, 1.0)));
    CHECK(floe::select(nan < 1.0, nan, 1.0) == 1.0); // a comparison with NaN is false
    CHECK(floe::any(2.0 > 1.0));
    CHECK_FALSE(floe::any(nan > 1.0));
}

TEST_CASE("lanes: a formula over V gives in each double lane the bits of the scalar formula") {
    check_lanes_match_scalars<double>();
}

TEST_CASE("lanes: a formula over V gives in each float lane the bits of the scalar formula") {
    check_lanes_match_scalars<float>();
}

} // TEST_SUITE
