// SPDX-License-Identifier: MIT
// The paper's specimens loaded fast: the tool at 2 m/s, so that bonds break within a few
// thousand steps, for the tests that compare a run with another form of the same run (taken
// apart and put together, cut over ranks).
#pragma once

#include <floe/floe.hpp>

namespace floe_test {

/// `sim` (its laws set, no particles yet) with the paper's specimen of `kind` at diameter d
/// (scene::paper_specimen), one sea-ice material for the specimen and its tools, the tool at
/// 2 m/s, bonded (scene::bond_specimen), at half the critical time step.
template <class Sim>
Sim fast_specimen(Sim sim, floe::scene::test_kind kind, double d) {
    auto spec = floe::scene::paper_specimen(kind, d);
    spec.speed = 2.0;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    return sim;
}

} // namespace floe_test
