// SPDX-License-Identifier: MIT
// The specimen tests' pictures (snapshots.hpp draws them): a snapshot of the specimen at a
// moment of the run, the load curve with the snapshot moments on it, and the choice of those
// moments (the first break, the peak, the drop after it).
#pragma once

#include "snapshots.hpp"

#include <floe/measure/load_curve.hpp>
#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace snap {

/// Writes DIR/TAG.dat (one row per particle: x y r vx sigma_xx sigma_yy, SI units; the
/// specimen's particles [first_specimen, first_specimen + specimen_particles) as the first
/// block, then, after two blank lines, the tools, which are drawn grey) and DIR/TAG_breaks.dat
/// (x y of the centre of every broken bond so far, from sim.breaks()), and renders them with
/// gnuplot (`render`) into DIR/TAG_vx.png (coloured by the x-velocity, m/s), DIR/TAG_sxx.png
/// (sigma_xx, MPa) and DIR/TAG_syy.png (sigma_yy, MPa), in mm, `title` above; the long beam
/// gets a magnified panel about its broken bonds. In 3D only a slice is drawn,
/// |z - z_s| < d/2 with z_s the particle layer nearest the specimen's mid-plane (the title says
/// so), with the broken bonds of all layers.
///
/// Returns the three PNGs, then TAG.dat, TAG_breaks.dat and TAG.gp. Throws std::invalid_argument
/// when `stress` is not one tensor per particle or `tag` is not a plain file name, and
/// std::runtime_error naming the path or the command when DIR cannot be written or gnuplot is
/// missing or fails.
template <class Sim>
std::vector<std::filesystem::path> write_snapshot(const Sim& sim, std::span<const stress_tensor> stress,
                                                  const floe::scene::specimen& spec, const std::filesystem::path& dir,
                                                  const std::string& tag, const std::string& title) {
    constexpr int D = Sim::dim;
    const auto& p = sim.particles();
    if (stress.size() != p.size())
        throw std::invalid_argument(fmt::format("{} stress tensors for {} particles", stress.size(), p.size()));
    detail::check_tag(tag);
    detail::prepare_dir(dir);
    const double d = spec.spec.d;
    const bool bending = spec.spec.kind == floe::scene::test_kind::bending;

    // 3D: a slice one particle thick, centred on the particle layer nearest the mid-plane (the
    // close-packed layers are 0.82 d apart: about the mid-plane itself, an even number of layers
    // would put two of them, offset by d/2, on top of each other)
    double z_slice = 0.0;
    if constexpr (D == 3) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t n = 0; n < spec.specimen_particles; ++n) {
            const double z = double(p.x(2)[p.index_of(floe::particle_id(spec.first_specimen + n))]);
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
        const double z_mid = 0.5 * (lo + hi);
        z_slice = lo;
        for (std::size_t n = 0; n < spec.specimen_particles; ++n) {
            const double z = double(p.x(2)[p.index_of(floe::particle_id(spec.first_specimen + n))]);
            if (std::abs(z - z_mid) < std::abs(z_slice - z_mid)) z_slice = z;
        }
    }
    auto drawn = [&](std::size_t k) {
        if constexpr (D == 3) return std::abs(double(p.x(2)[k]) - z_slice) < 0.5 * d;
        else {
            (void)k;
            return true;
        }
    };
    picture pic;
    auto row = [&](std::size_t k) {
        return picture::row{double(p.x(0)[k]), double(p.x(1)[k]), double(p.radius()[k]), double(p.v(0)[k]),
                            stress[k][0], stress[k][4]};
    };
    for (std::size_t n = 0; n < spec.specimen_particles; ++n) {
        const std::size_t k = p.index_of(floe::particle_id(spec.first_specimen + n));
        if (drawn(k)) pic.body.push_back(row(k));
    }
    for (const auto* group : {&spec.loaded, &spec.fixed})
        for (const auto id : *group) {
            const std::size_t k = p.index_of(id);
            if (drawn(k)) pic.tools.push_back(row(k));
        }
    if (pic.body.empty()) throw std::invalid_argument("the specimen has no particles to draw");
    const auto& breaks = sim.breaks();
    for (const auto& b : breaks) pic.breaks.push_back({b.position[0], b.position[1]});
    pic.d = d;
    pic.title = title;
    pic.heading = title;
    if constexpr (D == 3) {
        pic.heading += fmt::format(" (3D: slice |z - {:.1f} mm| < d/2)", 1e3 * z_slice);
        pic.legend = fmt::format("mid-plane layer z = {:.1f} mm; grey: {}; ×: broken bonds of all layers ({})",
                                 1e3 * z_slice, bending ? "pin and supports" : "plates", breaks.size());
    } else {
        pic.legend = fmt::format("grey: {}; ×: broken bonds ({})", bending ? "pin and supports" : "plates", breaks.size());
    }
    pic.dat_comment = fmt::format("# specimen particles ({}), then after two blank lines the tools ({})\n"
                                  "# x (m) y (m) r (m) vx (m/s) sigma_xx (Pa) sigma_yy (Pa)\n",
                                  pic.body.size(), pic.tools.size());
    pic.breaks_comment = fmt::format("# centre of each broken bond, in the order they broke ({})\n# x (m) y (m)\n",
                                     breaks.size());
    return render(pic, dir, tag);
}

/// Writes DIR/load_curve.dat (time, U, P, broken bonds; then the marks) and DIR/load_curve.gp
/// and renders DIR/load_curve.png: the load P (N) against the tool displacement U (mm), the
/// broken bonds on the right axis, and each of `marks` (time s, on the curve's clock; tag) as a
/// point on the curve sample nearest to that time, labelled with its tag. Returns the PNG.
/// Throws std::invalid_argument for an empty curve, std::runtime_error as write_snapshot.
inline std::filesystem::path write_load_curve(std::span<const floe::measure::curve_point> curve,
                                              const std::filesystem::path& dir,
                                              std::span<const std::pair<double, std::string>> marks,
                                              const std::string& title) {
    if (curve.empty()) throw std::invalid_argument("the load curve is empty");
    detail::prepare_dir(dir);
    std::string dat = fmt::format("# {}\n# time (s) U (mm) P (N) broken bonds\n", title);
    double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo;
    for (const auto& c : curve) {
        dat += fmt::format("{:.9g} {:.9g} {:.9g} {}\n", c.time, 1e3 * c.deflection, c.load, c.broken);
        u_lo = std::min(u_lo, 1e3 * c.deflection);
        u_hi = std::max(u_hi, 1e3 * c.deflection);
    }
    struct placed {
        double u, load, time;
        std::string tag;
    };
    std::vector<placed> at;
    for (const auto& [time, tag] : marks) {
        auto it = std::lower_bound(curve.begin(), curve.end(), time,
                                   [](const floe::measure::curve_point& c, double t) { return c.time < t; });
        if (it == curve.end()) --it;
        else if (it != curve.begin() && time - std::prev(it)->time < it->time - time) --it;
        at.push_back({1e3 * it->deflection, it->load, time, tag});
    }
    dat += "\n\n# marks: U (mm) P (N) tag time (s)\n";
    for (const auto& m : at) dat += fmt::format("{:.9g} {:.9g} {} {:.9g}\n", m.u, m.load, detail::gp_string(m.tag), m.time);
    detail::write_file(dir / "load_curve.dat", dat);

    std::string gp = fmt::format("# {}\n", title) + detail::terminal(1200, 800, 16);
    gp += "set output \"load_curve.png\"\n";
    gp += fmt::format("set title {} noenhanced\n", detail::gp_string(title));
    gp += "set xlabel \"tool displacement U (mm)\"\nset ylabel \"load P (N)\"\nset y2label \"broken bonds\"\n"
          "set ytics nomirror\nset y2tics\nset y2range [0:*]\nset tics out\nset grid lc rgb \"grey85\"\n"
          "set key top left box opaque\nset offsets 0, graph 0.12, graph 0.1, 0\n";
    // marks close together along U get their labels stacked, so they stay readable
    std::vector<std::size_t> order(at.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return at[a].u < at[b].u; });
    double p_lo = std::numeric_limits<double>::infinity(), p_hi = -p_lo;
    for (const auto& c : curve) {
        p_lo = std::min(p_lo, c.load);
        p_hi = std::max(p_hi, c.load);
    }
    const double close_u = 0.06 * std::max(u_hi - u_lo, 1e-12), close_p = 0.06 * std::max(p_hi - p_lo, 1e-12);
    int level = 0;
    for (std::size_t n = 0; n < order.size(); ++n) {
        const auto& m = at[order[n]];
        const bool near = n > 0 && m.u - at[order[n - 1]].u < close_u && std::abs(m.load - at[order[n - 1]].load) < close_p;
        level = near ? level + 1 : 0;
        gp += fmt::format("set label {} {} at {:.9g},{:.9g} left offset character 1.2,{:.2f} front noenhanced\n", n + 1,
                          detail::gp_string(m.tag), m.u, m.load, 0.6 + 1.3 * level);
    }
    gp += "plot \"load_curve.dat\" index 0 using 2:3 with lines lw 2 lc rgb \"#1f4e9a\" title \"load P\", \\\n"
          "     \"\" index 0 using 2:4 axes x1y2 with steps lw 1.2 dt 2 lc rgb \"grey45\" title \"broken bonds\"";
    if (!at.empty())
        gp += ", \\\n     \"\" index 1 using 1:2 with points pt 7 ps 1.4 lc rgb \"#b2182b\" title \"snapshots\"";
    gp += "\nunset output\n";
    detail::write_file(dir / "load_curve.gp", gp);
    const auto png = dir / "load_curve.png";
    detail::run_gnuplot(dir, "load_curve.gp", {png});
    return png;
}

/// When to take the snapshots "around failure", decided sample by sample as a run goes:
///
///   first_break  the first sample with a broken bond;
///   peak         each sample, from the first break on, at which the load rises above its
///                running maximum (over the whole run): the snapshot is written again each
///                time, over the previous one, so what stays is the last frame at the maximum
///                (none when the maximum came before the first break);
///   post_peak    the first sample, after the first break, at which the load has dropped to
///                `drop` (90 %) of its running maximum; "peak" is not taken after it;
///   failed       the run ended (`finished`).
///
///     snap::moments m;
///     ... after each sample:
///     for (const auto& tag : m.after_sample(time, load, sim.breaks().size()))
///         snap::write_snapshot(sim, stress, spec, dir, tag, title);
///     ... at the end:
///     if (auto tag = m.finished()) snap::write_snapshot(sim, stress, spec, dir, *tag, title);
///     snap::write_load_curve(curve, dir, m.marks(), title);
class moments {
public:
    /// `drop`: the fraction of the running maximum the load falls to at "post_peak", in (0, 1).
    explicit moments(double drop = 0.9) : drop_(drop) {
        if (!(drop > 0.0 && drop < 1.0)) throw std::invalid_argument("the post-peak drop must lie in (0, 1)");
    }

    /// After a sample at `time` (s) with load `load` (N) and `broken` bonds broken so far: the
    /// tags of the snapshots to take of the state now, in order, usually none. One sample can
    /// be two moments ("first_break" and "peak"); after `finished`, none.
    [[nodiscard]] std::vector<std::string> after_sample(double time, double load, std::size_t broken) {
        std::vector<std::string> tags;
        if (failed_) return tags;
        last_time_ = time;
        const bool rise = load > max_load_;
        if (rise) max_load_ = load;
        if (broken == 0) return tags;
        if (!first_break_) {
            first_break_ = time;
            tags.emplace_back("first_break");
        }
        if (post_peak_) return tags;
        if (rise) {
            peak_ = time;
            tags.emplace_back("peak");
        } else if (max_load_ > 0.0 && load <= drop_ * max_load_) {
            post_peak_ = time;
            tags.emplace_back("post_peak");
        }
        return tags;
    }

    /// The run ended: "failed" the first time (at the last sample's time), nothing after.
    [[nodiscard]] std::optional<std::string> finished() {
        if (failed_) return std::nullopt;
        failed_ = last_time_;
        return "failed";
    }

    /// (time s, tag) of each moment taken so far, in time order, "peak" at its last frame: the
    /// marks for `write_load_curve`.
    [[nodiscard]] std::vector<std::pair<double, std::string>> marks() const {
        std::vector<std::pair<double, std::string>> out;
        if (first_break_) out.emplace_back(*first_break_, "first_break");
        if (peak_) out.emplace_back(*peak_, "peak");
        if (post_peak_) out.emplace_back(*post_peak_, "post_peak");
        if (failed_) out.emplace_back(*failed_, "failed");
        return out;
    }

    /// The largest load seen so far, N (-inf before the first sample).
    [[nodiscard]] double max_load() const noexcept { return max_load_; }

private:
    double drop_;
    double max_load_ = -std::numeric_limits<double>::infinity();
    double last_time_ = 0.0;
    std::optional<double> first_break_, peak_, post_peak_, failed_;
};

} // namespace snap
