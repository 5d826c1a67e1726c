// The fitted-body codec of issue 5: bytes per 13380-vertex body and the maximum error,
// displacement from the template against absolute positions, and decoding speed on one
// core (target: <= 25 KB at <= 0.1 mm, >= 1000 bodies/s).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "body/data_dir.h"
#include "body/population.h"
#include "store/body_codec.h"

using namespace bodyspace;

int main() {
  body::MakeHuman model(body::find_makehuman_data());
  const mesh::Points& tmpl = model.body_template().mesh.positions;
  const mesh::Points zero = mesh::Points::Zero(tmpl.rows(), 3);
  body::PopulationOptions po;
  po.seed = 11;
  std::vector<mesh::Points> bodies;
  for (int i = 0; i < 40; ++i) {
    body::Person p = body::draw_person(po, i);
    bodies.push_back(body::realise_person(model, p));
  }
  for (const auto& [name, ref] : {std::pair<const char*, const mesh::Points*>{"absolute positions", &zero},
                                   {"displacement from the template", &tmpl}}) {
    const store::BodyCodec codec(*ref, model.body_template().mesh.triangles);
    double bytes = 0, worst = 0;
    int bits_lo = 99, bits_hi = 0;
    std::vector<store::EncodedBody> enc;
    for (const auto& b : bodies) {
      enc.push_back(codec.encode(b));
      bytes += static_cast<double>(enc.back().bytes.size());
      worst = std::max(worst, enc.back().max_error_m);
      bits_lo = std::min(bits_lo, enc.back().quantization_bits);
      bits_hi = std::max(bits_hi, enc.back().quantization_bits);
    }
    mesh::Points out;
    const auto t0 = std::chrono::steady_clock::now();
    int decoded = 0;
    for (int rep = 0; rep < 25; ++rep)
      for (const auto& e : enc) {
        codec.decode(e.bytes, out, "bench");
        ++decoded;
      }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-32s %6.1f KB a body, max error %.3f mm, %d-%d bits, decode %.0f bodies/s (one core)\n", name,
                bytes / static_cast<double>(bodies.size()) / 1024, 1000 * worst, bits_lo, bits_hi, decoded / s);
  }
  return 0;
}
