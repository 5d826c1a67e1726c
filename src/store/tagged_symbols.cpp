#include "store/tagged_symbols.h"

#include <cstring>

#include <draco/compression/config/compression_shared.h>
#include <draco/compression/entropy/rans_symbol_decoder.h>
#include <draco/core/decoder_buffer.h>

namespace bodyspace::store {

bool decode_tagged_symbols(draco::DecoderBuffer& buffer, std::uint32_t count, int components, std::uint32_t* out) {
  if (count == 0) return true;
  if (components <= 0 || count % static_cast<std::uint32_t>(components) != 0) return false;
  std::uint8_t scheme = 0;
  if (!buffer.Decode(&scheme) || scheme != draco::SYMBOL_CODING_TAGGED) return false;
  // The tags (each group's bit length) are rANS-coded with 5-bit precision, as in Draco's
  // DecodeTaggedSymbols; the raw bits follow them, least significant first.
  draco::RAnsSymbolDecoder<5> tags;
  if (!tags.Create(&buffer) || !tags.StartDecoding(&buffer)) return false;
  if (tags.num_symbols() == 0) return false;
  const auto* next = reinterpret_cast<const std::uint8_t*>(buffer.data_head());
  const std::uint8_t* const end = next + buffer.remaining_size();
  std::uint64_t bits = 0;  // the next `held` bits, the first in the lowest place
  int held = 0;
  for (std::uint32_t i = 0; i < count; i += static_cast<std::uint32_t>(components)) {
    const std::uint32_t length = tags.DecodeSymbol();
    if (length > 32) return false;  // Draco's reader refuses more than 32 bits
    for (int j = 0; j < components; ++j) {
      if (end - next >= 8) {
        // Whole bytes up to 56 or more bits held, without a loop whose count depends on the
        // data (a branch mispredicted about once a value): eight bytes are loaded, as many
        // as fit are kept, and the pointer moves by those.
        std::uint64_t word;
        std::memcpy(&word, next, 8);  // little-endian, as Draco writes
        bits |= word << held;
        next += (63 - held) >> 3;
        held |= 56;
      } else {
        // Near the end, byte by byte; past it Draco's reader gives zeros, and so does this.
        while (held <= 56) {
          bits |= static_cast<std::uint64_t>(next < end ? *next++ : 0) << held;
          held += 8;
        }
      }
      out[i + static_cast<std::uint32_t>(j)] = static_cast<std::uint32_t>(bits & ((std::uint64_t{1} << length) - 1));
      bits >>= length;
      held -= static_cast<int>(length);
    }
  }
  tags.EndDecoding();
  return true;
}

}  // namespace bodyspace::store
