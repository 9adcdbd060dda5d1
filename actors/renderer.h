// Renderer: offscreen rendering of an Env's state with OSMesa (software OpenGL, no display),
// from the env's label camera, to an RGB Image (100x100 by default, as the paper).
//
// Speed settings: no multisampling, no shadows, reflections, skybox or fog; llvmpipe renders
// on the calling thread (LP_NUM_THREADS=0 unless the environment says otherwise) since at
// 100x100 its worker threads cost more than they save. One Renderer owns one OSMesa context
// and must be used by one thread; several renderers may live on one thread (Render() makes
// its context current).
#pragma once

#include <memory>

#include "actors/env.h"
#include "core/image.h"
#include "core/status.h"

namespace clrvis {

class Renderer {
 public:
  static StatusOr<std::unique_ptr<Renderer>> Create(const mjModel* model, int width, int height,
                                                    const std::string& camera);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the state in `data` (of the model this renderer was made for) into *out. Brings
  // the positions derived from qpos up to date first (they change nothing else).
  Status Render(mjData* data, Image* out);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl, int width, int height);

  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

}  // namespace clrvis
