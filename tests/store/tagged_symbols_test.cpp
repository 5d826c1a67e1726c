// The word-at-a-time reader of Draco's tagged symbol streams against Draco's own decoder:
// the same values from valid streams, and the same verdict on damaged ones.
#include <catch2/catch.hpp>

#include <random>

#include <draco/compression/entropy/symbol_decoding.h>
#include <draco/compression/entropy/symbol_encoding.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>

#include "store/tagged_symbols.h"

using namespace bodyspace;

namespace {
constexpr std::uint16_t kVersion = DRACO_BITSTREAM_VERSION(2, 2);

struct Decoded {
  bool ok = false;
  std::vector<std::uint32_t> values;
};

// Draco's own decoder, or this project's reader.
Decoded decoded(bool by_draco, const std::string& bytes, std::uint32_t count, int components) {
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  buffer.set_bitstream_version(kVersion);
  Decoded d;
  d.values.assign(count, 0);
  d.ok = by_draco ? draco::DecodeSymbols(count, components, &buffer, d.values.data())
                  : store::decode_tagged_symbols(buffer, count, components, d.values.data());
  return d;
}
Decoded by_draco(const std::string& bytes, std::uint32_t count, int components) { return decoded(true, bytes, count, components); }
Decoded by_reader(const std::string& bytes, std::uint32_t count, int components) { return decoded(false, bytes, count, components); }

std::string tagged(const std::vector<std::uint32_t>& values, int components) {
  draco::Options options;
  draco::SetSymbolEncodingMethod(&options, draco::SYMBOL_CODING_TAGGED);
  draco::EncoderBuffer out;
  REQUIRE(draco::EncodeSymbols(values.data(), static_cast<int>(values.size()), components, &options, &out));
  return std::string(out.data(), out.size());
}
}  // namespace

TEST_CASE("tagged symbol streams read word by word give what Draco's decoder gives", "[store][codec]") {
  std::mt19937 random(17);  // 32-bit results: no conversions to warn about
  // Residual-like values (mostly a few steps, some far out, up to 2^20: larger ones cost
  // Draco's encoder a table as long as the value), in groups of 3 and 1.
  for (int components : {3, 1}) {
    for (int trial = 0; trial < 8; ++trial) {
      const std::uint32_t count = static_cast<std::uint32_t>(components) * static_cast<std::uint32_t>(1 + random() % 3000);
      std::vector<std::uint32_t> values(count);
      std::geometric_distribution<std::uint32_t> small(0.2);
      for (auto& v : values) v = random() % 50 == 0 ? static_cast<std::uint32_t>(random() % (1u << 20)) : small(random);
      const std::string bytes = tagged(values, components);
      const Decoded ours = by_reader(bytes, count, components);
      REQUIRE(ours.ok);
      CHECK(ours.values == values);
      CHECK(ours.values == by_draco(bytes, count, components).values);
      // Damaged copies: a byte changed, or the stream cut short. Both readers agree on each.
      for (int damage = 0; damage < 40; ++damage) {
        std::string bad = bytes;
        if (damage % 4 == 3) {
          bad.resize(static_cast<std::size_t>(random()) % bad.size());
        } else {
          bad[static_cast<std::size_t>(random()) % bad.size()] = static_cast<char>(random());
        }
        const Decoded mine = by_reader(bad, count, components);
        if (!bad.empty() && bad[0] != 0) {  // not the tagged scheme: this reader refuses it
          CHECK_FALSE(mine.ok);
          continue;
        }
        const Decoded theirs = by_draco(bad, count, components);
        CHECK(mine.ok == theirs.ok);
        if (mine.ok && theirs.ok) CHECK(mine.values == theirs.values);
      }
    }
  }
  CHECK(by_reader("", 0, 3).ok);
  CHECK_FALSE(by_reader(tagged({1, 2, 3}, 3), 4, 3).ok);  // not a multiple of the group
}
