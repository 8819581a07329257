// SPDX-License-Identifier: MIT
// A field's totals over the ranks (mpi/id_order_sum.hpp): whatever share of the rows each rank
// holds, and in whatever order, every rank gets the totals and counts of one process summing the
// rows in stable-id order within each group, bit for bit; the particles a rank does not own are
// not counted.
#include <floe/concepts/field.hpp>
#include <floe/mpi/id_order_sum.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace {

constexpr std::size_t groups = 3, width = 4, row = width + 2;

/// 600 rows (group, id, values) of values spread over 12 orders of magnitude, so that the order
/// of the additions shows in the bits; ids 0..199, each in every group.
std::vector<double> all_rows() {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0), e(-6.0, 6.0);
    std::vector<double> rows;
    for (std::size_t g = 0; g < groups; ++g)
        for (std::size_t id = 0; id < 200; ++id) {
            rows.push_back(double(g));
            rows.push_back(double(id));
            for (std::size_t k = 0; k < width; ++k) rows.push_back(u(rng) * std::pow(10.0, e(rng)));
        }
    return rows;
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

} // namespace

TEST_CASE("mpi id_order_sum: any share of the rows over the ranks gives the totals of one process in id order") {
    const floe::mpi::communicator comm;
    const std::vector<double> rows = all_rows();
    std::vector<double> want(groups * width), got(groups * width), reversed(groups * width);
    std::vector<std::uint64_t> want_n(groups), got_n(groups);
    floe::particle_order_sum::total(groups, width, rows, want, want_n);
    // the same rows in the opposite order, in one process: another sum
    std::vector<double> back;
    for (std::size_t r = rows.size(); r >= row; r -= row) back.insert(back.end(), rows.begin() + std::ptrdiff_t(r - row), rows.begin() + std::ptrdiff_t(r));
    floe::particle_order_sum::total(groups, width, back, reversed, got_n);
    CHECK(!same(reversed, want)); // the order shows in the bits
    // this rank's share: every size-th id, or a contiguous block of ids, or all on the last rank
    for (int share = 0; share < 3; ++share) {
        CAPTURE(share);
        std::vector<double> mine;
        const auto n = std::size_t(comm.size()), me = std::size_t(comm.rank());
        for (std::size_t r = 0; r < rows.size(); r += row) {
            const auto id = std::size_t(rows[r + 1]);
            const bool here = share == 0 ? id % n == me : share == 1 ? id * n / 200 == me : me == n - 1;
            if (here) mine.insert(mine.end(), rows.begin() + std::ptrdiff_t(r), rows.begin() + std::ptrdiff_t(r + row));
        }
        std::vector<std::uint8_t> owned; // counts() is the decomposition's question, not total's
        floe::mpi::id_order_sum sum(comm, owned);
        sum.total(groups, width, mine, got, got_n);
        CHECK(same(got, want));
        CHECK(got_n == want_n);
    }
}

TEST_CASE("mpi id_order_sum: counts the owned particles only, and times itself") {
    const floe::mpi::communicator comm;
    const std::vector<std::uint8_t> owned{1, 0, 1};
    double seconds = 0.0;
    std::uint64_t sent = 0;
    floe::mpi::id_order_sum sum(comm, owned, &seconds, &sent);
    CHECK(sum.counts(0));
    CHECK(!sum.counts(1));
    CHECK(sum.counts(2));
    const std::vector<double> mine{0.0, double(comm.rank()), 1.0, 2.0, 3.0, 4.0};
    std::vector<double> totals(width);
    std::vector<std::uint64_t> counts(1);
    sum.total(1, width, mine, totals, counts);
    CHECK(counts[0] == std::uint64_t(comm.size()));
    CHECK(totals[3] == 4.0 * comm.size());
    CHECK(sent == 1);
    CHECK(seconds >= 0.0);
}
