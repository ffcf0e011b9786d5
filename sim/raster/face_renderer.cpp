#include "mien/sim/face_renderer.hpp"

#include "mien/sim/muscles.hpp"

namespace mien::sim {

FaceRenderer::FaceRenderer(int width, int height, Lighting lighting)
    : mesh_(build_face_mesh()), deformer_(mesh_, default_muscles()), raster_(width, height, Camera{}, lighting) {}

const Image& FaceRenderer::render(const Params& params) {
  deformer_.pose(params, posed_);  // the rasterizer computes the normals it needs
  return raster_.render(mesh_, posed_);
}

}  // namespace mien::sim
