// The face, posed and drawn: mesh + muscles + deformer + rasterizer in one
// object, for the render/play commands, the tests and the benchmark.
#pragma once
#include "mien/sim/deform.hpp"
#include "mien/sim/face_mesh.hpp"
#include "mien/sim/image.hpp"
#include "mien/sim/rasterizer.hpp"

namespace mien::sim {

class FaceRenderer {
 public:
  FaceRenderer(int width, int height, Lighting lighting = {});
  FaceRenderer(const FaceRenderer&) = delete;
  FaceRenderer& operator=(const FaceRenderer&) = delete;

  // Poses the face with params and draws it; the image lives until the next call.
  const Image& render(const Params& params);

  const FaceMesh& mesh() const { return mesh_; }
  const FaceDeformer& deformer() const { return deformer_; }
  const Rasterizer& rasterizer() const { return raster_; }
  const DeformedFace& posed() const { return posed_; }

 private:
  FaceMesh mesh_;
  FaceDeformer deformer_;
  Rasterizer raster_;
  DeformedFace posed_;
};

}  // namespace mien::sim
