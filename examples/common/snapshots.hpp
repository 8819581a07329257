// SPDX-License-Identifier: MIT
// Pictures of particles without a visualisation program, drawn by gnuplot: the crack pattern as
// PNG snapshots coloured like the ice-beam paper's Figs. 3 and 4 (x-velocity, sigma_xx,
// sigma_yy). The specimen tests' pictures and load curve are in specimen_snapshots.hpp.
//
// Each snapshot is DIR/TAG.dat (the drawn particles), DIR/TAG_breaks.dat (the broken bonds) and
// DIR/TAG.gp, the gnuplot script that renders them into DIR/TAG_vx.png, TAG_sxx.png and
// TAG_syy.png; the script names its files relative to DIR, so `cd DIR && gnuplot TAG.gp` draws
// them again after editing. A specimen much longer than high (the 700 x 70 mm beam) gets a second
// panel, magnified, centred on the broken bonds. The colour scale is symmetric about zero and
// reaches the 99th percentile of |value| over the drawn specimen, so the few particles thrown
// off at failure or pressed under the pin do not wash out the rest (beyond it colours saturate).
//
// `render` draws any such picture of particles on a plane with lines over them (the ice
// example's sheet with its structure and water line); `write_snapshot` (specimen_snapshots.hpp)
// fills one from a specimen.
//
// Running gnuplot (which program, which terminal) is in gnuplot.hpp.
#pragma once

#include "gnuplot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>


namespace snap {

/// Per-particle stress, Pa, row-major 3x3 (xx, xy, xz, yx, yy, yz, zx, zy, zz), indexed like the store.
using stress_tensor = std::array<double, 9>;


/// Lengths on a picture: the data stay in metres, the axes show them in this unit.
struct length_unit {
    double scale;       ///< unit per metre
    const char* factor; ///< `scale` as the gnuplot script writes it
    const char* name;
    int decimals; ///< of the detail panel's range in its title
};
inline constexpr length_unit millimetres{1e3, "1e3", "mm", 0};
inline constexpr length_unit metres{1.0, "1", "m", 1};

/// One colouring of a picture: the data column (1-based, of x y r vx sigma_xx sigma_yy), the
/// factor from SI to what the colour bar shows, its label and the suffix of its PNG.
struct colouring {
    const char* suffix;
    int column;
    double scale;
    const char* label;
};
inline constexpr colouring by_vx{"vx", 4, 1.0, "v_x (m/s)"};
inline constexpr colouring by_sxx{"sxx", 5, 1e-6, "σ_{xx} (MPa)"};
inline constexpr colouring by_syy{"syy", 6, 1e-6, "σ_{yy} (MPa)"};

/// What `render` draws: particles on the picture's plane (the first two coordinates, m), some
/// of them grey (tools), the broken bonds as crosses, and lines (a water line, a structure),
/// with the texts above it. A scene's own function fills it from its simulation
/// (`write_snapshot` for a specimen).
struct picture {
    /// x y r vx sigma_xx sigma_yy: m, m, m, m/s, Pa, Pa
    using row = std::array<double, 6>;
    std::vector<row> body;  ///< coloured
    std::vector<row> tools; ///< grey
    std::vector<std::array<double, 2>> breaks; ///< centres of the broken bonds, m
    /// A polyline through `points` (m) in gnuplot's `style` ("lw 2 lc rgb \"black\"").
    struct line {
        std::vector<std::array<double, 2>> points;
        std::string style;
    };
    std::vector<line> lines; ///< drawn over the particles; the window takes in their points
    double d = 0.0;          ///< particle diameter, m: the padding, the crosses, the outlines
    length_unit unit = millimetres;
    std::string vertical = "y"; ///< the name of the second coordinate on its axis
    std::string title;          ///< first line of the data files, and `heading` when that is empty
    std::string heading;        ///< above the picture
    std::string legend;         ///< below the heading
    std::string dat_comment;    ///< the .dat's comment lines after the title ("# ...\n")
    std::string breaks_comment; ///< the same for TAG_breaks.dat
    /// x range (m) of the magnified panel a long, thin scene gets below the whole; empty:
    /// three heights (at least 12 d) about the median broken bond.
    std::optional<std::array<double, 2>> detail;
    std::vector<colouring> colourings{by_vx, by_sxx, by_syy};
};

/// Writes DIR/TAG.dat (`pic.body`, then after two blank lines `pic.tools`), DIR/TAG_breaks.dat,
/// with lines DIR/TAG_lines.dat (one block per line), and DIR/TAG.gp, and renders each of
/// `pic.colourings` with gnuplot into DIR/TAG_SUFFIX.png: each particle a filled circle of its
/// radius on equal axes, a blue-white-red scale centred on zero (99th percentile of |value|),
/// tools grey, broken bonds as small black crosses, the lines on top. A scene much wider than
/// high gets a second, magnified panel (`pic.detail`). Returns the PNGs, then TAG.dat,
/// TAG_breaks.dat, TAG_lines.dat (with lines) and TAG.gp. Throws std::invalid_argument when
/// `tag` is not a plain file name or there is nothing to draw, std::runtime_error naming the
/// path or the command when DIR cannot be written or gnuplot is missing or fails.
inline std::vector<std::filesystem::path> render(const picture& pic, const std::filesystem::path& dir,
                                                 const std::string& tag) {
    detail::check_tag(tag);
    if (pic.body.empty()) throw std::invalid_argument("the picture has no particles to draw");
    detail::prepare_dir(dir);
    const auto& body = pic.body;
    const auto& tools = pic.tools;
    const auto& breaks = pic.breaks;
    const double u = pic.unit.scale;
    const std::string ux = pic.unit.factor, uname = pic.unit.name;

    // --- data files ---------------------------------------------------------------------
    auto row = [](const picture::row& k) {
        return fmt::format("{:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", k[0], k[1], k[2], k[3], k[4], k[5]);
    };
    std::string dat = fmt::format("# {}\n{}", pic.title, pic.dat_comment);
    for (const auto& k : body) dat += row(k);
    dat += "\n\n# tools\n";
    for (const auto& k : tools) dat += row(k);
    std::string brk = fmt::format("# {}\n{}", pic.title, pic.breaks_comment);
    for (const auto& b : breaks) brk += fmt::format("{:.9g} {:.9g}\n", b[0], b[1]);
    const std::string dat_name = tag + ".dat", brk_name = tag + "_breaks.dat", gp_name = tag + ".gp";
    const std::string lines_name = tag + "_lines.dat";
    detail::write_file(dir / dat_name, dat);
    detail::write_file(dir / brk_name, brk);
    if (!pic.lines.empty()) {
        std::string text = fmt::format("# {}\n# x (m) {} (m), one block per line\n", pic.title, pic.vertical);
        for (std::size_t n = 0; n < pic.lines.size(); ++n) {
            text += n ? "\n\n" : "";
            for (const auto& q : pic.lines[n].points) text += fmt::format("{:.9g} {:.9g}\n", q[0], q[1]);
        }
        detail::write_file(dir / lines_name, text);
    }

    // --- layout, px; the data in the picture's unit ----------------------------------------
    double xa = std::numeric_limits<double>::infinity(), xb = -xa, ya = xa, yb = -xa, body_lo = xa, body_hi = -xa;
    for (const auto* group : {&body, &tools})
        for (const auto& k : *group) {
            const double x = u * k[0], y = u * k[1], r = u * k[2];
            xa = std::min(xa, x - r);
            xb = std::max(xb, x + r);
            ya = std::min(ya, y - r);
            yb = std::max(yb, y + r);
            if (group == &body) {
                body_lo = std::min(body_lo, y - r);
                body_hi = std::max(body_hi, y + r);
            }
        }
    for (const auto& l : pic.lines)
        for (const auto& q : l.points) {
            xa = std::min(xa, u * q[0]);
            xb = std::max(xb, u * q[0]);
            ya = std::min(ya, u * q[1]);
            yb = std::max(yb, u * q[1]);
        }
    const double d_u = u * pic.d;
    const double pad = std::max(0.04 * std::min(xb - xa, yb - ya), 0.5 * d_u);
    xa -= pad, xb += pad, ya -= pad, yb += pad;
    const double w = xb - xa, h = yb - ya;
    constexpr double left = 120, right = 230, top = 110, bottom = 90, gap = 110; // room for labels, px
    constexpr int font = 16;
    // a beam or a sheet: the whole above, a magnified region below (unless a given region is
    // most of the whole)
    const bool wide = h < 0.35 * w && !(pic.detail && u * ((*pic.detail)[1] - (*pic.detail)[0]) > 0.8 * w);
    std::vector<detail::panel> panels;
    double cw = 0, ch = 0;
    double zoom_lo = 0, zoom_hi = 0;
    if (wide) {
        const double wp = 1400, s1 = wp / w, hp1 = s1 * h;
        double wz = 0, xc = 0;
        if (pic.detail) {
            wz = u * ((*pic.detail)[1] - (*pic.detail)[0]);
            xc = 0.5 * u * ((*pic.detail)[0] + (*pic.detail)[1]);
        } else {
            // three specimen heights (at least 12 d), centred on the broken bonds
            wz = std::min(w, std::max(3.0 * (body_hi - body_lo), 12.0 * d_u));
            xc = 0.5 * (xa + xb);
            if (!breaks.empty()) {
                std::vector<double> xs;
                for (const auto& b : breaks) xs.push_back(u * b[0]);
                std::nth_element(xs.begin(), xs.begin() + std::ptrdiff_t(xs.size() / 2), xs.end());
                xc = xs[xs.size() / 2];
            }
        }
        zoom_lo = std::clamp(xc - 0.5 * wz, xa, xb - wz);
        zoom_hi = zoom_lo + wz;
        const double s2 = std::min(wp / wz, 440.0 / h), wp2 = s2 * wz, hp2 = s2 * h;
        cw = left + wp + right;
        ch = top + hp1 + gap + hp2 + bottom;
        panels.push_back({xa, xb, ya, yb, left, bottom + hp2 + gap, wp, hp1});
        panels.push_back({zoom_lo, zoom_hi, ya, yb, left + 0.5 * (wp - wp2), bottom, wp2, hp2});
    } else {
        const double s = std::min(1300.0 / w, 950.0 / h), wp = s * w, hp = s * h;
        cw = std::max(600.0, left + wp + right);
        ch = std::max(600.0, top + hp + bottom);
        panels.push_back({xa, xb, ya, yb, left + 0.5 * (cw - left - wp - right), bottom + 0.5 * (ch - top - hp - bottom),
                          wp, hp});
    }
    cw = std::round(cw);
    ch = std::round(ch);
    const detail::panel& last = panels.back();
    const double bar_bottom = last.bottom, bar_top = panels.front().bottom + panels.front().height;
    const double bar_left = panels.front().left + panels.front().width + 40;
    const std::string& heading = pic.heading.empty() ? pic.title : pic.heading;

    std::string gp = fmt::format("# {}\n# renders ", pic.title);
    for (std::size_t n = 0; n < pic.colourings.size(); ++n)
        gp += fmt::format("{}{}_{}.png", n == 0 ? "" : n + 1 == pic.colourings.size() ? " and " : ", ", tag,
                          pic.colourings[n].suffix);
    gp += fmt::format(" from {} and {}\n", dat_name, brk_name);
    std::vector<std::filesystem::path> pngs;
    for (const auto& f : pic.colourings) {
        std::vector<double> values;
        values.reserve(body.size());
        for (const auto& k : body) values.push_back(f.scale * k[std::size_t(f.column - 1)]);
        const double range = detail::symmetric_range(std::move(values));
        const std::string png = tag + "_" + f.suffix + ".png";
        pngs.push_back(dir / png);
        gp += "\nreset\n" + detail::terminal(int(cw), int(ch), font);
        gp += fmt::format("set output {}\n", detail::gp_string(png));
        gp += "set palette defined (0 \"#2166ac\", 0.2 \"#4393c3\", 0.4 \"#d1e5f0\", 0.5 \"#f7f7f7\", "
              "0.6 \"#fddbc7\", 0.8 \"#d6604d\", 1 \"#b2182b\")\n";
        gp += fmt::format("set cbrange [{:.6g}:{:.6g}]\nset cblabel {}\nset format cb \"%h\"\nset cbtics out nomirror\n",
                          -range, range, detail::gp_string(f.label));
        gp += fmt::format("set colorbox user origin screen {:.6f},{:.6f} size screen {:.6f},{:.6f}\n", bar_left / cw,
                          bar_bottom / ch, 28.0 / cw, (bar_top - bar_bottom) / ch);
        gp += fmt::format("unset key\nset tics out nomirror\nset border lw 1\nset ylabel \"{} ({})\"\n", pic.vertical, uname);
        if (!pic.lines.empty()) gp += "set clip two\n"; // a line across the detail panel has both ends outside it
        gp += fmt::format("set label 1 {} at screen 0.5,{:.6f} center font \",{}\" noenhanced\n",
                          detail::gp_string(heading), 1.0 - 38.0 / ch, font + 2);
        gp += fmt::format("set label 2 {} at screen 0.5,{:.6f} center font \",{}\" noenhanced\n",
                          detail::gp_string(pic.legend), 1.0 - 70.0 / ch, font - 2);
        gp += "set multiplot\n";
        for (std::size_t n = 0; n < panels.size(); ++n) {
            const auto& pa = panels[n];
            const double px_per_unit = pa.width / (pa.x1 - pa.x0), d_px = px_per_unit * d_u;
            const double cross_px = std::clamp(0.45 * d_px, 5.0, 14.0);
            gp += detail::place(pa, cw, ch);
            if (n > 0) {
                gp += "unset label 1\nunset label 2\nunset object 1\nunset colorbox\n";
                gp += fmt::format("set title \"detail, x = {:.{}f} to {:.{}f} {}\" font \",{}\"\n", pa.x0,
                                  pic.unit.decimals, pa.x1, pic.unit.decimals, uname, font - 2);
            }
            if (wide && n == 0) {
                gp += "unset xlabel\n";
                gp += fmt::format("set object 1 rectangle from {:.6g},{:.6g} to {:.6g},{:.6g} front fillstyle empty "
                                  "border lc rgb \"black\" lw 1.5 dashtype 2\n",
                                  zoom_lo, ya + 0.25 * pad, zoom_hi, yb - 0.25 * pad);
            } else {
                gp += fmt::format("set xlabel \"x ({})\"\n", uname);
            }
            // a thin outline shows the lattice where a particle is large enough on screen
            const std::string outline = d_px >= 10 ? "lw 0.5 lc palette fs solid 1.0 border lc rgb \"grey45\""
                                                  : "lc palette fs solid 1.0 noborder";
            std::vector<std::string> plots;
            plots.push_back(fmt::format("{} index 0 using ($1*{}):($2*{}):($3*{}):(column({})*{:g}) with circles "
                                        "{}",
                                        detail::gp_string(dat_name), ux, ux, ux, f.column, f.scale, outline));
            if (!tools.empty())
                plots.push_back(fmt::format("{} index 1 using ($1*{}):($2*{}):($3*{}) with circles "
                                            "lw 0.8 lc rgb \"grey70\" fs solid 1.0 border lc rgb \"grey30\"",
                                            detail::gp_string(dat_name), ux, ux, ux));
            if (!breaks.empty())
                plots.push_back(fmt::format("{} using ($1*{}):($2*{}) with points pt 2 ps {:.3f} lw 1.6 lc rgb \"black\"",
                                            detail::gp_string(brk_name), ux, ux, cross_px / 8.0));
            for (std::size_t l = 0; l < pic.lines.size(); ++l)
                plots.push_back(fmt::format("{} index {} using ($1*{}):($2*{}) with lines {}",
                                            detail::gp_string(lines_name), l, ux, ux, pic.lines[l].style));
            gp += "plot ";
            for (std::size_t i = 0; i < plots.size(); ++i) gp += (i ? ", \\\n     " : "") + plots[i];
            gp += "\n";
        }
        gp += "unset multiplot\nunset output\n";
    }
    detail::write_file(dir / gp_name, gp);
    detail::run_gnuplot(dir, gp_name, pngs);
    pngs.push_back(dir / dat_name);
    pngs.push_back(dir / brk_name);
    if (!pic.lines.empty()) pngs.push_back(dir / lines_name);
    pngs.push_back(dir / gp_name);
    return pngs;
}

} // namespace snap
