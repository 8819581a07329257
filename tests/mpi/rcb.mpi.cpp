// SPDX-License-Identifier: MIT
// Recursive coordinate bisection over ranks (mpi/rcb.hpp): whatever share of the points each rank
// holds (every size-th point, or a contiguous block, or all of them on one rank), every rank gets
// the boxes and part weights of the serial partition of all the points, bit for bit, and each
// point the serial part; bad input on one rank is refused on all of them.
#include "../support/weighted_points.hpp"

#include <floe/mpi/rcb.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <vector>

namespace {

/// Points with their index in the whole set.
template <int D>
struct points : floe_test::weighted_points<D> {
    std::vector<std::size_t> index;
    void add(const points& all, std::size_t k) {
        for (std::size_t c = 0; c < std::size_t(D); ++c) this->x[c].push_back(all.x[c][k]);
        this->w.push_back(all.w[k]);
        index.push_back(k);
    }
};

/// The same points on every rank (a fixed seed): uniform in a box, weights 1 to 4.
template <int D>
points<D> all_points(std::size_t n) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<std::uint64_t> wd(1, 4);
    points<D> p;
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t c = 0; c < std::size_t(D); ++c) p.x[c].push_back((1.0 + double(c)) * u(rng));
        p.w.push_back(wd(rng));
        p.index.push_back(k);
    }
    return p;
}

template <int D>
void check_shares(const floe::mpi::communicator& comm) {
    const auto all = all_points<D>(700);
    const int r = comm.rank(), size = comm.size();
    for (int parts : {1, 2, 3, 5}) {
        const auto serial = floe::parallel::rcb_partition<D>(all.coords(), all.w, parts);
        for (int share = 0; share < 3; ++share) {
            INFO("dimension " << D << ", parts " << parts << ", share " << share << ", rank " << r << " of " << size);
            points<D> mine;
            const std::size_t n = all.w.size();
            for (std::size_t k = 0; k < n; ++k) {
                const bool take = share == 0   ? int(k % std::size_t(size)) == r
                                  : share == 1 ? int(k * std::size_t(size) / n) == r
                                               : r == size - 1; // all on the last rank
                if (take) mine.add(all, k);
            }
            const auto dist = floe::mpi::rcb_partition<D>(comm, mine.coords(), mine.w, parts);
            CHECK(dist.boxes == serial.boxes);
            CHECK(dist.weight == serial.weight);
            for (std::size_t m = 0; m < mine.index.size(); ++m) CHECK(dist.part[m] == serial.part[mine.index[m]]);
        }
    }
}

} // namespace

TEST_CASE("mpi rcb: any share of the points over the ranks gives the serial partition") {
    const floe::mpi::communicator comm;
    check_shares<2>(comm);
    check_shares<3>(comm);
}

TEST_CASE("mpi rcb: a bad weight or coordinate on one rank is refused on every rank") {
    const floe::mpi::communicator comm;
    auto all = all_points<2>(50);
    points<2> mine;
    for (std::size_t k = 0; k < all.w.size(); ++k)
        if (int(k % std::size_t(comm.size())) == comm.rank()) mine.add(all, k);
    auto bad_w = mine;
    if (comm.rank() == comm.size() - 1) bad_w.w[0] = 0;
    CHECK_THROWS_WITH_AS((void)floe::mpi::rcb_partition<2>(comm, bad_w.coords(), bad_w.w, 2),
                         doctest::Contains("a weight is zero"), floe::invalid_argument);
    auto bad_x = mine;
    if (comm.rank() == 0) bad_x.x[1][0] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH_AS((void)floe::mpi::rcb_partition<2>(comm, bad_x.coords(), bad_x.w, 2),
                         doctest::Contains("not finite"), floe::invalid_argument);
    points<2> none;
    CHECK_THROWS_WITH_AS((void)floe::mpi::rcb_partition<2>(comm, none.coords(), none.w, 2),
                         doctest::Contains("no points"), floe::invalid_argument);
}
