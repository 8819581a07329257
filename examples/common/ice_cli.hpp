// SPDX-License-Identifier: MIT
// The command line of the ice_structure example: its options with their defaults (the 2D
// validation case of docs/ice-structure.md), the checked parameters, and the outputs a run is
// asked to write besides its report. The record and the report are in ice_report.hpp, the
// outputs themselves (checkpoints with the record, ParaView frames, pictures) in
// ice_outputs.hpp. Exit codes as the other examples (guarded_main.hpp): 0 a result, 2 bad
// input, 3 the run failed, 4 the ice never reached the structure within --max-time (no load to
// report), 130 stopped by SIGINT or SIGTERM (the checkpoint written).
#pragma once

#include "guarded_main.hpp"
#include "scene_size.hpp"
#include "gnuplot.hpp"
#include "specimen_cli.hpp"

#include <floe/scene/lattice.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <filesystem>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>

namespace ice {

/// The options of ice_structure with their defaults.
inline std::map<std::string, cli::option> option_table() {
    return {
        {"h-ice", {"0.5", "ice thickness h_i, m"}},
        {"length", {"30", "ice sheet length L, m"}},
        {"width", {"1", "3D: sheet width across the structure, m (2D: loads are per metre)"}},
        {"d", {"0.125", "particle diameter, m"}},
        {"angle", {"45", "structure slope alpha to the horizontal, degrees, in (0, 90)"}},
        {"structure", {"slope", "slope: a plane face at --angle across the sheet; cone (3D): an upward-breaking cone at "
                                "--angle, --cone-diameter at the water line, on the sheet's centre line"}},
        {"cone-diameter", {"2", "the cone's diameter at the water line, m (--structure cone)"}},
        {"precision", {"double", "the scalar of the particles and the force loops: double or float (refused where the "
                                 "structure's step is under 100 coordinate spacings of float)"}},
        {"mu-structure", {"0.1", "ice-structure friction mu_s"}},
        {"mu", {"0.1", "ice-ice friction"}},
        {"e", {"0.3", "coefficient of restitution (ice-ice and ice-structure)"}},
        {"speed", {"0.5", "structure speed towards the ice, m/s"}},
        {"gap", {"0.02", "gap between the ice's front and the structure at the start, m"}},
        {"E", {"2e9", "ice Young's modulus E (the lattice's, through floe's bending ratios), Pa"}},
        {"sigma-f", {"0.6e6", "ice flexural strength sigma_f, Pa"}},
        {"nu", {"0.3", "Poisson ratio of ice"}},
        {"rho-i", {"900", "ice density, kg/m^3"}},
        {"rho-w", {"1025", "water density, kg/m^3"}},
        {"drag-form", {"0.5", "water form drag C_f on the submerged frontal area"}},
        {"drag-skin", {"5.5e-3", "water skin drag C_w on the plan area"}},
        {"drag-heave", {"1", "water heave drag C_v on the plan area"}},
        {"dim", {"2", "2: a vertical section (disks 1 m thick); 3: spheres"}},
        {"dt-factor", {"0.4", "time step as a fraction of the stable one"}},
        {"sample", {"0.002", "load sample interval, s of simulated time"}},
        {"window", {"0.05", "the peak loads are of the load averaged over this window, s (the raw peaks too)"}},
        {"max-time", {"8", "simulated time, s"}},
        {"threads", {"0", "threads for the step (0: every core; results do not depend on it)"}},
        {"force-size", {"0", "build a sheet that looks too big for this machine's memory", true}},
        {"csv", {"", "write the load record (t, F_x, F_y per unit width, broken bonds, pieces) to this CSV file"}},
        {"break-log", {"", "write every broken bond to this CSV file"}},
        {"vtk", {"", "write ParaView files (particles and bonds as .vtp, a .pvd series) into this directory"}},
        {"png", {"", "draw the sheet at each crack and at the end (sigma_xx, broken bonds, structure, water line) and "
                     "the load against time as PNG into this directory (gnuplot)"}},
        {"checkpoint", {"", "write the complete state to this file every --checkpoint-every samples and at the end"}},
        {"restart", {"", "resume the run of this checkpoint (its options; outputs, --threads and --max-time may change)"}},
        {"every", {"100", "samples (--sample s each) between VTK frames and between checkpoints"}},
        {"vtk-every", {"0", "samples between VTK frames (0: --every)"}},
        {"checkpoint-every", {"0", "samples between checkpoints (0: --every)"}},
        {"config", {"", "read options from this JSON file (keys as the options); the command line overrides it"}},
        {"json", {"0", "print one JSON object with the results on stdout", true}},
        {"quiet", {"0", "no progress bar", true}},
        {"help", {"0", "this help", true}},
    };
}

/// The checked parameters of a run.
struct params {
    double h_ice, length, width, d, angle_deg, mu_structure, mu, e, speed, gap;
    double youngs, sigma_f, nu, rho_i, rho_w, drag_form, drag_skin, drag_heave;
    int dim;
    bool cone = false;          ///< --structure cone
    double cone_diameter = 0;   ///< m, at the water line
    bool single = false;        ///< --precision float
    double dt_factor, sample, window, max_time;
    unsigned threads;
    [[nodiscard]] double angle() const noexcept { return angle_deg * std::numbers::pi / 180.0; }
};

inline params to_params(const cli::options& o) {
    params p{};
    p.h_ice = o.num("h-ice");
    p.length = o.num("length");
    p.width = o.num("width");
    p.d = o.num("d");
    p.angle_deg = o.num("angle");
    if (!(p.angle_deg < 90.0)) throw cli::usage_error(fmt::format("--angle must be in (0, 90) degrees, got {}", o.str("angle")));
    p.mu_structure = o.num("mu-structure", false, true);
    // a face that locks: no horizontal push moves ice up it, and the sloping-structure theory
    // (measure/ice_load.hpp) has no load to compare with
    if (!(p.mu_structure * std::tan(p.angle()) < 1.0))
        throw cli::usage_error(fmt::format("--mu-structure {} at --angle {} locks the face (mu tan(alpha) = {:.3g} >= 1): "
                                           "the ice cannot ride up it",
                                           o.str("mu-structure"), o.str("angle"), p.mu_structure * std::tan(p.angle())));
    p.mu = o.num("mu", false, true);
    p.e = o.num("e");
    if (p.e > 1.0) throw cli::usage_error(fmt::format("--e must be in (0, 1], got {}", o.str("e")));
    p.speed = o.num("speed");
    p.gap = o.num("gap", false, true);
    p.youngs = o.num("E");
    p.sigma_f = o.num("sigma-f");
    p.nu = o.num("nu", false, true);
    p.rho_i = o.num("rho-i");
    p.rho_w = o.num("rho-w");
    if (!(p.rho_i < p.rho_w))
        throw cli::usage_error(fmt::format("--rho-i {} is not below --rho-w {}: the ice would not float", o.str("rho-i"),
                                           o.str("rho-w")));
    p.drag_form = o.num("drag-form", false, true);
    p.drag_skin = o.num("drag-skin", false, true);
    p.drag_heave = o.num("drag-heave", false, true);
    const double dim = o.num("dim");
    if (dim != 2.0 && dim != 3.0) throw cli::usage_error(fmt::format("--dim must be 2 or 3, got {}", o.str("dim")));
    p.dim = int(dim);
    const std::string structure = o.str("structure");
    if (structure != "slope" && structure != "cone")
        throw cli::usage_error(fmt::format("--structure must be slope or cone, got '{}'", structure));
    p.cone = structure == "cone";
    p.cone_diameter = o.num("cone-diameter");
    if (p.cone && p.dim != 3) throw cli::usage_error("--structure cone needs --dim 3 (a 2D section has no cone)");
    if (p.cone && !(p.width > p.cone_diameter))
        throw cli::usage_error(fmt::format("--width {} is not wider than --cone-diameter {}: the sheet must reach past the "
                                           "cone on both sides",
                                           o.str("width"), o.str("cone-diameter")));
    const std::string precision = o.str("precision");
    if (precision != "double" && precision != "float")
        throw cli::usage_error(fmt::format("--precision must be double or float, got '{}'", precision));
    p.single = precision == "float";
    p.dt_factor = o.num("dt-factor");
    if (p.dt_factor > 1.0) throw cli::usage_error(fmt::format("--dt-factor must be at most 1, got {}", o.str("dt-factor")));
    p.sample = o.num("sample");
    p.window = o.num("window", false, true);
    p.max_time = o.num("max-time");
    if (p.sample > p.max_time) throw cli::usage_error("--sample is longer than --max-time");
    const double threads = o.num("threads", false, true);
    if (threads != std::floor(threads) || threads > 4096) throw cli::usage_error("--threads must be a whole number");
    p.threads = unsigned(threads);
    // a mistyped size is refused with its numbers before anything is built
    if (!o.flag("force-size")) {
        const double per_row = std::max(2.0, std::round(p.length / p.d));
        const double through = double(p.dim == 2 ? floe::scene::rows_for_height(p.h_ice, p.d)
                                                 : floe::scene::layers_for_thickness(p.h_ice, p.d));
        const double across = p.dim == 2 ? 1.0 : double(floe::scene::rows_for_height(p.width, p.d));
        run::scene_size s;
        s.particles = per_row * through * across;
        s.bonds = s.particles * (p.dim == 2 ? 3.0 : 6.0);
        s.bytes = s.particles * (p.dim == 3 ? run::bytes_per_particle_3d : run::bytes_per_particle_2d);
        run::require_fits(s, run::machine_memory(),
                          fmt::format("--d {:g} with a {:g} m sheet {:g} m thick{}", p.d, p.length, p.h_ice,
                                      p.dim == 3 ? fmt::format(" and {:g} m wide in 3D", p.width) : ""));
    }
    return p;
}

// --- what a run writes besides its report --------------------------------------------------

/// The outputs of a run and where it starts from. Intervals count load samples (--sample s of
/// simulated time each), from the run's start: a resumed run writes at the same samples.
struct outputs {
    std::string checkpoint;  ///< written every `checkpoint_every` samples and at the end ("": only on a stop request)
    std::size_t checkpoint_every = 100;
    std::string interrupted_checkpoint = "interrupted.ckpt"; ///< where a stop request writes without `checkpoint`
    std::string restart;     ///< checkpoint to resume from ("": a new run)
    std::string note;        ///< kept in each checkpoint: the options of the run
    std::string vtk_dir;     ///< ParaView series (io/vtk.hpp) ("": none)
    std::size_t vtk_every = 100;
    std::string png_dir;     ///< pictures at each crack and at the end, the load against time ("": none)
    const volatile std::sig_atomic_t* stop = nullptr; ///< set by a signal: stop after this sample
    bool writes = true; ///< whether this process writes the files (over MPI ranks: rank 0 only)
};

/// A directory an output writes into, created now: one that cannot be is bad input, refused
/// before the run.
inline void require_directory(const std::string& option, const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir, ec))
        throw cli::usage_error(fmt::format("--{}: cannot create the directory {}{}", option, dir,
                                           ec ? ": " + ec.message() : std::string(": not a directory")));
}

inline outputs to_outputs(const cli::options& o) {
    outputs out;
    out.checkpoint = o.str("checkpoint");
    out.restart = o.str("restart");
    const std::size_t every = cli::samples_option(o, "every");
    if (every == 0) throw cli::usage_error("--every must be at least 1");
    const std::size_t ck = cli::samples_option(o, "checkpoint-every"), vtk = cli::samples_option(o, "vtk-every");
    out.checkpoint_every = ck > 0 ? ck : every;
    out.vtk_every = vtk > 0 ? vtk : every;
    out.note = o.run_note();
    out.vtk_dir = o.str("vtk");
    out.png_dir = o.str("png");
    if (!out.vtk_dir.empty()) require_directory("vtk", out.vtk_dir);
    if (!out.png_dir.empty()) {
        require_directory("png", out.png_dir);
        try {
            snap::require_gnuplot();
        } catch (const std::runtime_error& e) {
            throw cli::usage_error(fmt::format("--png: {}", e.what()));
        }
    }
    if (!out.checkpoint.empty()) {
        const auto parent = std::filesystem::absolute(out.checkpoint).parent_path();
        std::error_code ec;
        if (!std::filesystem::is_directory(parent, ec))
            throw cli::usage_error(fmt::format("--checkpoint: {} is not a directory", parent.string()));
    }
    out.stop = &cli::stop_requested;
    return out;
}

} // namespace ice
