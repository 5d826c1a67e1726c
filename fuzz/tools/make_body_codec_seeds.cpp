// Writes valid fit blobs of the fuzz grid (fuzz/grid_codec.h) into a folder, as seeds for
// fuzz_body_codec: smooth bumps at several error bounds and encoder speeds, so the fuzzer
// starts past the header and inside Draco's decoder and the prediction traversal.
//   make_body_codec_seeds DIR
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

#include "grid_codec.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_body_codec_seeds DIR\n";
    return 2;
  }
  const auto& codec = bodyspace::fuzz::grid_codec();
  int written = 0;
  for (double amplitude : {0.0, 0.003, 0.05})
    for (double max_error : {1e-4, 1e-3})
      for (int speed : {0, 10}) {
        bodyspace::mesh::Points p = codec.reference();
        for (int i = 0; i < p.rows(); ++i) p(i, 2) = amplitude * std::sin(40 * p(i, 0)) * std::cos(30 * p(i, 1));
        bodyspace::store::CodecOptions options;
        options.max_error_m = max_error;
        options.speed = speed;
        const auto encoded = codec.encode(p, options);
        const std::string path = std::string(argv[1]) + "/grid_" + std::to_string(written++) + ".blob";
        std::ofstream(path, std::ios::binary) << encoded.bytes;
      }
  std::cout << written << " seeds written to " << argv[1] << "\n";
}
