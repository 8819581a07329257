// SPDX-License-Identifier: MIT
// The bond and contact loops give the same forces, torques, histories and breaks at every lane
// width: 1 (the scalar reference: one lane, no SIMD), 2, 4, 8 and, for float, 16 lanes, whatever
// the compile target (a width the target lacks runs in the fixed-size emulation of
// std::experimental::simd, lane for lane the same operations). floe's builds compile with
// -ffp-contract=off, so no width fuses a multiply and an add where another does not: the
// results agree bit for bit, and that is what is asserted. The scenes are perturbed so that
// every branch runs: bonds that break (in the screen and the full test), intact and broken
// bonds in one lane group, touching and separated pairs, pairs of two fixed particles (the
// effective mass's other branch), a short last lane group.
#include "../bond/bond_support.hpp"

#include <floe/detail/bond_loop.hpp>
#include <floe/detail/contact_loop.hpp>
#include <floe/scene/bonding.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <span>
#include <vector>

namespace {

template <class S>
bool same_bits(S a, S b) {
    return std::memcmp(&a, &b, sizeof(S)) == 0;
}

/// Number of entries of a and b that differ in their bits.
template <class S>
int mismatches(std::span<const S> a, std::span<const S> b) {
    if (a.size() != b.size()) return int(a.size() + b.size());
    int n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += !same_bits(a[i], b[i]);
    return n;
}

/// Forces and torques of a store, all components one after the other.
template <class Dim>
std::vector<typename Dim::scalar> loads(const floe::particle_store<Dim>& p) {
    std::vector<typename Dim::scalar> out;
    for (int c = 0; c < Dim::dim; ++c) out.insert(out.end(), p.f(c).begin(), p.f(c).end());
    for (int c = 0; c < Dim::rot_dim; ++c) out.insert(out.end(), p.torque(c).begin(), p.torque(c).end());
    return out;
}

/// Random small displacements, velocities and spins of every particle.
template <class Dim>
void perturb(floe::particle_store<Dim>& p, double dx, double v, double w, unsigned seed) {
    using S = typename Dim::scalar;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int c = 0; c < Dim::dim; ++c) {
            p.x(c)[i] += S(dx * u(rng));
            p.v(c)[i] = S(v * u(rng));
        }
        for (int c = 0; c < Dim::rot_dim; ++c) p.omega(c)[i] = S(w * u(rng));
    }
}

struct bond_result {
    std::vector<double> loads, history;
    std::vector<std::size_t> broken;
};

/// One bond-loop pass at width N on copies of the stores.
template <int N, class Sim>
bond_result bond_pass(const Sim& sim, typename Sim::scalar dt) {
    using Dim = typename Sim::dimension;
    using S = typename Dim::scalar;
    floe::particle_store<Dim> p = sim.particles();
    auto bs = sim.bonds();
    for (int c = 0; c < Dim::dim; ++c) std::fill(p.f(c).begin(), p.f(c).end(), S(0));
    for (int c = 0; c < Dim::rot_dim; ++c) std::fill(p.torque(c).begin(), p.torque(c).end(), S(0));
    floe::detail::scatter_sink<Dim> sink(p);
    bond_result out;
    auto on_break = [&](std::size_t b, floe::bond::break_mode, S, S) {
        out.broken.push_back(b);
        bs.break_bond(b);
    };
    floe::detail::bond_loop_detail::bond_forces_lanes<N, Dim>(p, bs, sim.bond(), dt, 0, bs.size(), sink, on_break);
    for (const S v : loads(p)) out.loads.push_back(double(v));
    for (int k = 0; k < floe::bond::history_size_of<typename Sim::bond_law, Dim::dim>; ++k)
        for (const S v : bs.history(k)) out.history.push_back(double(v));
    return out;
}

template <class Dim, int N>
void check_bond_width(const bond_result& ref, const floe_bond_test::bonded_sim<Dim>& sim, typename Dim::scalar dt) {
    const bond_result r = bond_pass<N>(sim, dt);
    INFO("lanes: " << N);
    CHECK(mismatches<double>(r.loads, ref.loads) == 0);
    CHECK(mismatches<double>(r.history, ref.history) == 0);
    CHECK(r.broken == ref.broken);
}

template <class Dim>
void bond_widths() {
    using S = typename Dim::scalar;
    constexpr bool flat = Dim::dim == 2;
    const double d = 0.01;
    auto sim = floe_bond_test::make_sim<Dim>(1e6, 1e6);
    for (const auto& s : floe::scene::hex_sites(flat ? 7 : 4, flat ? 13 : 5, flat ? 1 : 3, d))
        floe_bond_test::add(sim, floe_bond_test::vec<Dim>(s.x, s.y, s.z), d / 2);
    const std::size_t bonds = floe::scene::bond_touching(sim);
    REQUIRE(bonds > 60);
    REQUIRE(bonds % 16 != 0); // a short last lane group at every width
    // break a few by hand, so lane groups hold intact and broken bonds together
    for (std::size_t b = 3; b < bonds; b += 11) sim.bonds().break_bond(b);
    // loads from earlier steps: small, but every fifth bond far past its strength, so it breaks
    constexpr int H = floe::bond::history_size_of<floe::bond::parallel_bond, Dim::dim>;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < H; ++k) {
        auto h = sim.bonds().history(k);
        for (std::size_t b = 0; b < bonds; ++b) h[b] = S((b % 5 == 1 ? 1e5 : 1e-3) * u(rng));
    }
    perturb(sim.particles(), 2e-5 * d, 0.05, 20.0, 5);
    const S dt = S(2e-6);

    const bond_result ref = bond_pass<1>(sim, dt);
    CHECK(!ref.broken.empty());             // the break test ran and broke bonds
    CHECK(ref.broken.size() < bonds / 2);   // and left most intact
    check_bond_width<Dim, 2>(ref, sim, dt);
    check_bond_width<Dim, 4>(ref, sim, dt);
    check_bond_width<Dim, 8>(ref, sim, dt);
    if constexpr (std::is_same_v<S, float>) check_bond_width<Dim, 16>(ref, sim, dt);
}

template <class Dim>
using hertz_sim = floe::simulation<floe::model<Dim, floe::contact::hertz, floe::bond::no_bond>>;

struct contact_result {
    std::vector<double> loads, history;
    std::size_t touching = 0;
};

template <int N, class Dim>
contact_result contact_pass(const hertz_sim<Dim>& sim, const floe::neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                            const floe::detail::contact_history<Dim, floe::contact::hertz>& history0,
                            typename Dim::scalar dt) {
    using S = typename Dim::scalar;
    floe::particle_store<Dim> p = sim.particles();
    for (int c = 0; c < Dim::dim; ++c) std::fill(p.f(c).begin(), p.f(c).end(), S(0));
    for (int c = 0; c < Dim::rot_dim; ++c) std::fill(p.torque(c).begin(), p.torque(c).end(), S(0));
    auto history = history0;
    const std::vector<floe::pair_moduli<S>> moduli{floe::combine(p.materials()[0], p.materials()[0])};
    floe::detail::scatter_sink<Dim> sink(p);
    contact_result out;
    using sink_type = floe::detail::scatter_sink<Dim>;
    out.touching = floe::detail::contact_forces_rows<Dim, floe::contact::hertz, sink_type, N>(
        p, sim.contact(), nl, history, std::span(moduli), 1, dt, {}, 0, p.size(), sink);
    for (const S v : loads(p)) out.loads.push_back(double(v));
    for (const auto& h : history)
        for (const S v : h) out.history.push_back(double(v));
    return out;
}

template <class Dim, int N>
void check_contact_width(const contact_result& ref, const hertz_sim<Dim>& sim,
                         const floe::neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                         const floe::detail::contact_history<Dim, floe::contact::hertz>& history0,
                         typename Dim::scalar dt) {
    const contact_result r = contact_pass<N, Dim>(sim, nl, history0, dt);
    INFO("lanes: " << N);
    CHECK(r.touching == ref.touching);
    CHECK(mismatches<double>(r.loads, ref.loads) == 0);
    CHECK(mismatches<double>(r.history, ref.history) == 0);
}

template <class Dim>
void contact_widths() {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim;
    const double d = 0.01;
    hertz_sim<Dim> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<S>());
    std::size_t k = 0;
    for (const auto& s : floe::scene::hex_sites(D == 2 ? 8 : 4, D == 2 ? 11 : 5, D == 2 ? 1 : 3, d)) {
        // every seventh particle fixed: some pairs have two fixed partners
        const auto m = k++ % 7 < 2 ? floe::motion::fixed : floe::motion::free;
        floe_bond_test::add(sim, floe_bond_test::vec<Dim>(s.x, s.y, s.z), 0.5 * d * 1.002, m);
    }
    auto& p = sim.particles();
    perturb(p, 2e-3 * d, 0.1, 10.0, 9);
    std::array<std::span<const S>, D> x;
    for (int c = 0; c < D; ++c) x[std::size_t(c)] = p.x(c);
    floe::neighbor::verlet_list<S, D> nl(S(0.2 * d));
    nl.build(x, p.radius());
    // tangential springs from earlier steps, some past the Coulomb cap
    floe::detail::contact_history<Dim, floe::contact::hertz> history;
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& h : history) {
        h.resize(nl.pair_count());
        for (auto& v : h) v = S(2e-6 * u(rng));
    }
    const S dt = S(1e-6);
    const contact_result ref = contact_pass<1, Dim>(sim, nl, history, dt);
    REQUIRE(ref.touching > 20);
    REQUIRE(ref.touching < nl.pair_count()); // separated pairs too
    REQUIRE(ref.touching % 16 != 0);
    check_contact_width<Dim, 2>(ref, sim, nl, history, dt);
    check_contact_width<Dim, 4>(ref, sim, nl, history, dt);
    check_contact_width<Dim, 8>(ref, sim, nl, history, dt);
    if constexpr (std::is_same_v<S, float>) check_contact_width<Dim, 16>(ref, sim, nl, history, dt);
}

} // namespace

TEST_CASE_TEMPLATE("lane width: the bond loop gives the scalar loop's bits at every width", Dim, floe::disk2d<double>,
                   floe::disk2d<float>, floe::sphere3d<double>, floe::sphere3d<float>) {
    bond_widths<Dim>();
}

TEST_CASE_TEMPLATE("lane width: the contact loop gives the scalar loop's bits at every width", Dim,
                   floe::disk2d<double>, floe::disk2d<float>, floe::sphere3d<double>, floe::sphere3d<float>) {
    contact_widths<Dim>();
}
