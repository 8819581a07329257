// SPDX-License-Identifier: MIT
// A floe::io consumer: a bonded beam loaded fast until bonds break, the break log written with
// io::write_break_log_csv and read back (the header, one row per broken bond), and a summary
// through io::json_object.
#include <floe/floe.hpp>
#include <floe/io/break_log.hpp>
#include <floe/io/json.hpp>

#include <cstddef>
#include <cstdio>
#include <fstream>
#include <string>

int main() {
    using dim = floe::disk2d<double>;
    using model = floe::model<dim, floe::contact::hertz, floe::bond::parallel_bond>;
    floe::simulation<model> sim{dim{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen_spec spec;
    spec.d = 0.02;
    spec.speed = 2.0; // fast, so bonds break within a short run
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    for (int i = 0; i < 60 && sim.breaks().empty(); ++i) sim.step(500);
    if (sim.breaks().empty()) {
        std::fprintf(stderr, "no bond broke in %zu steps\n", std::size_t(sim.step_count()));
        return 1;
    }

    const std::string path = std::string(FLOE_CONSUMER_OUT) + "/breaks.csv";
    floe::io::write_break_log_csv(path, sim.breaks());
    std::ifstream in(path);
    std::string line;
    std::size_t rows = 0;
    const bool header = std::getline(in, line) && line == floe::io::break_log_header;
    while (std::getline(in, line)) rows += !line.empty();
    if (!header || rows != sim.breaks().size()) {
        std::fprintf(stderr, "%s: header %s, %zu rows for %zu broken bonds\n", path.c_str(), header ? "ok" : "wrong",
                     rows, sim.breaks().size());
        return 1;
    }

    floe::io::json_object summary;
    summary.add("version", floe::version()).add("steps", sim.step_count()).add("broken_bonds", rows);
    const std::string json = summary.str();
    std::printf("%s\n", json.c_str());
    if (json.find("\"broken_bonds\": " + std::to_string(rows)) == std::string::npos) {
        std::fprintf(stderr, "unexpected JSON summary\n");
        return 1;
    }
    return 0;
}
