// SPDX-License-Identifier: MIT
// Running gnuplot from the examples: quoting, the files a picture writes, the terminal, the
// program ($FLOE_GNUPLOT if set, else `gnuplot` from PATH; pngcairo where it has it, else the
// libgd png terminal) and the checks that it runs. Used by snapshots.hpp and the ice example's
// load plot.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#ifndef _WIN32
#include <sys/wait.h>
#endif

namespace snap {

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

} // namespace snap
