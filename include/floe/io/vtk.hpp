// SPDX-License-Identifier: MIT
/// @file
/// VTK XML PolyData (.vtp) of the particles and of the bonds, and a ParaView collection (.pvd)
/// of the frames of a run, written without the VTK library.
///
/// Encoding: every DataArray is `format="binary"`, inline, uncompressed: the base64 (RFC 4648)
/// of one block holding a UInt64 header (the byte count of the data, `header_type="UInt64"`)
/// followed by the values, in the byte order of the machine (`byte_order` says which). Real
/// fields are Float64 whatever the simulation's scalar. VTK 9 (vtkXMLPolyDataReader) and
/// ParaView read these files; file format version 1.0.
///
///   particles  points: the centres (z = 0 in 2D); one vertex (Verts) per particle;
///              point data: id (UInt64, stable id), radius (m), velocity (m/s, 3),
///              angular_velocity (rad/s, 3; 2D (0, 0, w)), force (N, 3, the total of the last
///              force evaluation), stress (Pa, 9, measure::particle_stress, row-major),
///              motion (UInt8: 0 free, 1 fixed, 2 driven, as floe::motion)
///   bonds      points: the centres again; one line (Lines) per bond, broken ones included;
///              cell data: intact (UInt8 0/1), normal_force (N, tension positive),
///              shear_force (N, |F_t|), moment (N m, bending |M_b|), utilisation
///              (sigma_max / sigma_b, the bond law's tensile stress over its strength);
///              a broken bond has intact = 0 and zeros
///
/// `vtk_series` writes one pair of files per frame and keeps the .pvd listing them all up to
/// date (rewritten through a temporary file and a rename, so a reader never sees half of it).
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/motion.hpp>
#include <floe/measure/particle_stress.hpp>

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace floe::io {

/// Base64 of n bytes (RFC 4648 section 4: the standard alphabet, '=' padding, no line breaks).
[[nodiscard]] inline std::string base64_encode(const void* data, std::size_t n) {
    static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* in = static_cast<const unsigned char*>(data);
    std::string out;
    out.reserve((n + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= n; i += 3) {
        const std::uint32_t v = std::uint32_t(in[i]) << 16 | std::uint32_t(in[i + 1]) << 8 | in[i + 2];
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += alphabet[v >> 6 & 63];
        out += alphabet[v & 63];
    }
    if (const std::size_t rest = n - i; rest > 0) {
        const std::uint32_t v = std::uint32_t(in[i]) << 16 | (rest == 2 ? std::uint32_t(in[i + 1]) << 8 : 0u);
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += rest == 2 ? alphabet[v >> 6 & 63] : '=';
        out += '=';
    }
    return out;
}
[[nodiscard]] inline std::string base64_encode(std::string_view bytes) {
    return base64_encode(bytes.data(), bytes.size());
}

namespace vtk_detail {

template <class T>
inline constexpr const char* type_name = nullptr;
template <>
inline constexpr const char* type_name<double> = "Float64";
template <>
inline constexpr const char* type_name<std::int64_t> = "Int64";
template <>
inline constexpr const char* type_name<std::uint64_t> = "UInt64";
template <>
inline constexpr const char* type_name<std::uint8_t> = "UInt8";

[[nodiscard]] constexpr const char* byte_order() noexcept {
    return std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
}

/// `s` with the five XML special characters escaped, for an attribute value.
[[nodiscard]] inline std::string escape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

/// Appends a DataArray of `values` (components interleaved) in the encoding of the file comment.
template <class T>
void data_array(std::string& out, std::string_view name, int components, std::span<const T> values,
                std::string_view indent) {
    static_assert(type_name<T> != nullptr, "no VTK type for this element type");
    const std::uint64_t bytes = values.size() * sizeof(T);
    std::vector<unsigned char> block(sizeof(bytes) + bytes);
    std::memcpy(block.data(), &bytes, sizeof(bytes));
    if (bytes > 0) std::memcpy(block.data() + sizeof(bytes), values.data(), bytes);
    out += fmt::format("{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">\n", indent,
                       type_name<T>, name, components);
    out += indent;
    out += "  ";
    out += base64_encode(block.data(), block.size());
    out += '\n';
    out += indent;
    out += "</DataArray>\n";
}
template <class T>
void data_array(std::string& out, std::string_view name, int components, const std::vector<T>& values,
                std::string_view indent) {
    data_array(out, name, components, std::span<const T>(values), indent);
}

inline void open_document(std::string& out) {
    out += fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" "
                       "header_type=\"UInt64\">\n  <PolyData>\n",
                       byte_order());
}
inline void close_document(std::string& out) { out += "  </PolyData>\n</VTKFile>\n"; }

/// The centres as 3-component points (z = 0 in 2D).
template <class Sim>
void points(std::string& out, const Sim& sim) {
    const auto& p = sim.particles();
    std::vector<double> x(3 * p.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < Sim::dim; ++c) x[3 * i + std::size_t(c)] = double(p.x(c)[i]);
    out += "      <Points>\n";
    data_array(out, "Points", 3, x, "        ");
    out += "      </Points>\n";
}

/// A cell block (Verts, Lines) of cells with `per_cell` points each.
inline void cells(std::string& out, std::string_view kind, const std::vector<std::int64_t>& connectivity,
                  std::size_t per_cell) {
    std::vector<std::int64_t> offsets(per_cell > 0 ? connectivity.size() / per_cell : 0);
    for (std::size_t c = 0; c < offsets.size(); ++c) offsets[c] = std::int64_t((c + 1) * per_cell);
    out += fmt::format("      <{}>\n", kind);
    data_array(out, "connectivity", 1, connectivity, "        ");
    data_array(out, "offsets", 1, offsets, "        ");
    out += fmt::format("      </{}>\n", kind);
}

/// Writes `text` to `path`; throws `std::runtime_error` naming the path when it cannot.
inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.string().c_str(), "wb"), &std::fclose);
    if (!f) throw std::runtime_error("cannot write " + path.string());
    const bool written = std::fwrite(text.data(), 1, text.size(), f.get()) == text.size();
    // fclose flushes: a full disk shows up here
    if (std::fclose(f.release()) != 0 || !written) throw std::runtime_error("error writing " + path.string());
}

} // namespace vtk_detail

/// The particles' .vtp document (see the file comment).
template <class Sim>
[[nodiscard]] std::string particles_vtp(const Sim& sim) {
    using namespace vtk_detail;
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    std::vector<std::uint64_t> id(n);
    std::vector<double> radius(n), velocity(3 * n, 0.0), spin(3 * n, 0.0), force(3 * n, 0.0), stress(9 * n);
    std::vector<std::uint8_t> motion(n);
    std::vector<std::int64_t> verts(n);
    const auto sigma = measure::particle_stress(sim);
    for (std::size_t i = 0; i < n; ++i) {
        id[i] = p.ids()[i];
        radius[i] = double(p.radius()[i]);
        for (int c = 0; c < Sim::dim; ++c) {
            velocity[3 * i + std::size_t(c)] = double(p.v(c)[i]);
            force[3 * i + std::size_t(c)] = double(p.f(c)[i]);
        }
        if constexpr (Sim::dim == 2) {
            spin[3 * i + 2] = double(p.omega(0)[i]);
        } else {
            for (int c = 0; c < 3; ++c) spin[3 * i + std::size_t(c)] = double(p.omega(c)[i]);
        }
        for (std::size_t c = 0; c < 9; ++c) stress[9 * i + c] = sigma[i][c];
        motion[i] = static_cast<std::uint8_t>(p.motions()[i]);
        verts[i] = std::int64_t(i);
    }
    std::string out;
    open_document(out);
    out += fmt::format("    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       n);
    out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\" Tensors=\"stress\">\n";
    const std::string_view in = "        ";
    data_array(out, "id", 1, id, in);
    data_array(out, "radius", 1, radius, in);
    data_array(out, "velocity", 3, velocity, in);
    data_array(out, "angular_velocity", 3, spin, in);
    data_array(out, "force", 3, force, in);
    data_array(out, "stress", 9, stress, in);
    data_array(out, "motion", 1, motion, in);
    out += "      </PointData>\n";
    points(out, sim);
    cells(out, "Verts", verts, 1);
    out += "    </Piece>\n";
    close_document(out);
    return out;
}

/// The bonds' .vtp document (see the file comment).
template <class Sim>
    requires(Sim::has_bonds)
[[nodiscard]] std::string bonds_vtp(const Sim& sim) {
    using namespace vtk_detail;
    using S = typename Sim::scalar;
    const auto& p = sim.particles();
    const auto& bs = sim.bonds();
    const std::size_t nb = bs.size();
    std::vector<std::uint8_t> intact(nb);
    std::vector<double> normal(nb, 0.0), shear(nb, 0.0), moment(nb, 0.0), utilisation(nb, 0.0);
    std::vector<std::int64_t> lines(2 * nb);
    for (std::size_t b = 0; b < nb; ++b) {
        const std::size_t i = bs.first()[b], j = bs.second()[b];
        lines[2 * b] = std::int64_t(i);
        lines[2 * b + 1] = std::int64_t(j);
        intact[b] = bs.alive()[b] ? 1 : 0;
        if (!bs.alive()[b]) continue;
        // the law's loads and break test along the current axis
        const typename Sim::vector d = p.position(j) - p.position(i);
        S n[Sim::dim];
        for (int c = 0; c < Sim::dim; ++c) n[c] = d[c] / d.norm();
        const auto c = bs.constants_of(b);
        const auto h = bs.history_of(b);
        const bond::kinematics<S, Sim::dim, Sim::rot_dim> k{};
        const auto f = sim.bond().force(k, c.data(), h.data());
        double shear2 = 0.0;
        for (int q = 0; q < bond::shear_dim<Sim::dim>; ++q) shear2 += double(f.shear[q]) * double(f.shear[q]);
        double along = 0.0, all2 = 0.0; // the bending part of the moment: across the current axis
        for (int q = 0; q < Sim::rot_dim; ++q) all2 += double(f.moment[q]) * double(f.moment[q]);
        if constexpr (Sim::dim == 3)
            for (int q = 0; q < 3; ++q) along += double(f.moment[q]) * double(n[q]);
        normal[b] = double(f.normal);
        shear[b] = std::sqrt(shear2);
        moment[b] = std::sqrt(std::max(0.0, all2 - along * along));
        utilisation[b] = double(sim.bond().check(n, c.data(), h.data()).utilisation);
    }
    std::string out;
    open_document(out);
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       p.size(), nb);
    out += "      <CellData Scalars=\"utilisation\">\n";
    const std::string_view in = "        ";
    data_array(out, "intact", 1, intact, in);
    data_array(out, "normal_force", 1, normal, in);
    data_array(out, "shear_force", 1, shear, in);
    data_array(out, "moment", 1, moment, in);
    data_array(out, "utilisation", 1, utilisation, in);
    out += "      </CellData>\n";
    points(out, sim);
    cells(out, "Lines", lines, 2);
    out += "    </Piece>\n";
    close_document(out);
    return out;
}

/// Writes the particles of `sim` to `path` (.vtp); throws `std::runtime_error` naming the path
/// when it cannot.
template <class Sim>
void write_particles_vtp(const Sim& sim, const std::string& path) {
    vtk_detail::write_text(path, particles_vtp(sim));
}

/// Writes the bonds of `sim` to `path` (.vtp); throws `std::runtime_error` naming the path when
/// it cannot.
template <class Sim>
    requires(Sim::has_bonds)
void write_bonds_vtp(const Sim& sim, const std::string& path) {
    vtk_detail::write_text(path, bonds_vtp(sim));
}

/// A run as a ParaView collection: `write(sim)` adds a frame, `<base>_particles_<NNNNNN>.vtp`
/// and (models with bonds) `<base>_bonds_<NNNNNN>.vtp` in the directory, NNNNNN the frame
/// number from 0, and rewrites `<base>.pvd` listing every frame so far at timestep sim.time(),
/// the particles as part 0 and the bonds as part 1. A series starts afresh (files of an earlier
/// run of the same name are overwritten as the frames come) unless `resume` continues it.
class vtk_series {
public:
    /// Creates `directory` when missing. Throws `std::runtime_error` naming it when it cannot
    /// be created or is not a directory, `floe::invalid_argument` for an empty base name or one
    /// with a path separator.
    vtk_series(std::filesystem::path directory, std::string base) : dir_(std::move(directory)), base_(std::move(base)) {
        if (base_.empty() || base_.find_first_of("/\\") != std::string::npos)
            throw invalid_argument("vtk_series: the base name must be a plain file name, not \"" + base_ + "\"");
        std::error_code ec;
        std::filesystem::create_directories(dir_, ec);
        if (ec || !std::filesystem::is_directory(dir_))
            throw std::runtime_error("vtk_series: cannot create the directory " + dir_.string() +
                                     (ec ? ": " + ec.message() : std::string()));
    }

    /// Writes the next frame and the updated collection; throws `std::runtime_error` naming the
    /// file that could not be written.
    template <class Sim>
    void write(const Sim& sim) {
        frame f{sim.time(), fmt::format("{}_particles_{:06d}.vtp", base_, frames_.size()), {}};
        write_particles_vtp(sim, (dir_ / f.particles).string());
        if constexpr (Sim::has_bonds) {
            f.bonds = fmt::format("{}_bonds_{:06d}.vtp", base_, frames_.size());
            write_bonds_vtp(sim, (dir_ / f.bonds).string());
        }
        frames_.push_back(std::move(f));
        write_collection();
    }

    /// Continues the series an earlier part of a run wrote into the directory (a run resumed
    /// from a checkpoint taken at `time`, s): keeps the frames of the existing `<base>.pvd`
    /// up to that time, drops later ones (written after the checkpoint by the part that
    /// stopped), numbers the next frame after the kept ones and rewrites the collection. Without
    /// a .pvd the series starts empty. Throws `std::runtime_error` naming the file when it
    /// cannot be read or is not a collection this class wrote.
    void resume(double time) {
        const std::filesystem::path pvd = collection_path();
        frames_.clear();
        if (!std::filesystem::exists(pvd)) return;
        const std::string text = read_text(pvd);
        if (text.find("type=\"Collection\"") == std::string::npos)
            throw std::runtime_error(pvd.string() + " is not a VTK collection");
        for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
            const std::size_t end = text.find("/>", at);
            if (end == std::string::npos) throw std::runtime_error(pvd.string() + ": unterminated DataSet");
            const std::string_view element(text.data() + at, end - at);
            const std::string t = attribute(element, "timestep"), part = attribute(element, "part");
            const std::string file = attribute(element, "file");
            char* stop = nullptr;
            const double when = std::strtod(t.c_str(), &stop);
            if (t.empty() || *stop != '\0' || file.empty() || (part != "0" && part != "1"))
                throw std::runtime_error(pvd.string() + ": a DataSet this writer did not write");
            if (!(when <= time)) continue;
            if (part == "0") frames_.push_back({when, file, {}});
            else if (!frames_.empty() && frames_.back().time == when) frames_.back().bonds = file;
        }
        write_collection();
    }

    /// Frames written so far.
    [[nodiscard]] std::size_t frames() const noexcept { return frames_.size(); }
    [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }
    /// `<directory>/<base>.pvd`.
    [[nodiscard]] std::filesystem::path collection_path() const { return dir_ / (base_ + ".pvd"); }

private:
    struct frame {
        double time;
        std::string particles, bonds; ///< file names in the directory; bonds empty without bonds
    };

    [[nodiscard]] static std::string read_text(const std::filesystem::path& path) {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.string().c_str(), "rb"), &std::fclose);
        if (!f) throw std::runtime_error("cannot read " + path.string());
        std::string text;
        char buf[4096];
        for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, f.get())) > 0;) text.append(buf, got);
        if (std::ferror(f.get())) throw std::runtime_error("error reading " + path.string());
        return text;
    }

    /// The value of attribute `name` of an XML element, entities of `escape` undone ("" when absent).
    [[nodiscard]] static std::string attribute(std::string_view element, std::string_view name) {
        const std::string key = " " + std::string(name) + "=\"";
        const std::size_t at = element.find(key);
        if (at == std::string_view::npos) return {};
        const std::size_t from = at + key.size(), to = element.find('"', from);
        if (to == std::string_view::npos) return {};
        std::string out;
        for (std::size_t k = from; k < to; ++k) {
            if (element[k] != '&') {
                out += element[k];
                continue;
            }
            const std::size_t semi = element.find(';', k);
            const std::string_view entity = element.substr(k, semi == std::string_view::npos ? 1 : semi - k + 1);
            static constexpr std::pair<std::string_view, char> entities[] = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            char c = '&';
            for (const auto& [e, ch] : entities)
                if (entity == e) c = ch;
            out += c;
            if (c != '&' || entity == "&amp;") k += entity.size() - 1;
        }
        return out;
    }

    void write_collection() const {
        std::string out = fmt::format("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
                                      "byte_order=\"{}\">\n  <Collection>\n",
                                      vtk_detail::byte_order());
        for (const auto& f : frames_) {
            // 17 digits: the time reads back to the same double
            const std::string t = fmt::format("{:.17g}", f.time);
            out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t,
                               vtk_detail::escape(f.particles));
            if (!f.bonds.empty())
                out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"1\" file=\"{}\"/>\n", t,
                                   vtk_detail::escape(f.bonds));
        }
        out += "  </Collection>\n</VTKFile>\n";
        const std::filesystem::path target = collection_path();
        std::filesystem::path tmp = target;
        tmp += ".tmp";
        vtk_detail::write_text(tmp, out);
        std::error_code ec;
        std::filesystem::rename(tmp, target, ec);
        if (ec) throw std::runtime_error("cannot write " + target.string() + ": " + ec.message());
    }

    std::filesystem::path dir_;
    std::string base_;
    std::vector<frame> frames_;
};

} // namespace floe::io
