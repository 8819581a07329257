// SPDX-License-Identifier: MIT
/// @file
/// Structure-of-arrays bond store: the pair, the constants a bond law derived for it once, and
/// the history the law accumulates (forces and moments start at zero and grow by increments).
///
/// Hot state per bond, double 2D: i, j (8 B), four stiffnesses (32 B), section and strengths
/// (5 x 8 B), normal force, shear force, moment (24 B), alive flag and slot: 109 B. 3D adds the
/// shear force and moment vectors and the previous bond axis (7 x 8 B more).
///
/// Broken bonds stay in the arrays with `alive = 0` (so indices are stable during a run); they
/// carry no force. Spans go stale when a bond is added.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe {

/// Constants of one bond, derived by the bond law when the bond is made.
template <class S>
struct bond_constants {
    S kn_area;    ///< k_bn S_b, N/m
    S kt_area;    ///< k_bt S_b, N/m
    S kn_inertia; ///< k_bn I (bending), N m / rad
    S kt_polar;   ///< k_bt J (twisting), N m / rad
    S area;       ///< S_b, m^2
    S bend_modulus; ///< I / R_b: |M| / this is the bending stress, m^3
    S polar_modulus; ///< J / R_b, m^3
    S sigma_max;  ///< tensile strength, Pa
    S tau_max;    ///< shear strength, Pa
};

template <class S, int D>
class bond_store {
public:
    static constexpr int T = D == 2 ? 1 : 3; ///< shear-force components (local scalar in 2D)
    static constexpr int M = D == 2 ? 1 : 3; ///< moment components
    static constexpr int A = D == 2 ? 0 : 3; ///< stored axis components (3D only)

    /// Appends a bond between particle indices i and j.
    void add(std::uint32_t i, std::uint32_t j, const bond_constants<S>& c, const std::array<S, 3>& axis) {
        i_.push_back(i);
        j_.push_back(j);
        kn_a_.push_back(c.kn_area);
        kt_a_.push_back(c.kt_area);
        kn_i_.push_back(c.kn_inertia);
        kt_j_.push_back(c.kt_polar);
        area_.push_back(c.area);
        bend_mod_.push_back(c.bend_modulus);
        polar_mod_.push_back(c.polar_modulus);
        sigma_max_.push_back(c.sigma_max);
        tau_max_.push_back(c.tau_max);
        fn_.push_back(S(0));
        for (auto& v : ft_) v.push_back(S(0));
        for (auto& v : m_) v.push_back(S(0));
        for (int k = 0; k < A; ++k) axis_[k].push_back(axis[k]);
        alive_.push_back(1);
        slot_.push_back(npos);
        ++intact_;
    }

    static constexpr std::uint32_t npos = 0xffffffffu;

    [[nodiscard]] std::size_t size() const noexcept { return i_.size(); }
    [[nodiscard]] std::size_t intact() const noexcept { return intact_; }

    [[nodiscard]] std::span<const std::uint32_t> first() const noexcept { return i_; }
    [[nodiscard]] std::span<const std::uint32_t> second() const noexcept { return j_; }
    [[nodiscard]] std::span<const std::uint8_t> alive() const noexcept { return alive_; }
    /// Normal force, N, tension positive.
    [[nodiscard]] std::span<S> normal_force() noexcept { return fn_; }
    [[nodiscard]] std::span<const S> normal_force() const noexcept { return fn_; }
    /// Shear force: 2D the component along t = z x n acting on the second particle; 3D the vector.
    [[nodiscard]] std::span<S> shear_force(int k) noexcept { return ft_[k]; }
    [[nodiscard]] std::span<const S> shear_force(int k) const noexcept { return ft_[k]; }
    /// Moment on the second particle: 2D bending about z; 3D bending + twisting vector.
    [[nodiscard]] std::span<S> moment(int k) noexcept { return m_[k]; }
    [[nodiscard]] std::span<const S> moment(int k) const noexcept { return m_[k]; }
    /// Bond axis at the previous step (3D: to rotate the stored shear force and moment).
    [[nodiscard]] std::span<S> axis(int k) noexcept { return axis_[k]; }
    [[nodiscard]] std::span<const S> axis(int k) const noexcept { return axis_[k]; }

    [[nodiscard]] std::span<const S> kn_area() const noexcept { return kn_a_; }
    [[nodiscard]] std::span<const S> kt_area() const noexcept { return kt_a_; }
    [[nodiscard]] std::span<const S> kn_inertia() const noexcept { return kn_i_; }
    [[nodiscard]] std::span<const S> kt_polar() const noexcept { return kt_j_; }
    [[nodiscard]] std::span<const S> area() const noexcept { return area_; }
    [[nodiscard]] std::span<const S> bend_modulus() const noexcept { return bend_mod_; }
    [[nodiscard]] std::span<const S> polar_modulus() const noexcept { return polar_mod_; }
    [[nodiscard]] std::span<const S> sigma_max() const noexcept { return sigma_max_; }
    [[nodiscard]] std::span<const S> tau_max() const noexcept { return tau_max_; }
    /// Neighbour-list slot of the bonded pair (to switch its contact off), or npos.
    [[nodiscard]] std::span<std::uint32_t> slot() noexcept { return slot_; }
    [[nodiscard]] std::span<const std::uint32_t> slot() const noexcept { return slot_; }

    /// Marks bond b broken and clears its history.
    void break_bond(std::size_t b) noexcept {
        if (!alive_[b]) return;
        alive_[b] = 0;
        --intact_;
        fn_[b] = S(0);
        for (auto& v : ft_) v[b] = S(0);
        for (auto& v : m_) v[b] = S(0);
    }

    /// After the particles were reordered (`new_index[old]`): renames the bonds' particles,
    /// keeps first < second (swapping a bond's ends reverses its axis, shear force vector and
    /// moment; in 2D the shear force is a component along the axis's normal and keeps its
    /// sign), and sorts the bonds by (first, second) for locality. Bond indices change.
    void renumber(std::span<const std::uint32_t> new_index) {
        const std::size_t n = size();
        for (std::size_t b = 0; b < n; ++b) {
            std::uint32_t a = new_index[i_[b]], c = new_index[j_[b]];
            if (a > c) {
                std::swap(a, c);
                for (auto& v : m_) v[b] = -v[b];
                if constexpr (D == 3) {
                    for (auto& v : ft_) v[b] = -v[b];
                    for (auto& v : axis_) v[b] = -v[b];
                }
            }
            i_[b] = a;
            j_[b] = c;
        }
        std::vector<std::uint32_t> order(n);
        for (std::size_t b = 0; b < n; ++b) order[b] = static_cast<std::uint32_t>(b);
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
            return i_[x] != i_[y] ? i_[x] < i_[y] : j_[x] < j_[y];
        });
        const auto apply = [&](auto& v) {
            auto old = v;
            for (std::size_t b = 0; b < n; ++b) v[b] = old[order[b]];
        };
        apply(i_);
        apply(j_);
        for (auto* v : {&kn_a_, &kt_a_, &kn_i_, &kt_j_, &area_, &bend_mod_, &polar_mod_, &sigma_max_, &tau_max_, &fn_})
            apply(*v);
        for (auto& v : ft_) apply(v);
        for (auto& v : m_) apply(v);
        for (auto& v : axis_) apply(v);
        apply(alive_);
        apply(slot_);
    }

    /// Every field in a fixed order, for checkpoints (io/checkpoint.hpp); loading fails
    /// (`ar.fail`) when the fields disagree in length (the simulation checks the indices).
    template <class Archive>
    void serialize(Archive& ar) {
        ar(i_)(j_)(kn_a_)(kt_a_)(kn_i_)(kt_j_)(area_)(bend_mod_)(polar_mod_)(sigma_max_)(tau_max_)(fn_)(ft_)(m_)(axis_);
        ar(alive_)(slot_)(intact_);
        if constexpr (Archive::loading) {
            const std::size_t n = i_.size();
            bool same = j_.size() == n && alive_.size() == n && slot_.size() == n;
            for (const auto* v : {&kn_a_, &kt_a_, &kn_i_, &kt_j_, &area_, &bend_mod_, &polar_mod_, &sigma_max_, &tau_max_, &fn_})
                same = same && v->size() == n;
            for (const auto& v : ft_) same = same && v.size() == n;
            for (const auto& v : m_) same = same && v.size() == n;
            for (const auto& v : axis_) same = same && v.size() == n;
            std::size_t alive = 0;
            for (std::size_t b = 0; same && b < n; ++b) {
                same = i_[b] < j_[b];
                alive += alive_[b] != 0;
            }
            if (!same || alive != intact_) ar.fail("corrupt: the bond fields disagree");
        }
    }
private:
    std::vector<std::uint32_t> i_, j_;
    std::vector<S> kn_a_, kt_a_, kn_i_, kt_j_, area_, bend_mod_, polar_mod_, sigma_max_, tau_max_;
    std::vector<S> fn_;
    std::array<std::vector<S>, T> ft_;
    std::array<std::vector<S>, M> m_;
    std::array<std::vector<S>, A> axis_;
    std::vector<std::uint8_t> alive_;
    std::vector<std::uint32_t> slot_;
    std::size_t intact_ = 0;
};

} // namespace floe
