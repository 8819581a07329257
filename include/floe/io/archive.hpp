// SPDX-License-Identifier: MIT
/// @file
/// Byte archives for checkpoints (io/checkpoint.hpp): one `serialize(Archive&)` member per
/// class lists its fields once, and the same list writes them (`byte_writer`) and reads them
/// back (`byte_reader`), so the two can never disagree on the order.
///
/// What an archive takes, by type:
///   - a class with a member `serialize(Archive&)`: that member;
///   - std::vector<T>: its length (uint64) and its elements, in one block when T is trivially
///     copyable;
///   - std::array<T, N> and fixed-size Eigen matrices: their elements;
///   - std::string: its length and its characters;
///   - any other trivially copyable type (numbers, enums, plain structs without padding): its
///     bytes; an empty type: nothing. A struct with padding has a `serialize` member, so that
///     its indeterminate padding bytes never reach the file (a checkpoint of the same state is
///     then the same bytes).
/// Bytes are written in the machine's own order: a checkpoint restarts a run on the machine
/// and build that wrote it (the file header records the byte order, and a reader on another
/// order refuses it). `byte_reader` checks every length against the bytes left, so a
/// truncated or corrupt payload throws `floe::io::checkpoint_error` instead of reading past
/// its end or allocating without bound.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace floe::io {

/// A checkpoint that cannot be read: missing, truncated, corrupt, of another format version
/// or of another model configuration.
class checkpoint_error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace archive_detail {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_eigen_fixed : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct is_eigen_fixed<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0)> {};

template <class T, class Ar>
concept has_serialize = requires(T& t, Ar& ar) { t.serialize(ar); };

} // namespace archive_detail

/// Appends the fields it is given to `bytes`.
class byte_writer {
public:
    static constexpr bool loading = false;

    template <class T>
    byte_writer& operator()(const T& v) {
        using namespace archive_detail;
        if constexpr (has_serialize<T, byte_writer>) {
            const_cast<T&>(v).serialize(*this); // serialize only reads its fields when writing
        } else if constexpr (is_vector<T>::value) {
            write_length(v.size());
            if constexpr (std::is_trivially_copyable_v<typename T::value_type> &&
                          !archive_detail::has_serialize<typename T::value_type, byte_writer>)
                raw(v.data(), v.size() * sizeof(typename T::value_type));
            else
                for (const auto& e : v) (*this)(e);
        } else if constexpr (is_array<T>::value) {
            for (const auto& e : v) (*this)(e);
        } else if constexpr (is_eigen_fixed<T>::value) {
            for (Eigen::Index k = 0; k < v.size(); ++k) (*this)(v.data()[k]);
        } else if constexpr (std::is_same_v<T, std::string>) {
            write_length(v.size());
            raw(v.data(), v.size());
        } else if constexpr (!std::is_empty_v<T>) { // an empty policy has no state
            static_assert(std::is_trivially_copyable_v<T>, "byte_writer: give the type a serialize(Archive&) member");
            raw(&v, sizeof(T));
        }
        return *this;
    }

    [[nodiscard]] const std::vector<unsigned char>& bytes() const noexcept { return bytes_; }

private:
    void write_length(std::size_t n) {
        const auto len = static_cast<std::uint64_t>(n);
        raw(&len, sizeof len);
    }
    void raw(const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        bytes_.insert(bytes_.end(), b, b + n);
    }
    std::vector<unsigned char> bytes_;
};

/// Reads fields back in the order they were written; throws `checkpoint_error` where the
/// bytes run out.
class byte_reader {
public:
    static constexpr bool loading = true;

    /// `what` names the source in error messages (the file).
    byte_reader(std::span<const unsigned char> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

    template <class T>
    byte_reader& operator()(T& v) {
        using namespace archive_detail;
        if constexpr (has_serialize<T, byte_reader>) {
            v.serialize(*this);
        } else if constexpr (is_vector<T>::value) {
            using E = typename T::value_type;
            // every element takes at least one byte, so a length beyond the bytes left is corrupt
            const std::size_t n = read_length(std::is_trivially_copyable_v<E> ? sizeof(E) : 1);
            v.resize(n);
            if constexpr (std::is_trivially_copyable_v<E> && !has_serialize<E, byte_reader>)
                raw(v.data(), n * sizeof(E));
            else
                for (auto& e : v) (*this)(e);
        } else if constexpr (is_array<T>::value) {
            for (auto& e : v) (*this)(e);
        } else if constexpr (is_eigen_fixed<T>::value) {
            for (Eigen::Index k = 0; k < v.size(); ++k) (*this)(v.data()[k]);
        } else if constexpr (std::is_same_v<T, std::string>) {
            v.resize(read_length(1));
            raw(v.data(), v.size());
        } else if constexpr (!std::is_empty_v<T>) {
            static_assert(std::is_trivially_copyable_v<T>, "byte_reader: give the type a serialize(Archive&) member");
            raw(&v, sizeof(T));
        }
        return *this;
    }

    /// Bytes not read yet.
    [[nodiscard]] std::size_t left() const noexcept { return bytes_.size() - at_; }
    /// Throws `checkpoint_error` naming the source and `why`.
    [[noreturn]] void fail(const std::string& why) const { throw checkpoint_error(what_ + ": " + why); }

private:
    std::size_t read_length(std::size_t element_bytes) {
        std::uint64_t n = 0;
        raw(&n, sizeof n);
        if (n > left() / element_bytes) fail("corrupt: a length of " + std::to_string(n) + " runs past the end of the data");
        return static_cast<std::size_t>(n);
    }
    void raw(void* p, std::size_t n) {
        if (n > left()) fail("truncated: " + std::to_string(n) + " bytes wanted, " + std::to_string(left()) + " left");
        if (n > 0) std::memcpy(p, bytes_.data() + at_, n);
        at_ += n;
    }
    std::span<const unsigned char> bytes_;
    std::size_t at_ = 0;
    std::string what_;
};

} // namespace floe::io
