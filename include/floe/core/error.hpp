// SPDX-License-Identifier: MIT
/// @file
/// Errors thrown by floe. Every check happens where a parameter enters the library (a law's
/// constructor, `add_particle`, `set_time_step`), so a bad value is reported with the name of the
/// field and the value itself, never later as a NaN in the results.
#pragma once

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace floe {

/// A parameter is out of its domain (non-positive size, NaN, unknown option, ...).
class invalid_argument : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// The requested time step is above the stable limit that floe estimates.
class unstable_time_step : public std::runtime_error {
public:
    unstable_time_step(const std::string& what, double requested, double limit)
        : std::runtime_error(what), requested_(requested), limit_(limit) {}
    /// The step that was asked for, s.
    [[nodiscard]] double requested() const noexcept { return requested_; }
    /// The stable limit floe estimated, s.
    [[nodiscard]] double limit() const noexcept { return limit_; }

private:
    double requested_;
    double limit_;
};

/// The run went wrong: the state became non-finite or a particle moved implausibly far in one
/// step (the time step above the stable limit, or particles placed with a large overlap). Thrown
/// by the step's guard (`simulation::set_guard`), which names the step and the particle.
class simulation_error : public std::runtime_error {
public:
    simulation_error(const std::string& what, std::uint64_t step, std::uint32_t particle)
        : std::runtime_error(what), step_(step), particle_(particle) {}
    /// The step after which the guard tripped.
    [[nodiscard]] std::uint64_t step() const noexcept { return step_; }
    /// Stable id of the first offending particle.
    [[nodiscard]] std::uint32_t particle() const noexcept { return particle_; }

private:
    std::uint64_t step_;
    std::uint32_t particle_;
};

namespace detail {

template <class T>
[[nodiscard]] std::string format_value(T value) {
    std::ostringstream os;
    os.precision(6);
    os << value;
    return os.str();
}

/// Throws `floe::invalid_argument` unless `value` is finite and > 0.
template <class T>
void require_positive(std::string_view field, T value) {
    if (!std::isfinite(static_cast<double>(value)) || !(value > T(0)))
        throw invalid_argument(std::string(field) + " must be a finite positive number, got " +
                               format_value(value));
}

/// Throws unless `value` is finite and >= 0.
template <class T>
void require_non_negative(std::string_view field, T value) {
    if (!std::isfinite(static_cast<double>(value)) || value < T(0))
        throw invalid_argument(std::string(field) + " must be a finite non-negative number, got " +
                               format_value(value));
}

/// Throws unless `value` is finite.
template <class T>
void require_finite(std::string_view field, T value) {
    if (!std::isfinite(static_cast<double>(value)))
        throw invalid_argument(std::string(field) + " must be finite, got " + format_value(value));
}

/// Throws unless lo <= value <= hi (and finite).
template <class T>
void require_in_range(std::string_view field, T value, T lo, T hi) {
    if (!std::isfinite(static_cast<double>(value)) || value < lo || value > hi)
        throw invalid_argument(std::string(field) + " must lie in [" + format_value(lo) + ", " +
                               format_value(hi) + "], got " + format_value(value));
}

} // namespace detail
} // namespace floe
