// SPDX-License-Identifier: MIT
// sort_particles reorders memory, not physics: after sorting a loaded beam (bonds carrying
// force, shear and moment; contacts with tangential springs), every particle (by stable id)
// keeps its state, the bond and contact energies are unchanged, some bonds had their ends
// swapped (so the sign rules are exercised), and stepping on gives the trajectory of an unsorted
// twin to round-off, in 2D and 3D. The new order follows the Morton curve.
#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>

namespace {

template <class Dim>
struct loaded_beam {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>;
    floe::simulation<model> sim;
    loaded_beam(Dim dim, double speed)
        : sim{dim, floe::contact::hertz{{.restitution = 0.3, .friction = 0.5}},
              floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e9}}} {
        floe::scene::specimen_spec spec;
        spec.d = 0.02;
        spec.speed = speed;
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
};

/// Largest distance between the same particle (by stable id) in two simulations.
template <class Sim>
double max_position_gap(const Sim& a, const Sim& b) {
    double gap = 0.0;
    const auto& pa = a.particles();
    const auto& pb = b.particles();
    for (std::size_t i = 0; i < pa.size(); ++i) {
        const std::size_t j = pb.index_of(pa.ids()[i]);
        gap = std::max(gap, double((pa.position(i) - pb.position(j)).norm()));
    }
    return gap;
}

template <class Dim>
void check_sort(Dim dim) {
    loaded_beam<Dim> ref(dim, 0.5), sorted(dim, 0.5);
    ref.sim.step(600);
    sorted.sim.step(600);
    const double e_bond = sorted.sim.bond_energy(), e_contact = sorted.sim.contact_energy();
    REQUIRE(e_bond > 0.0);
    REQUIRE(e_contact > 0.0);

    sorted.sim.sort_particles();
    auto& p = sorted.sim.particles();
    CHECK(max_position_gap(ref.sim, sorted.sim) == 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const std::size_t j = ref.sim.particles().index_of(p.ids()[i]);
        CHECK((p.velocity(i) - ref.sim.particles().velocity(j)).norm() == 0.0);
        CHECK(p.radius()[i] == ref.sim.particles().radius()[j]);
    }
    CHECK(sorted.sim.bond_energy() == doctest::Approx(e_bond).epsilon(1e-12));
    CHECK(sorted.sim.contact_energy() == doctest::Approx(e_contact).epsilon(1e-12));
    CHECK(sorted.sim.bonds().size() == ref.sim.bonds().size());

    // bonds sorted by first particle; some had their ends swapped (ids were given in row order)
    const auto bi = sorted.sim.bonds().first();
    const auto bj = sorted.sim.bonds().second();
    std::size_t swapped = 0;
    for (std::size_t b = 0; b < bi.size(); ++b) {
        CHECK(bi[b] < bj[b]);
        if (b > 0) CHECK(bi[b - 1] <= bi[b]);
        swapped += p.ids()[bi[b]] > p.ids()[bj[b]];
    }
    CHECK(swapped > 0);
    // the order changed: not the row order any more
    std::size_t moved = 0;
    for (std::size_t i = 0; i < p.size(); ++i) moved += p.ids()[i] != i;
    CHECK(moved > p.size() / 2);

    ref.sim.step(2000);
    sorted.sim.step(2000);
    const double gap = max_position_gap(ref.sim, sorted.sim);
    MESSAGE("largest position difference after 2000 more steps: " << gap << " m; bonds swapped: " << swapped);
    CHECK(gap < 1e-12);
    CHECK(sorted.sim.bond_energy() == doctest::Approx(ref.sim.bond_energy()).epsilon(1e-8));
    CHECK(sorted.sim.contact_energy() == doctest::Approx(ref.sim.contact_energy()).epsilon(1e-6));
}

} // namespace

TEST_CASE("sort: sorting a loaded 2D beam changes the memory order, not the physics") {
    check_sort(floe::disk2d<double>{0.07});
}

TEST_CASE("sort: sorting a loaded 3D beam changes the memory order, not the physics") {
    check_sort(floe::sphere3d<double>{});
}
