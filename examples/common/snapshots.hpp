// SPDX-License-Identifier: MIT
// Pictures of a specimen test without a visualisation program: the crack pattern as PNG
// snapshots coloured like the ice-beam paper's Figs. 3 and 4 (x-velocity, sigma_xx, sigma_yy),
// and the load curve with the snapshot moments on it, drawn by gnuplot.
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
// example's sheet with its structure and water line); `write_snapshot` fills one from a specimen.
//
// The gnuplot program is $FLOE_GNUPLOT if set, else `gnuplot` from PATH; pngcairo is used where
// gnuplot has it, else the libgd png terminal.
#pragma once

#include <floe/measure/load_curve.hpp>
#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#ifndef _WIN32
#include <sys/wait.h>
#endif

namespace snap {

/// Per-particle stress, Pa, row-major 3x3 (xx, xy, xz, yx, yy, yz, zx, zy, zz), indexed like the store.
using stress_tensor = std::array<double, 9>;

namespace detail {

/// `s` as a double-quoted gnuplot string.
inline std::string gp_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

/// `s` as one word for the shell std::system runs.
inline std::string shell_quote(const std::string& s) {
#ifdef _WIN32
    return "\"" + s + "\"";
#else
    std::string out = "'";
    for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
#endif
}

/// Tags become file names and are written into the gnuplot script unquoted.
inline void check_tag(const std::string& tag) {
    const bool plain = !tag.empty() && tag.front() != '.' && tag.front() != '-' &&
                       std::all_of(tag.begin(), tag.end(), [](char c) {
                           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                                  c == '_' || c == '-' || c == '.';
                       });
    if (!plain) throw std::invalid_argument("snapshot tag '" + tag + "' must be letters, digits, '_', '-' or '.'");
}

inline void prepare_dir(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir, ec))
        throw std::runtime_error("cannot create the directory " + dir.string() +
                                 (ec ? ": " + ec.message() : std::string(": not a directory")));
}

/// Writes `text` to `file`; a file that cannot be written throws with its path.
inline void write_file(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// The gnuplot program: $FLOE_GNUPLOT, else `gnuplot` from PATH.
inline std::string gnuplot_program() {
    const char* env = std::getenv("FLOE_GNUPLOT");
    return env != nullptr && *env != '\0' ? std::string(env) : std::string("gnuplot");
}

/// Runs `command` in the shell; returns its exit status (128 + the signal that ended it). Throws
/// std::runtime_error naming `shown` when there is no shell, and for the shell's "not found" and
/// "not executable" (127, 126), which here mean that gnuplot is missing.
inline int run_shell(const std::string& command, const std::string& shown) {
    if (std::system(nullptr) == 0) throw std::runtime_error("no shell to run `" + shown + "`");
    const int status = std::system(command.c_str());
    int code = status;
#ifndef _WIN32
    if (status == -1) throw std::runtime_error("cannot start `" + shown + "`");
    code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
#endif
    if (code == 127 || code == 126)
        throw std::runtime_error("gnuplot not found: cannot run `" + shown + "` (set FLOE_GNUPLOT or PATH)");
    return code;
}

/// Runs gnuplot on DIR/SCRIPT from inside DIR, its output to DIR/SCRIPT.log (kept only when it
/// fails), and checks that it wrote `expected`.
inline void run_gnuplot(const std::filesystem::path& dir, const std::string& script,
                        const std::vector<std::filesystem::path>& expected) {
    const std::string program = gnuplot_program();
    const std::filesystem::path file = dir / script, log = dir / (script + ".log");
    const std::string shown = program + " " + file.string();
    for (const auto& png : expected) std::filesystem::remove(png); // a stale picture must not pass for a new one
    const std::string command = "cd " + shell_quote(dir.string()) + " && " + shell_quote(program) + " " +
                                shell_quote(script) + " >" + shell_quote(script + ".log") + " 2>&1";
    const int code = run_shell(command, shown);
    if (code != 0) {
        std::string last, line;
        std::ifstream in(log);
        while (std::getline(in, line))
            if (line.find_first_not_of(" \t\r^") != std::string::npos) last = line;
        throw std::runtime_error("`" + shown + "` failed (exit status " + std::to_string(code) + ")" +
                                 (last.empty() ? std::string() : ": " + last) + " (log: " + log.string() + ")");
    }
    std::error_code ec;
    std::filesystem::remove(log, ec);
    for (const auto& png : expected)
        if (!std::filesystem::exists(png) || std::filesystem::file_size(png, ec) == 0)
            throw std::runtime_error("`" + shown + "` ran but did not write " + png.string());
}

/// Chooses pngcairo where this gnuplot has it, else the libgd png terminal.
inline std::string terminal(int width, int height, int font_size) {
    return fmt::format("set encoding utf8\n"
                       "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {{\n"
                       "  set terminal pngcairo size {0},{1} enhanced font \"Sans,{2}\" background rgb \"white\"\n"
                       "}} else {{\n"
                       "  set terminal png size {0},{1} enhanced font \"Sans,{2}\" background rgb \"white\"\n"
                       "}}\n",
                       width, height, font_size);
}

/// Half-width of a colour scale symmetric about zero: the 99th percentile of |v|, 1 if that is 0.
inline double symmetric_range(std::vector<double> v) {
    for (double& x : v) x = std::isfinite(x) ? std::abs(x) : 0.0;
    if (v.empty()) return 1.0;
    const auto k = static_cast<std::ptrdiff_t>(std::floor(0.99 * double(v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    double m = v[std::size_t(k)];
    if (!(m > 0.0)) m = *std::max_element(v.begin(), v.end());
    return m > 0.0 ? m : 1.0;
}

/// A plot panel: the data window (mm) and where it lies on the canvas (px from the bottom left).
struct panel {
    double x0, x1, y0, y1;
    double left, bottom, width, height;
};

inline std::string place(const panel& p, double canvas_w, double canvas_h) {
    return fmt::format("set lmargin at screen {:.6f}\nset rmargin at screen {:.6f}\n"
                       "set bmargin at screen {:.6f}\nset tmargin at screen {:.6f}\n"
                       "set xrange [{:.6g}:{:.6g}]\nset yrange [{:.6g}:{:.6g}]\n",
                       p.left / canvas_w, (p.left + p.width) / canvas_w, p.bottom / canvas_h,
                       (p.bottom + p.height) / canvas_h, p.x0, p.x1, p.y0, p.y1);
}

} // namespace detail

/// Throws std::runtime_error, as `run_gnuplot` does, unless the gnuplot program runs
/// (`gnuplot --version`): a program can check before a long run that its pictures can be drawn.
inline void require_gnuplot() {
    const std::string program = detail::gnuplot_program();
    const int code = detail::run_shell(detail::shell_quote(program) + " --version >/dev/null 2>&1", program + " --version");
    if (code != 0)
        throw std::runtime_error("`" + program + " --version` failed (exit status " + std::to_string(code) + ")");
}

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
