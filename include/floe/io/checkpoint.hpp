// SPDX-License-Identifier: MIT
/// @file
/// Checkpoints: the complete state of a `floe::simulation` (particles, bonds with their stored
/// forces and moments, break records, the neighbour list with the contacts' tangential springs,
/// the energy ledger, time and step) and any extra state of the caller (a test's load curve),
/// in one versioned binary file. A run resumed from a checkpoint continues with the same bits
/// as the run that wrote it would have (tests/io/checkpoint.test.cpp).
///
/// File layout (byte order of the writing machine):
///
///   offset  size  field
///        0     8  magic "FLOECKPT"
///        8     4  format version (`checkpoint_format_version`)
///       12     4  byte-order mark 0x01020304
///       16     8  payload size, bytes
///       24     8  FNV-1a 64-bit hash of the payload
///       32     -  payload: the model signature (string), the note (string), the
///                 simulation, then each extra
///
/// The note is the caller's free text (the examples keep their options there), readable with
/// `read_checkpoint_note` before a simulation of the right model exists.
///
/// Writing is atomic: the file is written under a temporary name beside the target, flushed
/// and renamed over it, so an interrupted write leaves the previous checkpoint intact.
/// Reading checks, in order, the magic, the version, the byte order, the size (a truncated
/// file), the hash (flipped bytes) and the model signature (a checkpoint of another model:
/// dimension, scalar, contact law, bond law, integrator or energy tracking), and throws
/// `floe::io::checkpoint_error` with the reason; the simulation is left untouched then.
#pragma once

#include <floe/io/archive.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <typeinfo>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

namespace floe::io {

/// Version of the checkpoint layout this build writes and reads. Raised whenever a field of
/// any serialized class is added, removed or reordered.
inline constexpr std::uint32_t checkpoint_format_version = 3;

namespace checkpoint_detail {

inline constexpr char magic[8] = {'F', 'L', 'O', 'E', 'C', 'K', 'P', 'T'};
inline constexpr std::uint32_t byte_order_mark = 0x01020304u;
inline constexpr std::size_t header_bytes = 32;

/// FNV-1a, 64 bit (Fowler, Noll, Vo): every flipped bit changes the hash.
[[nodiscard]] inline std::uint64_t fnv1a(const unsigned char* p, std::size_t n) noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t k = 0; k < n; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
    return h;
}

/// The compiler's spelling of T (GCC and Clang: from __PRETTY_FUNCTION__).
template <class T>
[[nodiscard]] std::string type_name() {
#if defined(__GNUC__) || defined(__clang__)
    const std::string_view f = __PRETTY_FUNCTION__;
    const auto at = f.find("T = ");
    if (at != std::string_view::npos) {
        const auto from = at + 4;
        const auto to = f.find_first_of(";]", from);
        return std::string(f.substr(from, to - from));
    }
#endif
    return typeid(T).name();
}

} // namespace checkpoint_detail

/// What a checkpoint records of the model, so that another one refuses it: the model type
/// (dimension and scalar, contact law, bond law, integrator, energy tracking) and the size of
/// its scalar.
template <class Sim>
[[nodiscard]] std::string model_signature() {
    return checkpoint_detail::type_name<typename Sim::model_type>() + ", scalar of " +
           std::to_string(sizeof(typename Sim::scalar)) + " bytes";
}

/// Free text kept in a checkpoint beside the state (`read_checkpoint_note`).
struct checkpoint_note {
    std::string text;
};

/// Writes `sim` and then each of `extra` (anything `byte_writer` takes) to `path`, atomically,
/// with `note`. Throws `checkpoint_error` when the file cannot be written.
template <class Sim, class... Extra>
void save_checkpoint(const std::filesystem::path& path, const checkpoint_note& note, const Sim& sim,
                     const Extra&... extra) {
    byte_writer w;
    w(model_signature<Sim>());
    w(note.text);
    w(sim);
    (w(extra), ...);
    const auto& payload = w.bytes();

    unsigned char header[checkpoint_detail::header_bytes];
    const std::uint32_t version = checkpoint_format_version, mark = checkpoint_detail::byte_order_mark;
    const std::uint64_t size = payload.size(), hash = checkpoint_detail::fnv1a(payload.data(), payload.size());
    std::memcpy(header, checkpoint_detail::magic, 8);
    std::memcpy(header + 8, &version, 4);
    std::memcpy(header + 12, &mark, 4);
    std::memcpy(header + 16, &size, 8);
    std::memcpy(header + 24, &hash, 8);

    std::filesystem::path tmp = path;
    tmp += ".tmp";
    {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(tmp.c_str(), "wb"), &std::fclose);
        if (!f) throw checkpoint_error("cannot write checkpoint " + tmp.string() + ": " + std::strerror(errno));
        bool ok = std::fwrite(header, 1, sizeof header, f.get()) == sizeof header &&
                  std::fwrite(payload.data(), 1, payload.size(), f.get()) == payload.size() &&
                  std::fflush(f.get()) == 0;
#if defined(__unix__) || defined(__APPLE__)
        ok = ok && ::fsync(fileno(f.get())) == 0; // on disk before the rename makes it the checkpoint
#endif
        if (!ok) {
            f.reset();
            std::error_code ignored;
            std::filesystem::remove(tmp, ignored);
            throw checkpoint_error("error writing checkpoint " + tmp.string());
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw checkpoint_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

/// `save_checkpoint` with an empty note.
template <class Sim, class... Extra>
void save_checkpoint(const std::filesystem::path& path, const Sim& sim, const Extra&... extra) {
    save_checkpoint(path, checkpoint_note{}, sim, extra...);
}

namespace checkpoint_detail {

/// The checked payload of the checkpoint at `path` (see the file layout above).
inline std::vector<unsigned char> read_payload(const std::filesystem::path& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw checkpoint_error("cannot read " + what + ": " + std::strerror(errno));
    std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (file.size() < header_bytes || std::memcmp(file.data(), magic, 8) != 0)
        throw checkpoint_error(what + " is not a floe checkpoint (no FLOECKPT header)");
    std::uint32_t version = 0, mark = 0;
    std::uint64_t size = 0, hash = 0;
    std::memcpy(&version, file.data() + 8, 4);
    std::memcpy(&mark, file.data() + 12, 4);
    std::memcpy(&size, file.data() + 16, 8);
    std::memcpy(&hash, file.data() + 24, 8);
    if (mark != byte_order_mark) throw checkpoint_error(what + " was written on a machine of another byte order");
    if (version != checkpoint_format_version)
        throw checkpoint_error(what + " has format version " + std::to_string(version) + "; this build reads version " +
                               std::to_string(checkpoint_format_version));
    const std::uint64_t have = file.size() - header_bytes;
    if (have != size)
        throw checkpoint_error(what + (have < size ? " is truncated: " : " is corrupt: ") + std::to_string(have) +
                               " bytes of data where the header says " + std::to_string(size));
    file.erase(file.begin(), file.begin() + header_bytes);
    if (fnv1a(file.data(), file.size()) != hash)
        throw checkpoint_error(what + " is corrupt: its data do not match the hash in its header");
    return file;
}

} // namespace checkpoint_detail

/// The model signature and the note of the checkpoint at `path`, after the checks of
/// `load_checkpoint` on the file (not on the model). Throws `checkpoint_error`.
inline std::pair<std::string, checkpoint_note> read_checkpoint_note(const std::filesystem::path& path) {
    const std::string what = "checkpoint " + path.string();
    const auto payload = checkpoint_detail::read_payload(path, what);
    byte_reader r(payload, what);
    std::pair<std::string, checkpoint_note> out;
    r(out.first)(out.second.text);
    return out;
}

/// Reads a checkpoint written by `save_checkpoint` with the same model and the same extras
/// into `sim` and `extra`. Throws `checkpoint_error` for a missing, truncated or corrupt file,
/// another format version or another model; `sim` and `extra` are unchanged then.
template <class Sim, class... Extra>
void load_checkpoint(const std::filesystem::path& path, Sim& sim, Extra&... extra) {
    const std::string what = "checkpoint " + path.string();
    const auto payload = checkpoint_detail::read_payload(path, what);
    byte_reader r(payload, what);
    std::string signature, note;
    r(signature);
    if (signature != model_signature<Sim>())
        throw checkpoint_error(what + " was written by another model configuration (" + signature +
                               "); this simulation is " + model_signature<Sim>());
    r(note);
    // into copies, so that a failure halfway leaves the caller's state as it was
    Sim s = sim;
    std::tuple<Extra...> e{extra...};
    r(s);
    std::apply([&](auto&... x) { (r(x), ...); }, e);
    if (r.left() != 0) r.fail("corrupt: " + std::to_string(r.left()) + " bytes left over after the last field");
    sim = std::move(s);
    std::apply([&](auto&... x) { ((extra = std::move(x)), ...); }, e);
}

} // namespace floe::io
