// SPDX-License-Identifier: MIT
/// @file
/// The premise of a domain decomposition that gives the same bits as one process: a part's
/// particles, alone in a simulation with their ghosts (parallel/ghosts.hpp) and in the same
/// relative order as in the whole scene, get the whole scene's motion bit for bit.
///
/// A particle's force is summed over its contacts in the order of its partners' indices (the
/// half list's rows, then the row's partners) and then over its bonds in bond order, and each
/// pair's force is computed from the pair alone, swap-symmetric to the bit (detail/bond_loop.hpp,
/// detail/contact_loop.hpp). A subset of the particles that keeps their relative order, and
/// holds every partner of a particle, therefore sums that particle's forces in the same order
/// from the same terms. One step of velocity Verlet needs the forces of the step's start at the
/// ghosts too, so the subset here holds two reaches' worth of ghosts; a distributed step
/// exchanges the first layer instead.
#include <floe/floe.hpp>
#include <floe/parallel/ghosts.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

namespace {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim_type = floe::simulation<model>;

sim_type make_sim() {
    sim_type sim{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    sim.add_material({920.0, 1e9, 0.3});
    return sim;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

} // namespace

TEST_SUITE("parallel") {
    TEST_CASE("subdomain: a part with two reaches of ghosts steps its own particles as the whole scene does to the bit") {
        const double d = 0.01;
        const auto sites = floe::scene::hex_sites(8, 40, 1, d);
        // the whole scene: a bonded lattice, then each site moved, spun and set moving a little
        // (bonds stretched and compressed, pairs pressed into contact, springs loaded over steps)
        sim_type whole = make_sim();
        for (const auto& s : sites) whole.add_particle({.position = {s.x, s.y}, .radius = d / 2});
        const std::size_t bonds = floe::scene::bond_touching(whole);
        REQUIRE(bonds > 800);
        std::mt19937 rng(9);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        std::vector<std::array<double, 5>> kick(sites.size());
        for (auto& k : kick) k = {2e-4 * d * u(rng), 2e-4 * d * u(rng), 0.05 * u(rng), 0.05 * u(rng), 20.0 * u(rng)};
        const auto perturb = [&](sim_type& s, std::span<const std::uint32_t> site_of) {
            auto& p = s.particles();
            for (std::size_t i = 0; i < p.size(); ++i) {
                const auto& k = kick[site_of[i]];
                p.x(0)[i] += k[0];
                p.x(1)[i] += k[1];
                p.v(0)[i] = k[2];
                p.v(1)[i] = k[3];
                p.omega(0)[i] = k[4];
            }
        };
        std::vector<std::uint32_t> all(sites.size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = std::uint32_t(i);
        perturb(whole, all);
        const double dt = 0.2 * whole.critical_time_step();
        whole.set_time_step(dt);
        whole.set_skin(0.1 * d);

        // three parts; the reach of the list's cutoff and the bonds
        std::array<std::vector<double>, 2> x;
        for (int c = 0; c < 2; ++c) x[std::size_t(c)].assign(whole.particles().x(c).begin(), whole.particles().x(c).end());
        const std::array<std::span<const double>, 2> xs = {x[0], x[1]};
        const std::vector<std::uint64_t> w(sites.size(), 1);
        const auto part = floe::parallel::rcb_partition<2>(xs, w, 3);
        const double reach = floe::parallel::ghost_reach(d / 2, 0.1 * d, 1.01 * d);
        const auto two_layers = floe::parallel::ghost_sets<2>(xs, part, 2.0 * reach);

        constexpr std::size_t steps = 1;
        whole.step(steps);
        CHECK(whole.contact_count() > 100);

        for (std::size_t q = 0; q < part.boxes.size(); ++q) {
            INFO("part " << q);
            // the part's particles and its ghosts, in the whole scene's order
            std::vector<std::uint32_t> keep;
            for (std::size_t i = 0; i < sites.size(); ++i)
                if (part.part[i] == int(q)) keep.push_back(std::uint32_t(i));
            keep.insert(keep.end(), two_layers[q].begin(), two_layers[q].end());
            std::sort(keep.begin(), keep.end());
            std::vector<std::int64_t> local(sites.size(), -1);
            sim_type sub = make_sim();
            for (std::size_t m = 0; m < keep.size(); ++m) {
                const auto& s = sites[keep[m]];
                local[keep[m]] = std::int64_t(m);
                sub.add_particle({.position = {s.x, s.y}, .radius = d / 2});
            }
            const auto& wb = whole.bonds();
            std::vector<std::int64_t> sub_bond(wb.size(), -1);
            for (std::size_t b = 0; b < wb.size(); ++b) { // the whole scene's bonds between kept sites, in order
                const auto i = local[wb.first()[b]], j = local[wb.second()[b]];
                if (i >= 0 && j >= 0)
                    sub_bond[b] = std::int64_t(sub.add_bond(sub.particles().ids()[std::size_t(i)],
                                                            sub.particles().ids()[std::size_t(j)]));
            }
            perturb(sub, keep);
            sub.set_time_step(dt);
            sub.set_skin(0.1 * d);
            sub.step(steps);

            const auto& pw = whole.particles();
            const auto& ps = sub.particles();
            std::size_t owned = 0, differ = 0;
            for (std::size_t i = 0; i < sites.size(); ++i) {
                if (part.part[i] != int(q)) continue;
                const auto m = std::size_t(local[i]);
                ++owned;
                for (int c = 0; c < 2; ++c)
                    differ += !same_bits(pw.x(c)[i], ps.x(c)[m]) + !same_bits(pw.v(c)[i], ps.v(c)[m]) +
                              !same_bits(pw.f(c)[i], ps.f(c)[m]);
                differ += !same_bits(pw.omega(0)[i], ps.omega(0)[m]) + !same_bits(pw.torque(0)[i], ps.torque(0)[m]);
            }
            CHECK(owned > 100);
            CHECK(differ == 0);
            // the bonds of the part's particles: the same state
            std::size_t compared = 0, bond_differ = 0;
            const auto& sb = sub.bonds();
            for (std::size_t b = 0; b < wb.size(); ++b) {
                if (sub_bond[b] < 0 || (part.part[wb.first()[b]] != int(q) && part.part[wb.second()[b]] != int(q)))
                    continue;
                ++compared;
                for (int k = 0; k < sim_type::bond_store_type::history_count; ++k)
                    bond_differ += !same_bits(wb.history(k)[b], sb.history(k)[std::size_t(sub_bond[b])]);
            }
            CHECK(compared > 100);
            CHECK(bond_differ == 0);

            // without the ghosts the part's edge particles get other forces: the check can fail
            if (q == 0) {
                sim_type bare = make_sim();
                std::vector<std::uint32_t> own;
                std::vector<std::int64_t> bare_local(sites.size(), -1);
                for (std::size_t i = 0; i < sites.size(); ++i)
                    if (part.part[i] == int(q)) {
                        bare_local[i] = std::int64_t(own.size());
                        own.push_back(std::uint32_t(i));
                        bare.add_particle({.position = {sites[i].x, sites[i].y}, .radius = d / 2});
                    }
                for (std::size_t b = 0; b < wb.size(); ++b) {
                    const auto i = bare_local[wb.first()[b]], j = bare_local[wb.second()[b]];
                    if (i >= 0 && j >= 0)
                        bare.add_bond(bare.particles().ids()[std::size_t(i)], bare.particles().ids()[std::size_t(j)]);
                }
                perturb(bare, own);
                bare.set_time_step(dt);
                bare.set_skin(0.1 * d);
                bare.step(steps);
                std::size_t bare_differ = 0;
                for (std::size_t m = 0; m < own.size(); ++m)
                    bare_differ += !same_bits(pw.f(0)[own[m]], bare.particles().f(0)[m]);
                CHECK(bare_differ > 0);
            }
        }
    }

    TEST_CASE("subdomain: keep_particles cuts a stepped scene to a part that goes on as the whole scene does") {
        const double d = 0.01;
        sim_type whole = make_sim();
        for (const auto& s : floe::scene::hex_sites(8, 40, 1, d)) whole.add_particle({.position = {s.x, s.y}, .radius = d / 2});
        REQUIRE(floe::scene::bond_touching(whole) > 800);
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        auto& p = whole.particles();
        for (std::size_t i = 0; i < p.size(); ++i) { // a squeeze towards the middle and a spin
            p.v(0)[i] = -0.5 * (p.x(0)[i] - 0.2) + 0.02 * u(rng);
            p.v(1)[i] = 0.02 * u(rng);
            p.omega(0)[i] = 10.0 * u(rng);
        }
        whole.set_time_step(0.2 * whole.critical_time_step());
        whole.set_skin(0.1 * d);
        CHECK(whole.skin() == doctest::Approx(0.1 * d));
        whole.step(300); // springs loaded, bond histories built
        REQUIRE(whole.contact_count() > 100);

        std::array<std::vector<double>, 2> x;
        for (int c = 0; c < 2; ++c) x[std::size_t(c)].assign(p.x(c).begin(), p.x(c).end());
        const std::array<std::span<const double>, 2> xs = {x[0], x[1]};
        const std::vector<std::uint64_t> w(p.size(), 1);
        const auto part = floe::parallel::rcb_partition<2>(xs, w, 2);
        const double reach = floe::parallel::ghost_reach(d / 2, 0.1 * d, 1.01 * d);
        const auto ghosts = floe::parallel::ghost_sets<2>(xs, part, 2.0 * reach);
        std::vector<std::uint32_t> keep;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (part.part[i] == 0) keep.push_back(std::uint32_t(i));
        keep.insert(keep.end(), ghosts[0].begin(), ghosts[0].end());
        std::sort(keep.begin(), keep.end());

        sim_type cut = whole; // a copy, cut down
        cut.keep_particles(keep);
        REQUIRE(cut.particles().size() == keep.size());
        CHECK(cut.bonds().size() < whole.bonds().size());
        whole.step(1);
        std::size_t calls = 0;
        cut.step_with(1, [&](sim_type::store_type&) { ++calls; }); // a hook that changes nothing
        CHECK(calls == 1);
        std::size_t differ = 0, owned = 0;
        const auto& pc = cut.particles();
        for (std::size_t m = 0; m < keep.size(); ++m) {
            const std::size_t i = keep[m];
            CHECK(pc.ids()[m] == p.ids()[i]);
            if (part.part[i] != 0) continue;
            ++owned;
            for (int c = 0; c < 2; ++c)
                differ += !same_bits(p.x(c)[i], pc.x(c)[m]) + !same_bits(p.v(c)[i], pc.v(c)[m]) + !same_bits(p.f(c)[i], pc.f(c)[m]);
            differ += !same_bits(p.omega(0)[i], pc.omega(0)[m]) + !same_bits(p.torque(0)[i], pc.torque(0)[m]);
        }
        CHECK(owned > 100);
        CHECK(differ == 0);
        CHECK_THROWS_WITH_AS(cut.keep_particles(std::vector<std::uint32_t>{3, 2}), doctest::Contains("increasing"),
                             floe::invalid_argument);
    }

    TEST_CASE("subdomain: step_with calls its hook after the drift and before the forces once a step") {
        const double d = 0.01;
        const auto make = [&] {
            sim_type s = make_sim();
            for (int k = 0; k < 3; ++k) s.add_particle({.position = {double(k) * 0.99 * d, 0.0}, .velocity = {0.1, 0.0}, .radius = d / 2});
            s.set_time_step(0.1 * s.critical_time_step());
            return s;
        };
        sim_type a = make(), b = make();
        std::vector<double> seen;
        a.step_with(5, [&](sim_type::store_type& p) { seen.push_back(p.x(0)[0]); });
        b.step(5);
        REQUIRE(seen.size() == 5);
        CHECK(seen[0] > 0.0);                          // after the first drift
        CHECK(seen[4] == a.particles().x(0)[0]);       // the positions the last forces saw
        CHECK(same_bits(a.particles().f(0)[1], b.particles().f(0)[1])); // and nothing else changed
    }
}
