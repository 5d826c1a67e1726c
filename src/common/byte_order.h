// Numbers as little-endian bytes, whatever the host: what the database's own binary formats
// (shape models) are written in, so that a .bodydb file reads the same on any machine.
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace bodyspace {

namespace detail {
template <class T>
using UnsignedOfSize = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint16_t>>;
}

/// Appends v's bytes, least significant first. T: an integer or floating-point type of 2, 4 or 8 bytes.
template <class T>
void append_le(std::string& out, T v) {
  static_assert(std::is_arithmetic_v<T> && (sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8));
  auto u = std::bit_cast<detail::UnsignedOfSize<T>>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i, u >>= 8) out.push_back(static_cast<char>(u & 0xffu));
}

/// Reads a T written by append_le at `at` and advances it. \pre at + sizeof(T) <= bytes.size().
template <class T>
T read_le(std::string_view bytes, std::size_t& at) {
  static_assert(std::is_arithmetic_v<T> && (sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8));
  detail::UnsignedOfSize<T> u = 0;
  for (std::size_t i = sizeof(T); i-- > 0;)
    u = static_cast<detail::UnsignedOfSize<T>>((u << 8) | static_cast<unsigned char>(bytes[at + i]));
  at += sizeof(T);
  return std::bit_cast<T>(u);
}

}  // namespace bodyspace
