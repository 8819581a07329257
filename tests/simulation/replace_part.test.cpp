// SPDX-License-Identifier: MIT
// The pieces a rank takes when particles move between ranks (mpi/decomposition.hpp), checked in
// one process: a scene taken apart into particle rows (particle_store::append), its bonds and its
// contact springs (simulation::contact_springs, sim::spring_carry::add) and put back together
// with simulation::replace_part steps on with the bits of the scene that was never taken apart.
#include <floe/floe.hpp>
#include <floe/io/archive.hpp>

#include <doctest/doctest.h>

#include "../support/fast_specimen.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim_type = floe::simulation<model>;

/// The bending beam at d = 10 mm, loaded fast, after 1500 steps: bonds loaded and broken,
/// contacts with springs.
sim_type loaded_beam() {
    sim_type sim = floe_test::fast_specimen(
        sim_type{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}},
        floe::scene::test_kind::bending, 0.01);
    sim.step(1500);
    return sim;
}

std::size_t differing(const sim_type& a, const sim_type& b) {
    const auto& p = a.particles();
    const auto& q = b.particles();
    if (p.size() != q.size()) return p.size() + q.size();
    const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        n += p.ids()[i] != q.ids()[i];
        for (int c = 0; c < 2; ++c) n += !same(p.x(c)[i], q.x(c)[i]) + !same(p.v(c)[i], q.v(c)[i]) + !same(p.f(c)[i], q.f(c)[i]);
        n += !same(p.omega(0)[i], q.omega(0)[i]) + !same(p.torque(0)[i], q.torque(0)[i]);
    }
    return n;
}

} // namespace

TEST_CASE("replace_part: a scene taken apart into rows, bonds and springs and put together again steps on to the bit") {
    sim_type whole = loaded_beam();
    REQUIRE(whole.breaks().size() > 0);
    const auto springs = whole.contact_springs();
    REQUIRE(springs.size() > 100);
    sim_type reference = whole;
    reference.step(1500);

    // the rows in two pieces (odd ids, then even ones), each its own store, then in id order
    const auto& p = whole.particles();
    std::vector<std::uint32_t> odd, even;
    for (std::uint32_t i = 0; i < p.size(); ++i) (p.ids()[i] % 2 ? odd : even).push_back(i);
    auto empty = [&] {
        sim_type::store_type e(p.dimension());
        for (const auto& m : p.materials()) e.add_material(m);
        return e;
    };
    sim_type::store_type a = empty(), b = empty(), joined = empty();
    a.append(p, odd);
    b.append(p, even);
    std::vector<std::uint32_t> all_a(a.size()), all_b(b.size());
    std::iota(all_a.begin(), all_a.end(), 0u);
    std::iota(all_b.begin(), all_b.end(), 0u);
    joined.append(a, all_a);
    joined.append(b, all_b);
    std::vector<std::uint32_t> order(joined.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t u, std::uint32_t v) { return joined.ids()[u] < joined.ids()[v]; });
    joined.select(order);
    // the springs by their pairs' ids, handed out and added back
    floe::sim::spring_carry<double, sim_type::history_size> carried;
    springs.for_each([&](floe::particle_id i, floe::particle_id j, const auto& xi) { carried.add(i, j, xi); });
    carried.sort();
    CHECK(carried.size() == springs.size());

    sim_type rebuilt = whole;
    rebuilt.replace_part(std::move(joined), whole.bonds(), carried, whole.breaks());
    rebuilt.step(1500);
    CHECK(differing(rebuilt, reference) == 0);
    CHECK(rebuilt.breaks().size() == reference.breaks().size());

    // without the springs the pairs start from zero, and the bits differ
    sim_type springless = whole;
    sim_type::store_type copy = p;
    springless.replace_part(std::move(copy), whole.bonds(), {}, whole.breaks());
    springless.step(1500);
    CHECK(differing(springless, reference) > 0);
}

TEST_CASE("particle_store append: ids kept, and refusals") {
    sim_type sim{floe::disk2d<double>{0.07}, floe::contact::hertz{}, floe::bond::parallel_bond{}};
    sim.add_material({920.0, 1e9, 0.3});
    for (int k = 0; k < 4; ++k) sim.add_particle({.position = {0.02 * k, 0.0}, .radius = 0.01});
    const auto& p = sim.particles();
    sim_type::store_type s(p.dimension());
    s.add_material({920.0, 1e9, 0.3});
    const std::vector<std::uint32_t> rows{3, 1};
    s.append(p, rows);
    REQUIRE(s.size() == 2);
    CHECK(s.ids()[0] == 3);
    CHECK(s.ids()[1] == 1);
    CHECK(s.index_of(3) == 0);
    CHECK(s.index_of(1) == 1);
    CHECK(s.x(0)[0] == p.x(0)[3]);
    CHECK(s.find(0) == sim_type::store_type::npos);
    CHECK_THROWS_WITH_AS(s.append(p, rows), doctest::Contains("particle id 3 is in the store already"),
                         floe::invalid_argument);
    const std::vector<std::uint32_t> out_of_range{7};
    CHECK_THROWS_WITH_AS(s.append(p, out_of_range), doctest::Contains("out of range"), floe::invalid_argument);
    sim_type::store_type other(p.dimension());
    other.add_material({900.0, 1e9, 0.3});
    const std::vector<std::uint32_t> first{0};
    CHECK_THROWS_WITH_AS(other.append(p, first), doctest::Contains("different materials"), floe::invalid_argument);
    sim_type::store_type thin(floe::disk2d<double>{0.01});
    thin.add_material({920.0, 1e9, 0.3});
    CHECK_THROWS_WITH_AS(thin.append(p, first), doctest::Contains("different dimensions"), floe::invalid_argument);
    // a bond out of order is refused by replace_part
    sim_type::bond_store_type bad;
    bad.add(1, 0, {}, {});
    sim_type::store_type copy = p;
    CHECK_THROWS_WITH_AS(sim.replace_part(std::move(copy), bad, {}, {}), doctest::Contains("not in increasing order"),
                         floe::invalid_argument);
}

namespace {

using hertz = floe::contact::hertz;
using walls = floe::field::walls<hertz>;
using field_model = floe::model<floe::disk2d<double>, hertz, floe::bond::no_bond, floe::integrate::velocity_verlet,
                                floe::field::water, walls>;
using field_sim = floe::simulation<field_model>;

/// 400 disks in water sliding down a 45 degree slope and settling on a sea bed, after 3000
/// steps: wall contacts with friction springs on both walls.
field_sim settled_in_water() {
    field_sim sim{floe::disk2d<double>{0.07}, hertz{{.restitution = 0.5, .friction = 0.3}}, floe::bond::no_bond{}};
    const auto m = sim.add_material({920.0, 1e8, 0.3});
    for (int k = 0; k < 400; ++k) {
        const double jitter = 0.002 * std::sin(1.7 * k);
        sim.add_particle({.position = {0.025 * (k % 40) + jitter, 0.025 * (k / 40) - 0.1},
                          .velocity = {0.3 + 0.1 * std::cos(2.3 * k), 0.1 * std::sin(3.1 * k)},
                          .radius = 0.01,
                          .material = m});
    }
    sim.set_gravity({0.0, -9.81});
    auto& ws = sim.field<walls>();
    ws.set_law(hertz{{.restitution = 0.5, .friction = 0.2}});
    floe::field::rigid_wall slope, bed;
    slope.point = {0.99, -0.1, 0.0};
    slope.normal = {-1.0, 1.0, 0.0};
    slope.material = {920.0, 1e8, 0.3};
    bed.point = {0.0, -0.1098, 0.0}; // the lowest row rests on it
    bed.normal = {0.0, 1.0, 0.0};
    bed.material = slope.material;
    ws.add(slope);
    ws.add(bed);
    sim.field<floe::field::water>() = floe::field::water(floe::field::water::parameters{});
    sim.set_time_step(0.3 * sim.critical_time_step());
    sim.step(3000);
    return sim;
}

std::size_t differing_fields(const field_sim& a, const field_sim& b) {
    const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    std::size_t n = 0;
    for (std::size_t w = 0; w < 2; ++w) {
        const auto &la = a.field<walls>().load(w), &lb = b.field<walls>().load(w);
        const auto &sa = a.field<walls>().statistics(w), &sb = b.field<walls>().statistics(w);
        n += la.contacts != lb.contacts;
        for (std::size_t k = 0; k < 3; ++k)
            n += !same(la.force[k], lb.force[k]) + !same(la.moment[k], lb.moment[k]) + !same(sa.peak[k], sb.peak[k]) +
                 !same(sa.sum[k], sb.sum[k]);
    }
    const auto& p = a.particles();
    const auto& q = b.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < 2; ++c) n += !same(p.x(c)[i], q.x(c)[i]) + !same(p.v(c)[i], q.v(c)[i]);
    return n;
}

} // namespace

TEST_CASE("replace_part: the walls' and the water's state taken apart with the rows and put together again steps on to the bit") {
    field_sim whole = settled_in_water();
    MESSAGE("wall contacts: " << whole.field<walls>().load(0).contacts << " on the slope, "
                              << whole.field<walls>().load(1).contacts << " on the bed; dt " << whole.time_step());
    REQUIRE(whole.field<walls>().load(0).contacts > 0);
    REQUIRE(whole.field<walls>().load(1).contacts > 10);
    field_sim reference = whole;
    reference.step(2000);

    // two pieces (odd ids, then even ones), rows and field state together, then in id order
    const auto& p = whole.particles();
    std::vector<std::uint32_t> odd, even;
    for (std::uint32_t i = 0; i < p.size(); ++i) (p.ids()[i] % 2 ? odd : even).push_back(i);
    const auto no_rows = [&] {
        field_sim::store_type e(p.dimension());
        for (const auto& m : p.materials()) e.add_material(m);
        return e;
    };
    field_sim::store_type a = no_rows(), b = no_rows(), joined = no_rows();
    auto fa = whole.fields().empty_like(), fb = fa, fj = fa;
    a.append(p, odd);
    fa.append(whole.fields(), odd);
    b.append(p, even);
    fb.append(whole.fields(), even);
    std::vector<std::uint32_t> all_a(a.size()), all_b(b.size());
    std::iota(all_a.begin(), all_a.end(), 0u);
    std::iota(all_b.begin(), all_b.end(), 0u);
    joined.append(a, all_a);
    fj.append(fa, all_a);
    joined.append(b, all_b);
    fj.append(fb, all_b);
    std::vector<std::uint32_t> order(joined.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t u, std::uint32_t v) { return joined.ids()[u] < joined.ids()[v]; });
    joined.select(order);
    fj.select(order);

    field_sim rebuilt = whole;
    field_sim::store_type copy = joined;
    rebuilt.replace_part(std::move(joined), {}, whole.contact_springs(), {}, fj);
    rebuilt.step(2000);
    CHECK(differing_fields(rebuilt, reference) == 0);

    // without the fields' state the wall contacts start again from zero, and the bits differ
    field_sim stateless = whole;
    stateless.replace_part(std::move(copy), {}, whole.contact_springs(), {}, whole.fields().empty_like());
    stateless.step(2000);
    CHECK(differing_fields(stateless, reference) > 0);
}

TEST_CASE("fields: rows out of range and other walls are refused") {
    field_sim sim = settled_in_water();
    auto rows = sim.fields().empty_like();
    const std::vector<std::uint32_t> past{400};
    CHECK_THROWS_WITH_AS(rows.append(sim.fields(), past), doctest::Contains("out of range"), floe::invalid_argument);
    field_sim other = sim;
    other.field<walls>().add(other.field<walls>().wall(0));
    const std::vector<std::uint32_t> first{0};
    auto theirs = other.fields().empty_like();
    CHECK_THROWS_WITH_AS(theirs.append(sim.fields(), first), doctest::Contains("other walls"), floe::invalid_argument);
}

TEST_CASE("particle_store serialize_rows: a part's bytes follow its rows, not its ids, and the id map is rebuilt") {
    sim_type sim{floe::disk2d<double>{0.07}, floe::contact::hertz{}, floe::bond::parallel_bond{}};
    sim.add_material({920.0, 1e9, 0.3});
    for (int k = 0; k < 20000; ++k) sim.add_particle({.position = {0.02 * k, 0.0}, .radius = 0.01});
    sim_type::store_type part = sim.particles();
    const std::vector<std::uint32_t> rows{19998, 3};
    part.select(rows);
    floe::io::byte_writer with_map, rows_only;
    with_map(part);
    part.serialize_rows(rows_only);
    CHECK(with_map.bytes().size() > 80000);  // the id map: 4 bytes for each id up to 19998
    CHECK(rows_only.bytes().size() < 2000); // two particles' fields
    sim_type::store_type back(part.dimension());
    floe::io::byte_reader r(rows_only.bytes(), "a part");
    back.serialize_rows(r);
    REQUIRE(back.size() == 2);
    CHECK(back.index_of(19998) == 0);
    CHECK(back.index_of(3) == 1);
    CHECK(back.find(4) == sim_type::store_type::npos);
    CHECK(back.x(0)[0] == part.x(0)[0]);
    CHECK(back.materials().size() == 1);
}
