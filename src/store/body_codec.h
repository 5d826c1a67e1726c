// The codec for fitted bodies: positions in template topology, Draco-compressed, with the
// vertex order kept exactly.
//
// Draco's own point-cloud coder keeps the order but predicts each point only from the one
// before it in the file (47 KB a body at 0.1 mm); its edgebreaker mesh coder predicts better
// but reorders vertices, differently for different settings. So the prediction is done here,
// over the template's connectivity, and Draco entropy-codes what is left:
//  1. the body is taken as its displacement from a reference (the template's rest shape, or
//     a model's mean): a few centimetres where positions span two metres;
//  2. displacements are quantised on a uniform grid whose step is twice the allowed error;
//  3. vertices are visited in one fixed breadth-first order over the template's edges, and
//     each is predicted by the rounded mean of its two latest-visited neighbours
//     (displacement fields of bodies are smooth, so the residuals are a few grid steps);
//  4. the integer residuals are coded by Draco's symbol coder (the rANS coding its attribute
//     encoders use, tagged scheme), checksummed with CRC-32.
// Decoding runs the same traversal. Everything depends only on the template's triangles, so
// nothing per body but a 32-byte header (grid, checksum) is stored besides Draco's bytes.
//
// That layout is BSD2 (issue 17: 5.4x faster to decode, 6,400 bodies/s on one core). Blobs of the first layout, BSD1
// (all visited neighbours averaged, the residuals in a Draco point cloud), still decode; the
// header's magic says which a blob is. The fits table's codec name, 'bsd1-template', names
// the family both belong to (displacements from the template, in its vertex order).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::store {

struct CodecOptions {
  double max_error_m = 1e-4;  ///< the largest per-coordinate error allowed (0.1 mm)
  int speed = 0;              ///< Draco encoder speed 0 (smallest) .. 10 (fastest)
};

struct EncodedBody {
  std::string bytes;           ///< header + Draco's bytes
  int quantization_bits = 0;   ///< bits the grid needs over the displacements' range
  double max_error_m = 0;      ///< measured by decoding: the largest |decoded - original| coordinate
};

/// One per reference shape (and its template's triangles); encodes and decodes any number
/// of bodies, from any number of threads at once (its scratch is per thread).
class BodyCodec {
 public:
  /// \throw Error(input) when the triangles name vertices outside the reference.
  BodyCodec(const mesh::Points& reference, const mesh::Triangles& triangles);

  int vertex_count() const { return static_cast<int>(reference_.rows()); }
  const mesh::Points& reference() const { return reference_; }

  /// \throw Error(input) when a coordinate is not finite or the vertex count differs.
  /// `decoded`, when given, receives the body as it will decode (the encoder decodes it to
  /// check its error bound): what a stored measurement must be taken on.
  EncodedBody encode(const mesh::Points& positions, const CodecOptions& options = {}, mesh::Points* decoded = nullptr) const;

  /// What can be checked without decoding (header, vertex count, grid, the checksum over
  /// Draco's bytes, and for BSD1 Draco's header), for the price of a CRC: what is wrong with
  /// them, or empty. A damaged blob's bytes fail here.
  std::string damage(std::string_view bytes) const;

  /// Decodes into `out` (resized to vertex_count() x 3). `what` names the blob in errors.
  /// \throw Error(database) when the bytes are not such a body of this vertex count.
  void decode(std::string_view bytes, mesh::Points& out, const std::string& what) const;
  mesh::Points decode(std::string_view bytes, const std::string& what) const;

 private:
  mesh::Points reference_;
  std::vector<int> order_;              // visiting order
  std::vector<int> latest_;             // BSD2: per position, its two latest-visited neighbours' positions
  std::vector<int> parent_offsets_;     // BSD1: per position, all its already-visited neighbours' positions
  std::vector<int> parents_;
  std::vector<double> inverse_twice_;   // BSD1: 1 / (2c) for each count of parents c
};

}  // namespace bodyspace::store
