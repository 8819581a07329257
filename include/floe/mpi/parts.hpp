// SPDX-License-Identifier: MIT
/// @file
/// What moves between ranks when the parts of a distributed simulation are cut again
/// (mpi/decomposition.hpp, `redistribute`), and how a rank puts its new part together: particle
/// rows with their new owners, bonds with their places in the whole scene's bond order, contact
/// springs keyed by stable ids, all in the fields of the stores (no per-particle objects), sent in
/// one all-to-all of checkpoint-archive bytes.
#pragma once

#include <floe/core/error.hpp>
#include <floe/io/archive.hpp>
#include <floe/mpi/communicator.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace floe::mpi::parts {

/// Bonds in the fields of a bond store, with their places in the whole scene's bond order and
/// their particles' stable ids: what moves between ranks, and the broken bonds a rank keeps
/// aside.
template <class Sim>
struct bond_records {
    using bond_store_type = typename Sim::bond_store_type;
    using scalar = typename Sim::scalar;
    static constexpr int C = bond_store_type::constant_count, H = bond_store_type::history_count;
    std::vector<std::uint64_t> key;
    std::vector<particle_id> a, b;
    std::vector<std::uint8_t> alive;
    std::vector<scalar> c, h; // C and H a bond
    [[nodiscard]] std::size_t size() const noexcept { return key.size(); }
    void push(const bond_store_type& s, std::size_t k, std::uint64_t place, particle_id first, particle_id second) {
        key.push_back(place);
        a.push_back(first);
        b.push_back(second);
        alive.push_back(s.alive()[k]);
        for (int q = 0; q < C; ++q) c.push_back(s.constant(q)[k]);
        for (int q = 0; q < H; ++q) h.push_back(s.history(q)[k]);
    }
    void push(const bond_records& r, std::size_t k) {
        key.push_back(r.key[k]);
        a.push_back(r.a[k]);
        b.push_back(r.b[k]);
        alive.push_back(r.alive[k]);
        c.insert(c.end(), r.c.begin() + std::ptrdiff_t(k * C), r.c.begin() + std::ptrdiff_t((k + 1) * C));
        h.insert(h.end(), r.h.begin() + std::ptrdiff_t(k * H), r.h.begin() + std::ptrdiff_t((k + 1) * H));
    }
    template <class Archive>
    void serialize(Archive& ar) {
        ar(key)(a)(b)(alive)(c)(h);
    }
};

/// What one rank sends another in a cut: particle rows with their new owners and the fields'
/// state of those rows (walls, water), bonds, springs.
template <class Sim>
struct piece {
    using store_type = typename Sim::store_type;
    using field_set = typename Sim::field_set;
    using scalar = typename Sim::scalar;
    piece(store_type empty, field_set no_rows) : particles(std::move(empty)), fields(std::move(no_rows)) {}
    store_type particles;
    field_set fields; // row for row with `particles`
    std::vector<std::int32_t> owner;
    bond_records<Sim> bonds;
    std::vector<particle_id> spring_a, spring_b;
    std::vector<scalar> spring_xi; // contact_carry::width a pair
    template <class Xi>
    void push_spring(particle_id a, particle_id b, const Xi& xi) {
        spring_a.push_back(a);
        spring_b.push_back(b);
        spring_xi.insert(spring_xi.end(), xi.begin(), xi.end());
    }
    template <class Archive>
    void serialize(Archive& ar) {
        particles.serialize_rows(ar); // without the id map: bytes in proportion to the rows
        ar(fields)(owner)(bonds)(spring_a)(spring_b)(spring_xi);
    }
};

/// A part put together from pieces, in increasing stable id.
template <class Sim>
struct assembled {
    typename Sim::store_type particles;
    typename Sim::field_set fields; // row for row with `particles`
    std::vector<int> owner;
    typename Sim::bond_store_type bonds;
    std::vector<std::uint64_t> keys;
    bond_records<Sim> detached;
    decltype(std::declval<const Sim&>().contact_springs()) springs;
};

/// An empty store of the scene of `p`: its dimension and materials, no particles.
template <class Store>
[[nodiscard]] Store empty_like(const Store& p) {
    Store e(p.dimension());
    for (const auto& m : p.materials()) e.add_material(m);
    return e;
}

/// Puts a rank's part together from the pieces it received: the particles in increasing stable
/// id, with their owners; the bonds whose two particles it holds in the whole scene's bond order
/// (a broken one without them kept aside as a record: an intact one without them is a logic
/// error); the springs keyed by stable ids. `like`, `like_fields`: a store and the fields of
/// the scene (its dimension, materials, walls and water).
template <class Sim>
[[nodiscard]] assembled<Sim> assemble(const std::vector<piece<Sim>>& in, const typename Sim::store_type& like,
                                      const typename Sim::field_set& like_fields) {
    using store_type = typename Sim::store_type;
    using scalar = typename Sim::scalar;
    assembled<Sim> out{empty_like(like), like_fields.empty_like(), {}, {}, {}, {}, {}};
    std::vector<int> owner;
    for (const piece<Sim>& pc : in) {
        std::vector<std::uint32_t> all(pc.particles.size());
        std::iota(all.begin(), all.end(), 0u);
        out.particles.append(pc.particles, all);
        out.fields.append(pc.fields, all);
        owner.insert(owner.end(), pc.owner.begin(), pc.owner.end());
    }
    std::vector<std::uint32_t> order(out.particles.size());
    std::iota(order.begin(), order.end(), 0u);
    const auto ids = out.particles.ids();
    std::sort(order.begin(), order.end(), [&](std::uint32_t u, std::uint32_t v) { return ids[u] < ids[v]; });
    out.particles.select(order);
    out.fields.select(order);
    for (const std::uint32_t k : order) out.owner.push_back(owner[k]);
    // the bonds in the whole scene's order
    std::vector<std::pair<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>>> bonds;
    for (std::uint32_t s = 0; s < in.size(); ++s)
        for (std::uint32_t k = 0; k < in[s].bonds.size(); ++k) bonds.push_back({in[s].bonds.key[k], {s, k}});
    std::sort(bonds.begin(), bonds.end());
    constexpr int C = bond_records<Sim>::C, H = bond_records<Sim>::H;
    for (const auto& [key, at] : bonds) {
        const bond_records<Sim>& r = in[at.first].bonds;
        const std::size_t k = at.second;
        const std::size_t i = out.particles.find(r.a[k]), j = out.particles.find(r.b[k]);
        if (i == store_type::npos || j == store_type::npos) {
            if (r.alive[k] != 0)
                throw std::logic_error("distributed_simulation: intact bond " + std::to_string(key) +
                                       " reached a rank without both its particles");
            out.detached.push(r, k);
            continue;
        }
        std::array<scalar, std::size_t(C)> c{};
        std::array<scalar, std::size_t(H)> h{};
        for (int q = 0; q < C; ++q) c[std::size_t(q)] = r.c[k * C + std::size_t(q)];
        for (int q = 0; q < H; ++q) h[std::size_t(q)] = r.h[k * H + std::size_t(q)];
        out.bonds.add(std::uint32_t(i), std::uint32_t(j), c, h);
        if (r.alive[k] == 0) out.bonds.break_bond(out.bonds.size() - 1);
        out.keys.push_back(key);
    }
    constexpr int HS = Sim::contact_carry::width; // the law's history, and the ledger's memory
    for (const piece<Sim>& pc : in)
        for (std::size_t k = 0; k < pc.spring_a.size(); ++k) {
            std::array<scalar, std::size_t(HS)> xi{};
            for (int q = 0; q < HS; ++q) xi[std::size_t(q)] = pc.spring_xi[k * HS + std::size_t(q)];
            out.springs.add(pc.spring_a[k], pc.spring_b[k], xi);
        }
    out.springs.sort();
    return out;
}


/// Every rank's pieces for this one, `out[q]` going to rank q (collective: one all-to-all of
/// their bytes, io/archive.hpp); `bytes_sent` grows by what this rank sent. `like`, `like_fields`:
/// a store and the fields of the scene.
template <class Sim>
[[nodiscard]] std::vector<piece<Sim>> exchange(const communicator& comm, const std::vector<piece<Sim>>& out,
                                               const typename Sim::store_type& like,
                                               const typename Sim::field_set& like_fields, std::uint64_t& bytes_sent) {
    const int ranks = comm.size();
    std::vector<unsigned char> send;
    const auto n = static_cast<std::size_t>(ranks);
    std::vector<int> counts(n), offsets(n), rcounts(n), roffsets(n);
    for (int q = 0; q < ranks; ++q) {
        io::byte_writer w;
        w(out[std::size_t(q)]);
        if (send.size() + w.bytes().size() > std::size_t(std::numeric_limits<int>::max()))
            throw invalid_argument("a part to move between ranks exceeds 2 GB; use more ranks");
        offsets[std::size_t(q)] = int(send.size());
        counts[std::size_t(q)] = int(w.bytes().size());
        send.insert(send.end(), w.bytes().begin(), w.bytes().end());
    }
    detail::check(MPI_Alltoall(counts.data(), 1, MPI_INT, rcounts.data(), 1, MPI_INT, comm.handle()),
                  "MPI_Alltoall (cut)");
    std::size_t total = 0;
    for (int q = 0; q < ranks; ++q) {
        roffsets[std::size_t(q)] = int(total);
        total += std::size_t(rcounts[std::size_t(q)]);
    }
    std::vector<unsigned char> recv(total);
    detail::check(MPI_Alltoallv(send.data(), counts.data(), offsets.data(), MPI_BYTE, recv.data(), rcounts.data(),
                                roffsets.data(), MPI_BYTE, comm.handle()),
                  "MPI_Alltoallv (cut)");
    bytes_sent += send.size();
    std::vector<piece<Sim>> in;
    for (int q = 0; q < ranks; ++q) {
        in.emplace_back(empty_like(like), like_fields.empty_like());
        io::byte_reader r(std::span<const unsigned char>(recv.data() + roffsets[std::size_t(q)],
                                                         std::size_t(rcounts[std::size_t(q)])),
                          "the part from rank " + std::to_string(q));
        r(in.back());
    }
    return in;
}

} // namespace floe::mpi::parts
