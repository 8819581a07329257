// SPDX-License-Identifier: MIT
// The specimen examples' options as run parameters (examples/common/specimen_cli.hpp,
// specimen_run.hpp): the defaults are the paper's specimen of each test
// (floe::scene::paper_specimen); --length and --height name the long side and the section h in
// both tests, which lie along different axes of the spec (bending: x and y; compression: y and
// x); --dt picks the paper's rule (floe::scene::paper_time_step), a fraction of the stable step
// or a given step, and the report names the rule that set it.
#include "specimen_params.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

namespace {

using floe::scene::test_kind;

using floe_example_test::params_of;

} // namespace

TEST_SUITE("examples") {
    TEST_CASE("specimen options: the defaults are the paper's specimen of each test") {
        for (const auto kind : {test_kind::bending, test_kind::compression}) {
            CAPTURE(int(kind));
            CHECK(params_of(kind, {}).spec() == floe::scene::paper_specimen(kind, 0.01));
            // the studies' parameters leave the geometry at 0: the same specimen
            run::params p;
            p.kind = kind;
            CHECK(p.spec() == floe::scene::paper_specimen(kind, 0.01));
            p.fill_geometry();
            CHECK(p.spec() == floe::scene::paper_specimen(kind, 0.01));
        }
    }

    TEST_CASE("specimen options: --length and --height are the long side and the section in both tests") {
        const auto bend = params_of(test_kind::bending, {"--length", "0.6", "--height", "0.08", "--d", "0.02"}).spec();
        CHECK(bend.width == 0.6);
        CHECK(bend.height == 0.08);
        CHECK(bend.d == 0.02);
        const auto comp = params_of(test_kind::compression, {"--length", "0.3", "--height", "0.12"}).spec();
        CHECK(comp.height == 0.3);
        CHECK(comp.width == 0.12);
        CHECK(comp.thickness == 0.1);
    }

    TEST_CASE("specimen options: --dt paper, auto or a value, and the rule the report names") {
        run::report r;
        r.in = params_of(test_kind::bending, {});
        CHECK(r.in.dt_rule == "paper");
        r.dt = run::time_step(r.in, 1e-5);
        CHECK(r.dt == floe::scene::paper_time_step(1e-5));
        CHECK(r.time_step_rule() == "paper");
        r.dt = run::time_step(r.in, 3e-6);
        CHECK(r.dt == 1.5e-6);
        CHECK(r.time_step_rule() == "stable");
        r.in = params_of(test_kind::bending, {"--dt", "auto", "--dt-factor", "0.25"});
        r.dt = run::time_step(r.in, 1e-5);
        CHECK(r.dt == 2.5e-6);
        CHECK(r.time_step_rule() == "auto");
        r.in = params_of(test_kind::bending, {"--dt", "1e-7"});
        r.dt = run::time_step(r.in, 1e-5);
        CHECK(r.dt == 1e-7);
        CHECK(r.time_step_rule() == "given");
    }
}
