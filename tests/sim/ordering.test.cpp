// SPDX-License-Identifier: MIT
/// @file
/// The memory order (sim/ordering.hpp): the Morton key interleaves the cells' bits (bit b of
/// axis c at bit b D + c, in 2D and 3D), a grid added in reverse comes out in Z order with
/// `inverse_order` its inverse, and the contact histories carried across a reorder follow their
/// pairs by stable id, change sign where the pair's order of ids flips, and are zero for a pair
/// that had none.
#include <floe/core/disk2d.hpp>
#include <floe/sim/ordering.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace {

using dim = floe::disk2d<double>;

/// A half list written out: CSR offsets into partners.
struct fixed_list {
    std::vector<std::uint32_t> off, nb;
    [[nodiscard]] std::span<const std::uint32_t> offsets() const noexcept { return off; }
    [[nodiscard]] std::span<const std::uint32_t> partners() const noexcept { return nb; }
};

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim ordering: the Morton key interleaves the bits of the cell") {
    using floe::sim::morton_key;
    CHECK(morton_key<2>({0, 0}) == 0);
    CHECK(morton_key<2>({1, 0}) == 1);
    CHECK(morton_key<2>({0, 1}) == 2);
    CHECK(morton_key<2>({1, 1}) == 3);
    CHECK(morton_key<2>({2, 0}) == 4);
    CHECK(morton_key<2>({3, 3}) == 15);
    CHECK(morton_key<3>({1, 1, 1}) == 7);
    CHECK(morton_key<3>({2, 0, 0}) == 8);
    CHECK(morton_key<3>({0, 0, 2}) == 32);
    // the top bits of each axis still land in 64 bits
    constexpr std::uint64_t top2 = 1ull << (floe::sim::morton_bits<2> - 1);
    CHECK(morton_key<2>({0, top2}) == 1ull << 61);
    constexpr std::uint64_t top3 = 1ull << (floe::sim::morton_bits<3> - 1);
    CHECK(morton_key<3>({0, 0, top3}) == 1ull << 62);
}

TEST_CASE("sim ordering: a grid added in reverse comes out in Z order") {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({});
    floe::particle_spec<dim> s;
    s.radius = 0.5; // cells of one diameter, 1 m: one particle per cell
    std::vector<std::uint64_t> key;
    for (int y = 3; y >= 0; --y)
        for (int x = 3; x >= 0; --x) {
            s.position = {double(x), double(y)};
            p.add(s);
            key.push_back(floe::sim::morton_key<2>({std::uint64_t(x), std::uint64_t(y)}));
        }
    const auto order = floe::sim::morton_order(p);
    REQUIRE(order.size() == 16);
    for (std::size_t m = 0; m < order.size(); ++m) CHECK(key[order[m]] == m); // keys 0..15, one each
    const auto back = floe::sim::inverse_order(order);
    for (std::size_t m = 0; m < order.size(); ++m) CHECK(back[order[m]] == m);
}

TEST_CASE("sim ordering: the springs follow their pairs across a reorder") {
    // ids 10, 20, 30, 40 at 0..3; pairs (0, 1) and (1, 2) with springs, (2, 3) without
    const std::vector<floe::particle_id> ids{10, 20, 30, 40};
    const fixed_list before{{0, 1, 2, 3, 3}, {1, 2, 3}};
    std::array<std::vector<double>, 2> xi{{{1.0, 3.0, 0.0}, {2.0, 4.0, 0.0}}};
    floe::sim::spring_carry<double, 2> carry;
    carry.take(ids, before, xi, ids.size());
    CHECK(carry.size() == 2); // the pair without a spring is not kept

    // reversed: ids 40, 30, 20, 10 at 0..3; the list now has (0, 1) = (40, 30), (1, 2) = (30, 20),
    // (2, 3) = (20, 10), and (0, 3) = (40, 10), a pair that was not listed before
    const std::vector<floe::particle_id> new_ids{40, 30, 20, 10};
    const fixed_list after{{0, 2, 3, 4, 4}, {1, 3, 2, 3}};
    std::array<std::vector<double>, 2> moved{{std::vector<double>(4, 9.0), std::vector<double>(4, 9.0)}};
    carry.give(new_ids, after, moved, new_ids.size());
    // slot 0: (40, 30), no spring; slot 1: (40, 10), new; slot 2: (30, 20), the old (20, 30)
    // with its sign flipped; slot 3: (20, 10), the old (10, 20) flipped
    CHECK(moved[0] == std::vector<double>{0.0, 0.0, -3.0, -1.0});
    CHECK(moved[1] == std::vector<double>{0.0, 0.0, -4.0, -2.0});
}

} // TEST_SUITE
