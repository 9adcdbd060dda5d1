#include "actors/renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "actors/mujoco_errors.h"

namespace clrvis {

struct Renderer::Impl {
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> window;  // the OSMesa default framebuffer (RGBA)
  mjModel* model = nullptr;           // a copy with offscreen size and quality set for speed
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  mjvCamera camera;
  std::vector<unsigned char> flipped;  // bottom-up rows as OpenGL reads them
  bool scene_made = false, context_made = false;

  ~Impl() {
    if (osmesa != nullptr) {
      OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, 1, 1);
    }
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (model != nullptr) mj_deleteModel(model);
    if (osmesa != nullptr) OSMesaDestroyContext(osmesa);
  }

  bool MakeCurrent(int width, int height) {
    return OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, width, height) == GL_TRUE;
  }
};

Renderer::Renderer(std::unique_ptr<Impl> impl, int width, int height)
    : impl_(std::move(impl)), width_(width), height_(height) {}

Renderer::~Renderer() = default;

StatusOr<std::unique_ptr<Renderer>> Renderer::Create(const mjModel* model, int width, int height,
                                                     const std::string& camera) {
  InstallMujocoHandlers();
  if (width < 1 || height < 1 || width > 4096 || height > 4096) {
    return InvalidArgument("render size " + std::to_string(width) + "x" + std::to_string(height) +
                           " is outside 1..4096");
  }
  const int camera_id = mj_name2id(model, mjOBJ_CAMERA, camera.c_str());
  if (camera_id < 0) return InvalidArgument("model has no camera named '" + camera + "'");
  // llvmpipe on the calling thread unless the user chose otherwise (see header)
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);

  auto impl = std::make_unique<Impl>();
  impl->osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl->osmesa == nullptr) return Internal("OSMesaCreateContextExt failed");
  impl->window.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!impl->MakeCurrent(width, height)) return Internal("OSMesaMakeCurrent failed");

  Status status = GuardMujoco("creating the renderer", [&]() -> Status {
    impl->model = mj_copyModel(nullptr, model);
    impl->model->vis.global.offwidth = width;
    impl->model->vis.global.offheight = height;
    impl->model->vis.quality.offsamples = 0;  // no MSAA
    impl->model->vis.quality.shadowsize = 0;
    mjv_defaultScene(&impl->scene);
    mjv_makeScene(impl->model, &impl->scene, 1000);
    impl->scene_made = true;
    for (int flag : {mjRND_SHADOW, mjRND_REFLECTION, mjRND_SKYBOX, mjRND_FOG}) {
      impl->scene.flags[flag] = 0;
    }
    mjr_defaultContext(&impl->context);
    mjr_makeContext(impl->model, &impl->context, mjFONTSCALE_50);
    impl->context_made = true;
    if (!impl->context.offFBO) {
      return Internal("MuJoCo could not make an offscreen framebuffer in the OSMesa context");
    }
    mjr_setBuffer(mjFB_OFFSCREEN, &impl->context);
    mjv_defaultOption(&impl->option);
    mjv_defaultCamera(&impl->camera);
    impl->camera.type = mjCAMERA_FIXED;
    impl->camera.fixedcamid = camera_id;
    return Status::Ok();
  });
  if (!status.ok()) return status;
  impl->flipped.resize(static_cast<size_t>(width) * height * 3);
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl), width, height));
}

Status Renderer::Render(mjData* data, Image* out) {
  Impl& r = *impl_;
  if (OSMesaGetCurrentContext() != r.osmesa && !r.MakeCurrent(width_, height_)) {
    return Internal("OSMesaMakeCurrent failed");
  }
  Status status = GuardMujoco("rendering", [&]() -> Status {
    const mjrRect viewport = {0, 0, width_, height_};
    mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
    // mj_step leaves positions one substep behind qpos: draw the state itself
    mj_kinematics(r.model, data);
    mj_comPos(r.model, data);
    mj_camlight(r.model, data);
    mjv_updateScene(r.model, data, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
    mjr_render(viewport, &r.scene, &r.context);
    mjr_readPixels(r.flipped.data(), nullptr, viewport, &r.context);
    return Status::Ok();
  });
  if (!status.ok()) return status;
  out->width = width_;
  out->height = height_;
  out->rgb.resize(r.flipped.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(out->rgb.data() + y * row, r.flipped.data() + (height_ - 1 - y) * row, row);
  }
  return Status::Ok();
}

}  // namespace clrvis
