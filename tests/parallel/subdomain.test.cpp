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
    TEST_CASE("subdomain: a part with two reaches of ghosts steps its own particles as the whole scene does, to the bit") {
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
}
