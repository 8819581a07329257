// SPDX-License-Identifier: MIT
/// @file
/// Parallel bond with brittle breakage (Potyondy & Cundall 2004; the ice-beam paper, eqs. 5-18).
///
/// Geometry of the bond between particles i and j:
///   R_b = lambda_R min(r_i, r_j),  l_b = r_i + r_j   (eq. 5; eq. 6 read as l_b = r_i + r_j)
///   section from the dimension policy: 2D the cuboid S_b = 2 R_b h_b, I_z = (2/3) h_b R_b^3,
///   I_x = I_y = (1/6) h_b^3 R_b, J = I_y + I_z; 3D the cylinder pi R_b^2, pi R_b^4/4, pi R_b^4/2.
/// Stiffness per unit area: k_bn = E_b / l_b, k_bt = k_bn / lambda_ns (eqs. 7-8).
///
/// Forces and moments start at zero and grow by increments from the relative motion at the
/// bond centre (bond/kinematics.hpp; eqs. 11-14):
///   dF_n = k_bn S_b u_n dt                  (tension positive)
///   dF_t = -k_bt S_b v_t dt                 (on j)
///   dM_b = -k_bn I (w_j - w_i)_bend dt,  dM_tw = -k_bt J (w_j - w_i)_twist dt
/// The stored shear force and moment turn with the bond axis. 2D: they live in the bond frame
/// (F_t is the component along t = (-n_y, n_x)). 3D (`turn`): first the rotation taking the old
/// axis a to n by Rodrigues' formula (k = a x n, c = a . n: R v = c v + k x v + k (k . v)/(1 + c)),
/// then the mean spin phi = (w_i + w_j) . n dt / 2 about n (R v = cos(phi) v + sin(phi) n x v +
/// (1 - cos(phi)) (n . v) n); after the increment F_t is kept in the section plane.
///
/// Failure (eqs. 16-18), beam theory on the outer fibre:
///   sigma_max = F_n / S_b + |M_bend| R_b / I     (2D: I = I_z; compression lowers it)
///   tau_max   = |F_t| / S_b + |M_tw| R_b / J     (no twist in 2D)
/// The bond breaks when sigma_max > sigma_b (tension) or tau_max > tau_b (shear), for good.
///
/// Strain energy: F_n^2/(2 k_n S) + |F_t|^2/(2 k_t S) + M_b^2/(2 k_n I) (+ M_tw^2/(2 k_t J) in 3D).
#pragma once

#include <floe/bond/kinematics.hpp>
#include <floe/concepts/bond_law.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/core/lanes.hpp>
#include <floe/core/sphere3d.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace floe::bond {

/// Stress state of a bond, Pa.
template <class S>
struct bond_stress {
    S sigma; ///< sigma_max, tensile outer-fibre stress
    S tau;   ///< tau_max, shear stress
};

/// The loads a bond's section carries (magnitudes but the normal force), N and N m.
template <class S>
struct bond_load {
    S normal;   ///< F_n, tension positive
    S shear;    ///< |F_t|
    S bending;  ///< |M_bend|
    S twisting; ///< |M_tw| (0 in 2D)
};

/// Section moduli of a bond: the load over these is the stress.
template <class S>
struct section_moduli {
    S area;  ///< S_b, m^2
    S bend;  ///< I / R_b, m^3
    S polar; ///< J / R_b, m^3 (no twist in 2D: any positive value)
};

/// sin(phi) and 1 - cos(phi). Below |phi| = 1/64 (the spin of a bond in one stable step is far
/// smaller) by their Taylor series, whose first omitted terms, phi^11/11! and phi^10/10!, lie
/// below 1e-20 relative there; above by std::sin and std::cos.
template <class S>
FLOE_LANE_INLINE void sin_one_minus_cos(S phi, S& sin_phi, S& one_minus_cos) noexcept {
    const S p2 = phi * phi;
    if (p2 < S(1) / S(4096)) {
        // Horner with the reciprocals as constants (a division each would cost more than the rest)
        constexpr S c6 = S(1) / S(6), c20 = S(1) / S(20), c42 = S(1) / S(42), c72 = S(1) / S(72);
        constexpr S c12 = S(1) / S(12), c30 = S(1) / S(30), c56 = S(1) / S(56);
        sin_phi = phi * (S(1) - p2 * c6 * (S(1) - p2 * c20 * (S(1) - p2 * c42 * (S(1) - p2 * c72))));
        one_minus_cos = S(0.5) * p2 * (S(1) - p2 * c12 * (S(1) - p2 * c30 * (S(1) - p2 * c56)));
    } else {
        sin_phi = std::sin(phi);
        one_minus_cos = S(1) - std::cos(phi);
    }
}

/// `sin_one_minus_cos` lane by lane: the series on every lane when all the angles are small.
template <class S, int N>
FLOE_LANE_INLINE void sin_one_minus_cos(detail::pack<S, N> phi, detail::pack<S, N>& sin_phi,
                                        detail::pack<S, N>& one_minus_cos) noexcept {
    using P = detail::pack<S, N>;
    const P p2 = phi * phi;
    if ((p2 < P(S(1) / S(4096))).all()) [[likely]] {
        const P c6(S(1) / S(6)), c20(S(1) / S(20)), c42(S(1) / S(42)), c72(S(1) / S(72));
        const P c12(S(1) / S(12)), c30(S(1) / S(30)), c56(S(1) / S(56)), one(S(1)), half(S(0.5));
        sin_phi = phi * (one - p2 * c6 * (one - p2 * c20 * (one - p2 * c42 * (one - p2 * c72))));
        one_minus_cos = half * p2 * (one - p2 * c12 * (one - p2 * c30 * (one - p2 * c56)));
    } else {
        S s[N], o[N];
        for (int l = 0; l < N; ++l) sin_one_minus_cos(phi.lane(l), s[l], o[l]);
        sin_phi = P::load(s);
        one_minus_cos = P::load(o);
    }
}

struct parallel_bond {
    static constexpr bool enabled = true;

    /// Constants per bond, in the store's order.
    enum constant : int {
        kn_area,       ///< k_bn S_b, N/m
        kt_area,       ///< k_bt S_b, N/m
        kn_inertia,    ///< k_bn I (bending), N m/rad
        kt_polar,      ///< k_bt J (twisting), N m/rad
        area,          ///< S_b, m^2
        bend_modulus,  ///< I / R_b: |M| / this is the bending stress, m^3
        polar_modulus, ///< J / R_b, m^3
        sigma_max,     ///< tensile strength, Pa
        tau_max,       ///< shear strength, Pa
        constant_fields
    };
    static constexpr int constant_count = constant_fields;

    /// History per bond in D dimensions: F_n, then F_t (1 or 3), M (1 or 3) and in 3D the axis
    /// of the last step (to turn the stored F_t and M with the bond).
    template <int D>
    struct history_fields {
        static constexpr int normal = 0;
        static constexpr int shear = 1;
        static constexpr int moment = shear + shear_dim<D>;
        static constexpr int axis = moment + (D == 2 ? 1 : 3);
        static constexpr int count = axis + (D == 2 ? 0 : 3);
    };
    template <int D>
    static constexpr int history_count = history_fields<D>::count;

    /// How the history changes when the bond's two particles swap roles: the moment (2D and
    /// 3D), and in 3D the shear vector and the axis, change sign; F_n and the 2D shear
    /// component along t = z x n (n and the force both reverse) keep it.
    template <int D>
    static constexpr auto swap_parity = [] {
        std::array<signed char, std::size_t(history_count<D>)> p{};
        for (auto& s : p) s = -1;
        p[history_fields<D>::normal] = 1;
        if constexpr (D == 2) p[history_fields<D>::shear] = 1;
        return p;
    }();

    struct parameters {
        double youngs_modulus = 1e9;   ///< E_b, Pa (paper Table 1)
        double stiffness_ratio = 2.0;  ///< lambda_ns = k_bn / k_bt
        double radius_factor = 1.0;    ///< lambda_R in (0, 1]
        double tensile_strength = 1e6; ///< sigma_b, Pa
        double shear_strength = 0.0;   ///< tau_b, Pa; 0 = same as sigma_b (paper section 2.3)
    };

    parallel_bond() : parallel_bond(parameters{}) {}
    explicit parallel_bond(const parameters& p) : p_(p) {
        floe::detail::require_positive("bond youngs_modulus", p.youngs_modulus);
        floe::detail::require_positive("bond stiffness_ratio", p.stiffness_ratio);
        floe::detail::require_in_range("bond radius_factor", p.radius_factor, 1e-6, 1.0);
        floe::detail::require_positive("bond tensile_strength", p.tensile_strength);
        floe::detail::require_non_negative("bond shear_strength", p.shear_strength);
        if (p_.shear_strength == 0.0) p_.shear_strength = p_.tensile_strength;
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    /// Constants of a bond between particles of radii ri and rj.
    template <class Dim>
    [[nodiscard]] std::array<typename Dim::scalar, constant_count> constants(const Dim& dim, typename Dim::scalar ri,
                                                                            typename Dim::scalar rj) const noexcept {
        using S = typename Dim::scalar;
        const S rb = static_cast<S>(p_.radius_factor) * std::min(ri, rj);
        const S lb = ri + rj;
        const auto sec = dim.section(rb);
        const S kn = static_cast<S>(p_.youngs_modulus) / lb;
        const S kt = kn / static_cast<S>(p_.stiffness_ratio);
        return {kn * sec.area, kt * sec.area, kn * sec.i_bend, kt * sec.j_polar, sec.area,
                sec.i_bend / sec.half_width, sec.j_polar / sec.half_width,
                static_cast<S>(p_.tensile_strength), static_cast<S>(p_.shear_strength)};
    }

    /// A new bond's history along axis n: no load; in 3D the axis itself.
    template <class S, int D>
    [[nodiscard]] static std::array<S, std::size_t(history_count<D>)> initial_history(const S (&n)[D]) noexcept {
        std::array<S, std::size_t(history_count<D>)> h{};
        if constexpr (D == 3)
            for (int c = 0; c < 3; ++c) h[std::size_t(history_fields<D>::axis + c)] = n[c];
        return h;
    }

    /// Turns the stored shear force and moment with the bond (3D; nothing to do in 2D).
    template <class V, int D, int R>
    FLOE_LANE_INLINE static void turn(const kinematics<V, D, R>& k, V* h) noexcept {
        if constexpr (D == 3) {
            using S = lane_scalar<V>;
            using F = history_fields<3>;
            const V one(S(1)), half(S(0.5));
            V a[3], fv[3], mv[3];
            for (int c = 0; c < 3; ++c) {
                a[c] = h[F::axis + c];
                fv[c] = h[F::shear + c];
                mv[c] = h[F::moment + c];
            }
            {   // old axis a -> n; an axis flipped in one step (impossible at a stable dt): -v
                V kx[3];
                cross(a, k.n, kx);
                const V cb = dot(a, k.n);
                const auto flip = cb <= V(S(-0.999999));
                const V inv1c = one / (one + cb);
                V kxf[3], kxm[3];
                cross(kx, fv, kxf);
                cross(kx, mv, kxm);
                const V kf = dot(kx, fv) * inv1c, km = dot(kx, mv) * inv1c;
                for (int c = 0; c < 3; ++c) {
                    fv[c] = select(flip, -fv[c], cb * fv[c] + kxf[c] + kx[c] * kf);
                    mv[c] = select(flip, -mv[c], cb * mv[c] + kxm[c] + kx[c] * km);
                }
            }
            {   // the mean spin about n
                const V spin = half * dot(k.w_sum, k.n) * k.dt;
                V sn, omc;
                sin_one_minus_cos(spin, sn, omc);
                const V cs = one - omc;
                V nxf[3], nxm[3];
                cross(k.n, fv, nxf);
                cross(k.n, mv, nxm);
                const V nf = omc * dot(k.n, fv), nm = omc * dot(k.n, mv);
                for (int c = 0; c < 3; ++c) {
                    fv[c] = cs * fv[c] + sn * nxf[c] + nf * k.n[c];
                    mv[c] = cs * mv[c] + sn * nxm[c] + nm * k.n[c];
                }
            }
            for (int c = 0; c < 3; ++c) {
                h[F::shear + c] = fv[c];
                h[F::moment + c] = mv[c];
            }
        } else {
            (void)k, (void)h;
        }
    }

    /// Adds the step's increments (eqs. 11-14) to the history h of a bond with constants c.
    template <class V, int D, int R>
    FLOE_LANE_INLINE static void increment(const kinematics<V, D, R>& k, const V* c, V* h) noexcept {
        using F = history_fields<D>;
        h[F::normal] = h[F::normal] + c[kn_area] * k.u_n * k.dt;
        if constexpr (D == 2) {
            h[F::shear] = h[F::shear] - c[kt_area] * k.v_t[0] * k.dt;
            h[F::moment] = h[F::moment] - c[kn_inertia] * (k.w_rel[0] * k.dt);
        } else {
            V fv[3], dw[3];
            for (int q = 0; q < 3; ++q) {
                fv[q] = h[F::shear + q] - c[kt_area] * k.v_t[q] * k.dt;
                dw[q] = k.w_rel[q] * k.dt;
            }
            const V fdn = dot(fv, k.n);
            for (int q = 0; q < 3; ++q) h[F::shear + q] = fv[q] - fdn * k.n[q]; // in the section plane
            const V dtw = dot(dw, k.n);
            for (int q = 0; q < 3; ++q)
                h[F::moment + q] = h[F::moment + q] - (c[kn_inertia] * (dw[q] - dtw * k.n[q]) + c[kt_polar] * dtw * k.n[q]);
            for (int q = 0; q < 3; ++q) h[F::axis + q] = k.n[q];
        }
    }

    /// What the bond applies: its stored forces and moment.
    template <class V, int D, int R>
    [[nodiscard]] FLOE_LANE_INLINE static bond_force<V, D, R> force(const kinematics<V, D, R>&, const V*, const V* h) noexcept {
        using F = history_fields<D>;
        bond_force<V, D, R> f;
        f.normal = h[F::normal];
        for (int q = 0; q < shear_dim<D>; ++q) f.shear[q] = h[F::shear + q];
        for (int q = 0; q < R; ++q) f.moment[q] = h[F::moment + q];
        return f;
    }

    /// The section's loads from the history, with n the axis (for the twist in 3D).
    template <class V, int D>
    [[nodiscard]] FLOE_LANE_INLINE static bond_load<V> load(const V (&n)[D], const V* h) noexcept {
        using F = history_fields<D>;
        using std::abs;
        using std::sqrt;
        if constexpr (D == 2) {
            (void)n;
            return {h[F::normal], abs(h[F::shear]), abs(h[F::moment]), V(lane_scalar<V>(0))};
        } else {
            V fv[3], mv[3], mb[3];
            for (int c = 0; c < 3; ++c) {
                fv[c] = h[F::shear + c];
                mv[c] = h[F::moment + c];
            }
            const V mtw = dot(mv, n);
            for (int c = 0; c < 3; ++c) mb[c] = mv[c] - mtw * n[c];
            return {h[F::normal], sqrt(dot(fv, fv)), sqrt(dot(mb, mb)), abs(mtw)};
        }
    }

    /// Beam-theory stresses of a section carrying `l`.
    template <class S>
    [[nodiscard]] static bond_stress<S> stress(const bond_load<S>& l, const section_moduli<S>& m) noexcept {
        return {l.normal / m.area + l.bending / m.bend, l.shear / m.area + l.twisting / m.polar};
    }

    /// Relative margin of the division-free break screen: its products and sums differ from
    /// `stress`'s quotients by a few ulp of the largest term, far below this.
    static constexpr double screen_margin = 1e-12;

    /// False only when the bond is certainly below both strengths (lane-wise for a pack; the
    /// loop then skips `check`): sigma = F_n / S + M_b / W_b > sigma_b multiplied out by
    /// S W_b > 0 (and tau likewise by S W_p), so the common case needs no division. NaN
    /// stresses compare false here as in `check`.
    template <class V, int D>
    [[nodiscard]] FLOE_LANE_INLINE static auto may_break(const V (&n)[D], const V* c, const V* h) noexcept {
        using std::abs;
        const bond_load<V> l = load(n, h);
        const V eps(static_cast<lane_scalar<V>>(screen_margin));
        const V ar = c[area], bend = c[bend_modulus];
        const V a = l.normal * bend, m = l.bending * ar, rs = c[sigma_max] * ar * bend;
        const auto tension = (a + m) + eps * (abs(a) + m + rs) > rs;
        const auto shear = [&] {
            if constexpr (D == 3) {
                const V polar = c[polar_modulus];
                const V t = l.shear * polar, tw = l.twisting * ar, rt = c[tau_max] * ar * polar;
                return (t + tw) + eps * (t + tw + rt) > rt;
            } else {
                const V rt = c[tau_max] * ar;
                return l.shear + eps * (l.shear + rt) > rt;
            }
        }();
        if constexpr (std::is_floating_point_v<V>) return bool(tension || shear);
        else return tension | shear;
    }

    /// The break test of one bond (eqs. 16-18).
    template <class S, int D>
    [[nodiscard]] static failure<S> check(const S (&n)[D], const S* c, const S* h) noexcept {
        const bond_load<S> l = load(n, h);
        const auto st = stress(l, section_moduli<S>{c[area], c[bend_modulus], D == 3 ? c[polar_modulus] : S(1)});
        const S rs = st.sigma / c[sigma_max];
        const S rt = st.tau / c[tau_max];
        failure<S> f;
        f.broken = st.sigma > c[sigma_max] || st.tau > c[tau_max];
        f.mode = rs >= rt ? break_mode::tension : break_mode::shear;
        f.sigma = st.sigma;
        f.tau = st.tau;
        f.utilisation = std::max(rs, rt);
        return f;
    }

    /// Strain energy of a bond, J (the history's axis gives the twist in 3D).
    template <int D, class S>
    [[nodiscard]] static double energy(const S* c, const S* h) noexcept {
        using F = history_fields<D>;
        const double fn = h[F::normal];
        double ft2 = 0.0, m2 = 0.0, mtw = 0.0;
        for (int k = 0; k < shear_dim<D>; ++k) ft2 += double(h[F::shear + k]) * h[F::shear + k];
        if constexpr (D == 2) {
            m2 = double(h[F::moment]) * h[F::moment];
        } else {
            S m[3], n[3];
            for (int k = 0; k < 3; ++k) {
                m[k] = h[F::moment + k];
                n[k] = h[F::axis + k];
            }
            mtw = double(dot(m, n));
            m2 = double(dot(m, m)) - mtw * mtw;
        }
        double e = 0.5 * fn * fn / c[kn_area] + 0.5 * ft2 / c[kt_area] + 0.5 * m2 / c[kn_inertia];
        if constexpr (D == 3) e += 0.5 * mtw * mtw / c[kt_polar];
        return e;
    }

    /// The bond's springs for the time-step estimate.
    template <int D, class S>
    [[nodiscard]] static bond_stiffness<S> stiffness(const S* c) noexcept {
        return {c[kn_area], c[kt_area], std::max(c[kn_inertia], D == 3 ? c[kt_polar] : S(0))};
    }

private:
    template <class V>
    FLOE_LANE_INLINE static V dot(const V (&a)[3], const V (&b)[3]) noexcept {
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    }
    template <class V>
    FLOE_LANE_INLINE static void cross(const V (&a)[3], const V (&b)[3], V (&out)[3]) noexcept {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    }

    parameters p_;
};

static_assert(BondLaw<parallel_bond, disk2d<double>>);
static_assert(BondLaw<parallel_bond, disk2d<float>>);
static_assert(BondLaw<parallel_bond, sphere3d<double>>);

} // namespace floe::bond
