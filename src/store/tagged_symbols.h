// Draco's tagged symbol stream (what draco::EncodeSymbols writes with SYMBOL_CODING_TAGGED),
// decoded with Draco's own rANS decoder for the tags but a bit reader that takes each value's
// bits at once. Draco's DecoderBuffer reads raw bits one at a time (BitDecoder::GetBits loops
// over the bits), which made the raw bits most of a stored body's decoding: 200 us of the
// 330 us a 13,380-vertex body took (with this reader and a branch-free traversal, 150 us). The stream and the results are Draco's: the tests compare
// this reader with draco::DecodeSymbols on valid and on damaged streams.
#pragma once
#include <cstdint>

namespace draco {
class DecoderBuffer;
}

namespace bodyspace::store {

/// Decodes `count` values in groups of `components` (count a multiple of it) from `buffer`
/// (its bitstream version set), as draco::DecodeSymbols does for a tagged stream: false
/// where it fails (a raw-scheme stream included, which this reader does not take).
bool decode_tagged_symbols(draco::DecoderBuffer& buffer, std::uint32_t count, int components, std::uint32_t* out);

}  // namespace bodyspace::store
