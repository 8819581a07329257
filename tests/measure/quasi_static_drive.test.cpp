// SPDX-License-Identifier: MIT
// The adaptive drive (measure/quasi_static_drive.hpp): its speed law (the top speed far from
// failure, raised-cosine ramps of bounded acceleration, back at the base speed before the most
// loaded bond reaches `slow_at`, at once after a break, up again once a break has settled), its
// checks, and in a specimen test the travel it sums against the pin's (and the top platen's) own,
// the base speed at the first break, a run resumed from a checkpoint, and (validation) E_s and the
// strength within 1 % of the constant drive, in bending and in compression.
#include "../support/test_support.hpp"

#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/measure/quasi_static_drive.hpp>
#include <floe/measure/specimen_test.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

namespace {

using floe::measure::drive_mode;
using floe::measure::drive_options;
using floe::measure::drive_state;
using floe::measure::quasi_static_drive;
using floe::scene::test_kind;

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;

constexpr double v0 = 0.002; // m/s, the paper's

/// The paper's beam at diameter d, the pin at the paper's speed.
struct beam {
    floe::simulation<model> sim{floe::disk2d<double>{0.07},
                                floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    explicit beam(double d) {
        auto spec = floe_test::specimen_of(test_kind::bending, d);
        spec.speed = v0;
        spec.material = sim.add_material(floe_test::ice<double>());
        spec.tool_material = spec.material;
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
    [[nodiscard]] double pin_y() const {
        const auto& p = sim.particles();
        return double(p.position(p.index_of(sp.loaded.front()))[1]);
    }
};

/// The paper's compression block at diameter d between steel platens, the top one at `speed`.
struct block {
    using walls = floe::field::walls<floe::contact::hertz>;
    using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                              floe::integrate::velocity_verlet, walls>;
    floe::simulation<model> sim{floe::disk2d<double>{0.07},
                                floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    block(double d, double speed) {
        auto spec = floe_test::specimen_of(test_kind::compression, d);
        spec.speed = speed;
        spec.plates = floe::scene::plate_kind::platens;
        sim.field<walls>().set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}});
        spec.material = sim.add_material(floe_test::ice<double>());
        spec.tool_material = sim.add_material({.density = 7850, .youngs_modulus = 200e9, .poisson = 0.3});
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
    [[nodiscard]] double platen_y() const { return sim.field<walls>().point_at(sp.top_platen, sim.time())[1]; }
};

drive_options adaptive() {
    drive_options o;
    o.mode = drive_mode::adaptive;
    return o;
}

/// Writes `first` (stopped, with its test state `st`) to a checkpoint at `path`, reads it into
/// `resumed` and runs the test on to its end: the curve and the drive's travel must be those of
/// `a`, the run that never stopped. Returns the resumed run's outcome.
template <class Test>
floe::measure::test_outcome resumed_matches(const floe::measure::test_outcome& a, Test& first,
                                            const floe::measure::test_state& st, Test& resumed,
                                            const floe::measure::test_options& opt, const std::filesystem::path& path) {
    floe::io::save_checkpoint(path, first.sim, st);
    floe::measure::test_state st2;
    floe::io::load_checkpoint(path, resumed.sim, st2);
    std::filesystem::remove(path);
    auto b = floe::measure::run_specimen_test(resumed.sim, resumed.sp, opt, st2, [](double, double) {},
                                              [](const auto&, const floe::measure::test_state&) { return true; });
    REQUIRE(a.curve.size() == b.curve.size());
    for (std::size_t k = 0; k < a.curve.size(); ++k) {
        CHECK(a.curve[k].deflection == b.curve[k].deflection);
        CHECK(a.curve[k].load == b.curve[k].load);
    }
    CHECK(a.drive.travelled == b.drive.travelled);
    return b;
}

/// A specimen whose most loaded bond's utilisation grows as (u / u_1)^p with the travel u
/// (u_1: the travel of the first break), driven with `o` and observed every `sample` seconds
/// (the drive's speed integrated in steps of `step`). Returns the speed and the utilisation
/// when r first reaches `slow_at`, and the largest acceleration seen.
struct synthetic_run {
    double speed_at_slow = 0.0, r_at_lock = -1.0, peak_speed = 0.0, peak_acceleration = 0.0;
    bool reached = false;
};
synthetic_run run_synthetic(const drive_options& o, double u_1, double p, double sample = 1e-4, double step = 1e-6) {
    drive_state st;
    quasi_static_drive drive(o, st, v0);
    synthetic_run out;
    double t = 0.0, v_prev = drive.speed(0.0);
    const auto per_sample = static_cast<int>(std::lround(sample / step));
    for (int k = 0; k < 200000 && !out.reached; ++k) {
        for (int s = 0; s < per_sample; ++s) {
            const double v = drive.speed(t);
            drive.advance(v, step);
            out.peak_acceleration = std::max(out.peak_acceleration, std::abs(v - v_prev) / step);
            out.peak_speed = std::max(out.peak_speed, v);
            v_prev = v;
            t += step;
        }
        const double r = std::pow(drive.travelled() / u_1, p);
        drive.observe(t, r, false);
        if (drive.locked() && out.r_at_lock < 0.0) out.r_at_lock = r;
        if (r >= o.slow_at) {
            out.reached = true;
            out.speed_at_slow = drive.speed(t);
        }
    }
    return out;
}

} // namespace

TEST_SUITE("measure") {
    TEST_CASE("adaptive drive: the speed ramps from the base speed to the top by a raised cosine of bounded acceleration") {
        drive_options o = adaptive();
        drive_state st;
        const quasi_static_drive drive(o, st, v0);
        const double top = o.max_factor * v0;
        CHECK(drive.top_speed() == doctest::Approx(top));
        CHECK(drive.speed(0.0) == doctest::Approx(v0));
        CHECK(drive.speed(o.ramp_time) == doctest::Approx(top));
        CHECK(drive.speed(10.0 * o.ramp_time) == doctest::Approx(top));
        CHECK(drive.speed(0.5 * o.ramp_time) == doctest::Approx(0.5 * (v0 + top)));
        // the acceleration: zero at both ends, pi (F - 1) v0 / (2 T_r) at most, in the middle
        const double h = 1e-7;
        const auto accel = [&](double t) { return (drive.speed(t + h) - drive.speed(t - h)) / (2 * h); };
        CHECK(accel(h) < 1e-3 * drive.max_acceleration());
        CHECK(accel(o.ramp_time - h) < 1e-3 * drive.max_acceleration());
        CHECK(accel(0.5 * o.ramp_time) == doctest::Approx(drive.max_acceleration()).epsilon(1e-6));
        double peak = 0.0;
        for (double t = h; t < o.ramp_time; t += o.ramp_time / 1000) peak = std::max(peak, accel(t));
        CHECK(peak <= drive.max_acceleration() * (1 + 1e-6));
        CHECK(drive.max_acceleration() ==
              doctest::Approx(std::numbers::pi * (o.max_factor - 1) * v0 / (2 * o.ramp_time)));
    }

    TEST_CASE("adaptive drive: far from failure the tool stays at the top speed") {
        drive_state st;
        quasi_static_drive drive(adaptive(), st, v0);
        drive.advance(drive.top_speed(), 0.05); // 2 mm of travel, and the most loaded bond at 1 %
        drive.observe(0.05, 0.01, false);
        CHECK(drive.speed(0.06) == doctest::Approx(drive.top_speed()));
        CHECK_FALSE(drive.locked());
    }

    TEST_CASE("adaptive drive: the tool is back at the base speed before the most loaded bond reaches slow_at") {
        // a linear rise, and convex ones (contacts that stiffen; the paper's beam is near p = 1.2 at the
        // end), with the first break at 1.5 mm
        for (const double p : {1.0, 1.3, 1.5}) {
            CAPTURE(p);
            const auto o = adaptive();
            const auto run = run_synthetic(o, 1.5e-3, p);
            REQUIRE(run.reached);
            CHECK(run.peak_speed == doctest::Approx(o.max_factor * v0)); // it did go fast
            CHECK(run.speed_at_slow == doctest::Approx(v0).epsilon(1e-12));
            CHECK(run.r_at_lock > 0.0);
            CHECK(run.r_at_lock <= o.slow_at);
            CHECK(run.r_at_lock > 0.8); // and not long before
            // the acceleration stays bounded by the ramps' (a step of 1 us resolves it)
            drive_state st;
            const quasi_static_drive drive(o, st, v0);
            CHECK(run.peak_acceleration <= 1.01 * drive.max_acceleration());
        }
    }

    TEST_CASE("adaptive drive: a broken bond sets the base speed at once and with resume_below = 0 for good") {
        drive_options o = adaptive();
        o.resume_below = 0.0;
        drive_state st;
        quasi_static_drive drive(o, st, v0);
        drive.advance(drive.top_speed(), 0.01);
        drive.observe(0.02, 0.5, 1);
        CHECK(drive.locked());
        CHECK(drive.speed(0.02) == v0);
        drive.observe(0.5, 0.01, 1); // the load fell, long ago: still the base speed
        CHECK(drive.speed(1.0) == v0);
        CHECK(st.base_since == doctest::Approx(0.02));
        CHECK(st.resumes == 0);
    }

    TEST_CASE("adaptive drive: after a break it speeds up again once no bond broke for settle_time and r is below resume_below") {
        const drive_options o = adaptive();
        drive_state st;
        quasi_static_drive drive(o, st, v0);
        drive.advance(drive.top_speed(), 0.01);
        drive.observe(0.01, 0.3, 0); // fast, the slope 0.3 / 0.4 mm
        const double slope_before = st.slope;
        REQUIRE(slope_before > 0.0);
        drive.observe(0.02, 0.5, 2); // two bonds broke: at v0 at once
        CHECK(drive.speed(0.02) == v0);
        drive.observe(0.02 + 0.5 * o.settle_time, 0.3, 2); // not settled yet
        CHECK(drive.locked());
        drive.observe(0.02 + 0.9 * o.settle_time, 0.3, 3); // another break: the wait starts again
        drive.observe(0.02 + 1.5 * o.settle_time, 0.3, 3);
        CHECK(drive.locked());
        drive.observe(0.02 + 2.0 * o.settle_time, 0.95, 3); // settled, but a bond is near its strength
        CHECK(drive.locked());
        const double t = 0.02 + 2.5 * o.settle_time;
        drive.observe(t, o.resume_below - 0.01, 3); // settled and far from failure: up again
        CHECK_FALSE(drive.locked());
        CHECK(st.resumes == 1);
        CHECK(drive.speed(t) == v0);
        CHECK(drive.speed(t + o.ramp_time) == doctest::Approx(drive.top_speed()));
        // the rise after a resume is assumed at least as steep as before the break
        CHECK(drive.rise_per_travel(st.origin_u, st.origin_r) >= slope_before);
        // and a break during the ramp: v0 at once
        drive.observe(t + 0.5 * o.ramp_time, 0.75, 4);
        CHECK(drive.locked());
        CHECK(drive.speed(t + 0.5 * o.ramp_time) == v0);
    }

    TEST_CASE("adaptive drive: resumed after a break it is back at the base speed before r reaches resume_below") {
        // the synthetic specimen: r = u / u_1 up to the first break, where r drops to 0.1 and then
        // rises at the same rate up to the second break at r = 1; every break is at v0
        const drive_options o = adaptive();
        drive_state st;
        quasi_static_drive drive(o, st, v0);
        const double u_1 = 1.5e-3, step = 1e-6;
        double t = 0.0, u_break = -1.0, worst = 0.0, fastest = 0.0;
        std::uint64_t broken = 0;
        bool again = false;
        for (int k = 0; k < 200000 && !again; ++k) {
            for (int s = 0; s < 100; ++s) {
                drive.advance(drive.speed(t), step);
                t += step;
            }
            const double u = drive.travelled();
            const double r = u_break < 0.0 ? u / u_1 : 0.1 + (u - u_break) / u_1;
            if (r >= 1.0) {
                CHECK(drive.speed(t) == doctest::Approx(v0).epsilon(1e-12));
                if (u_break < 0.0) u_break = u;
                else again = true;
                ++broken;
            } else if (st.resumes > 0 && drive.speed(t) > v0 * (1 + 1e-12)) {
                worst = std::max(worst, r);
                fastest = std::max(fastest, drive.speed(t));
            }
            drive.observe(t, r, broken);
        }
        REQUIRE(again);
        CHECK(st.resumes == 1); // one resume per break: none while it waits at v0 for the next
        MESSAGE("after the resume: up to " << fastest / v0 << " v0, faster than v0 up to r = " << worst);
        CHECK(fastest > 0.5 * drive.top_speed());
        CHECK(worst <= o.resume_below); // faster than v0 only below resume_below
        CHECK(worst > o.resume_below - 0.1); // and not long before
    }

    TEST_CASE("adaptive drive: a factor of 1 is the constant drive") {
        drive_options o = adaptive();
        o.max_factor = 1.0;
        const auto run = run_synthetic(o, 1e-3, 1.0);
        CHECK(run.peak_speed == v0);
        CHECK(run.speed_at_slow == v0);
    }

    TEST_CASE("adaptive drive: bad parameters are refused with their name") {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const auto refused = [](auto set, const std::string& what) {
            drive_options o = adaptive();
            set(o);
            CAPTURE(what);
            try {
                o.validate();
                FAIL("accepted");
            } catch (const floe::invalid_argument& e) {
                CHECK(std::string(e.what()).find(what) != std::string::npos);
            }
        };
        refused([&](drive_options& o) { o.max_factor = nan; }, "max factor");
        refused([](drive_options& o) { o.max_factor = 0.5; }, "max factor");
        refused([](drive_options& o) { o.max_factor = -2.0; }, "max factor");
        refused([](drive_options& o) { o.max_factor = std::numeric_limits<double>::infinity(); }, "max factor");
        refused([](drive_options& o) { o.ramp_time = 0.0; }, "ramp time");
        refused([&](drive_options& o) { o.ramp_time = nan; }, "ramp time");
        refused([](drive_options& o) { o.slow_at = 0.0; }, "slow-at");
        refused([](drive_options& o) { o.slow_at = 1.5; }, "slow-at");
        refused([](drive_options& o) { o.margin = 0.9; }, "margin");
        refused([](drive_options& o) { o.resume_below = o.slow_at; }, "resume-below");
        refused([](drive_options& o) { o.resume_below = -0.1; }, "resume-below");
        refused([](drive_options& o) { o.settle_time = 0.0; }, "settle time");
        drive_state st;
        CHECK_THROWS_AS(quasi_static_drive(adaptive(), st, 0.0), floe::invalid_argument);
        CHECK_NOTHROW(adaptive().validate());
    }

    TEST_CASE("adaptive drive: the summed travel is the pin's, and the beam breaks at the base speed") {
        beam b(0.02);
        const double y0 = b.pin_y();
        floe::measure::test_options opt;
        opt.drive = adaptive();
        const auto out = floe::measure::run_specimen_test(b.sim, b.sp, opt, [](double, double) {});
        REQUIRE(out.failed);
        const double travel = out.curve.back().deflection;
        CHECK(travel == doctest::Approx(y0 - b.pin_y()).epsilon(1e-9));
        CHECK(out.drive.top_reached == doctest::Approx(opt.drive.max_factor * v0));
        CHECK(out.speed_at_first_break == doctest::Approx(v0).epsilon(1e-12));
        CHECK(out.drive.base_since > 0.0);
        CHECK(out.drive.base_utilisation <= opt.drive.slow_at);
        // the constant drive's travel is the speed times the time, as before
        beam c(0.02);
        floe::measure::test_options copt;
        copt.max_time = 0.01;
        const auto cout = floe::measure::run_specimen_test(c.sim, c.sp, copt, [](double, double) {});
        CHECK(cout.curve.back().deflection == doctest::Approx(v0 * c.sim.time()));
        CHECK(cout.curve.back().deflection == doctest::Approx(y0 - c.pin_y()).epsilon(1e-9));
    }

    TEST_CASE("adaptive drive: a run resumed from a checkpoint mid-ramp has every bit of the run that never stopped") {
        floe::measure::test_options opt;
        opt.drive = adaptive();
        opt.max_time = 0.03; // past the ramp up and the slow-down's start
        beam whole(0.02);
        const auto a = floe::measure::run_specimen_test(whole.sim, whole.sp, opt, [](double, double) {});

        const auto path = std::filesystem::temp_directory_path() / "floe-drive-test-resume.ckpt";
        beam first(0.02);
        floe::measure::test_state st;
        int samples = 0;
        const auto stop_at = [&](const auto&, const floe::measure::test_state&) { return ++samples < 37; };
        (void)floe::measure::run_specimen_test(first.sim, first.sp, opt, st, [](double, double) {}, stop_at);
        REQUIRE(st.drive.duration > 0.0);
        REQUIRE(st.curve.size() == 37);
        beam resumed(0.02);
        (void)resumed_matches(a, first, st, resumed, opt, path);
    }

    TEST_CASE("adaptive drive: the top platen moves with the drive and its travel is the summed one") {
        block b(0.02, v0);
        const double y0 = b.platen_y();
        floe::measure::test_options opt;
        opt.drive = adaptive();
        opt.max_time = 0.02; // past the ramp up
        const auto out = floe::measure::run_specimen_test(b.sim, b.sp, opt, [](double, double) {});
        CHECK(out.drive.top_reached == doctest::Approx(opt.drive.max_factor * v0));
        CHECK(out.curve.back().deflection > 10.0 * v0 * opt.max_time); // it went fast
        CHECK(out.curve.back().deflection == doctest::Approx(y0 - b.platen_y()).epsilon(1e-9));
        CHECK(out.curve.back().load > 0.0);
    }
}

namespace {

/// The test `c` with the constant drive and its copy `a` with the adaptive one, both to failure:
/// E_s and the strength of `a` within `tolerance` of `c`'s; returns `a`'s outcome.
template <class Test>
floe::measure::test_outcome against_constant(Test& c, Test& a, double tolerance) {
    floe::measure::test_options opt;
    const auto base = floe::measure::run_specimen_test(c.sim, c.sp, opt, [](double, double) {});
    opt.drive = adaptive();
    auto fast = floe::measure::run_specimen_test(a.sim, a.sp, opt, [](double, double) {});
    REQUIRE(base.failed);
    REQUIRE(fast.failed);
    MESSAGE("E_s " << fast.result.modulus / base.result.modulus - 1 << ", strength "
                   << fast.result.strength / base.result.strength - 1 << ", steps " << c.sim.step_count() << " / "
                   << a.sim.step_count());
    CHECK(floe_test::rel_err(fast.result.modulus, base.result.modulus) < tolerance);
    CHECK(floe_test::rel_err(fast.result.strength, base.result.strength) < tolerance);
    return fast;
}

} // namespace

TEST_SUITE("validation") {
    TEST_CASE("validation: the adaptive drive with platens resumes after the first breaks and gives E_s and sigma_c of the constant drive within 1 % at d = 20 mm") {
        // 1 %: the bending test's tolerance; measured -0.05 % (E_s) and -0.00 % (sigma_c), in 46 % of the steps
        constexpr double tolerance = 0.01;
        block c(0.02, v0), a(0.02, v0);
        const auto fast = against_constant(c, a, tolerance);
        CHECK(fast.drive.resumes >= 1); // the first breaks come at a fraction of P_max: it sped up again
        CHECK(2 * a.sim.step_count() < c.sim.step_count());
    }

    TEST_CASE("validation: a compression run resumed from a checkpoint taken after the drive sped up again has every bit of the run that never stopped") {
        floe::measure::test_options opt;
        opt.drive = adaptive();
        block whole(0.02, v0);
        const auto a = floe::measure::run_specimen_test(whole.sim, whole.sp, opt, [](double, double) {});
        REQUIRE(a.failed);
        REQUIRE(a.drive.resumes >= 1);

        const auto path = std::filesystem::temp_directory_path() / "floe-drive-test-resume-compression.ckpt";
        block first(0.02, v0);
        floe::measure::test_state st;
        int after = 0; // samples since the resume: stop in its ramp
        const auto stop_at = [&](const auto&, const floe::measure::test_state& s) {
            return s.drive.resumes == 0 || ++after < 25;
        };
        (void)floe::measure::run_specimen_test(first.sim, first.sp, opt, st, [](double, double) {}, stop_at);
        REQUIRE(st.drive.resumes == 1);
        REQUIRE(st.drive.duration > 0.0);
        block resumed(0.02, v0);
        const auto b = resumed_matches(a, first, st, resumed, opt, path);
        CHECK(a.drive.resumes == b.drive.resumes);
    }

    TEST_CASE("validation: the adaptive drive gives E_s and sigma_f of the constant drive within 1 % at d = 10 mm") {
        // 1 %: the task's tolerance; measured +0.29 % (E_s) and +0.09 % (sigma_f)
        constexpr double tolerance = 0.01;
        beam c(0.01), a(0.01);
        const auto fast = against_constant(c, a, tolerance);
        CHECK(fast.speed_at_first_break == doctest::Approx(v0).epsilon(1e-12));
        CHECK(a.sim.step_count() * 5 < c.sim.step_count()); // it is the point of the drive
    }
}
