#include "common/env/render/offscreen_renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/env/mujoco_env.h"

namespace lcerl::env {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjModel* model = nullptr;  // a copy, with the offscreen buffer sized for this renderer
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext gl;
  int width = 0, height = 0;
  std::vector<uint8_t> bottom_up;  // what glReadPixels gives

  // The display is not terminated: EGL shares one per process, and another renderer may still use it.
  ~Impl() {
    if (context != EGL_NO_CONTEXT) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
    if (model != nullptr) {
      mjr_freeContext(&gl);  // this renderer's GL objects, in its own context
      mjv_freeScene(&scene);
      mj_deleteModel(model);
    }
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
  }
};

namespace {

// An OpenGL (not ES) context on Mesa's surfaceless platform: no X server, no window, no GPU. MuJoCo draws into
// its own framebuffer object, so the context needs no surface.
Status MakeContext(EGLDisplay* display, EGLContext* context) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr)
    return Status::Unavailable("EGL has no eglGetPlatformDisplayEXT (install Mesa's EGL: libegl-mesa0)");
  *display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (*display == EGL_NO_DISPLAY || !eglInitialize(*display, &major, &minor))
    return Status::Unavailable("cannot open Mesa's surfaceless EGL display (install libegl-mesa0 and "
                               "libgl1-mesa-dri)");
  const EGLint attributes[] = {EGL_RED_SIZE,        8, EGL_GREEN_SIZE,   8,
                               EGL_BLUE_SIZE,       8, EGL_DEPTH_SIZE,   24,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,    EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(*display, attributes, &config, 1, &configs) || configs < 1)
    return Status::Unavailable("EGL offers no 24-bit RGB OpenGL configuration with a depth buffer");
  if (!eglBindAPI(EGL_OPENGL_API)) return Status::Unavailable("EGL cannot bind the OpenGL API");
  *context = eglCreateContext(*display, config, EGL_NO_CONTEXT, nullptr);
  if (*context == EGL_NO_CONTEXT) return Status::Unavailable("EGL cannot create an OpenGL context");
  if (!eglMakeCurrent(*display, EGL_NO_SURFACE, EGL_NO_SURFACE, *context))
    return Status::Unavailable("EGL cannot make the OpenGL context current without a surface");
  return Status::OK();
}

// The shipped models' floor is one flat colour (they compile to Gymnasium's models, textures aside), so under a
// camera that follows the torso a run would look like standing still. Dark stripes across the floor every metre,
// near the torso's x, show the motion. Drawn into the scene only; the physics never sees them.
void AddFloorMarks(double torso_x, mjvScene* scene) {
  const double first = std::floor(torso_x) - 8;
  for (int k = 0; k <= 16 && scene->ngeom < scene->maxgeom; ++k) {
    const mjtNum size[3] = {0.015, 3, 0.0005};
    const mjtNum position[3] = {first + k, 0, 0.0005};
    const mjtNum orientation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const float colour[4] = {0.25f, 0.25f, 0.3f, 1};
    mjv_initGeom(&scene->geoms[scene->ngeom++], mjGEOM_BOX, size, position, orientation, colour);
  }
}

}  // namespace

StatusOr<std::unique_ptr<OffscreenRenderer>> OffscreenRenderer::Create(const Env& env, const RenderOptions& options) {
  const auto* mujoco_env = dynamic_cast<const MujocoEnv*>(&env);
  if (mujoco_env == nullptr)
    return Status::InvalidArgument(env.spec().name + " is not a physical scene: there is nothing to render");
  if (options.width < 16 || options.width > 4096 || options.height < 16 || options.height > 4096)
    return Status::InvalidArgument("render size " + std::to_string(options.width) + "x" +
                                   std::to_string(options.height) + ": width and height must be in 16..4096");
  auto impl = std::make_unique<Impl>();
  if (Status s = MakeContext(&impl->display, &impl->context); !s.ok()) return s;
  impl->width = options.width, impl->height = options.height;
  impl->model = mj_copyModel(nullptr, mujoco_env->model());
  if (impl->model == nullptr) return Status::Internal("cannot copy the model for rendering");
  impl->model->vis.global.offwidth = std::max(impl->model->vis.global.offwidth, options.width);
  impl->model->vis.global.offheight = std::max(impl->model->vis.global.offheight, options.height);
  mjv_defaultScene(&impl->scene);
  mjv_defaultCamera(&impl->camera);
  mjv_defaultOption(&impl->option);
  mjr_defaultContext(&impl->gl);
  mjv_makeScene(impl->model, &impl->scene, 2000);
  mjr_makeContext(impl->model, &impl->gl, mjFONTSCALE_150);  // a GL failure here is mju_error: the process ends
  mjr_setBuffer(mjFB_OFFSCREEN, &impl->gl);
  // From the side (looking along +y at the x-z plane the planar tasks move in), a little above, following the
  // torso; far enough that the whole body is in view.
  impl->camera.type = mjCAMERA_TRACKING;
  impl->camera.trackbodyid = impl->model->nbody > 1 ? 1 : 0;
  impl->camera.azimuth = 90;
  impl->camera.elevation = -12;
  impl->camera.distance = options.camera_distance > 0 ? options.camera_distance : 1.1 * impl->model->stat.extent;
  return std::unique_ptr<OffscreenRenderer>(new OffscreenRenderer(std::move(impl)));
}

OffscreenRenderer::OffscreenRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OffscreenRenderer::~OffscreenRenderer() = default;
int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

Status OffscreenRenderer::Render(Env& env, const std::string& text_left, const std::string& text_right,
                                 std::vector<uint8_t>* rgb) {
  auto* mujoco_env = dynamic_cast<MujocoEnv*>(&env);
  if (mujoco_env == nullptr || mujoco_env->model()->nbody != impl_->model->nbody)
    return Status::InvalidArgument("Render: not the env this renderer was made for");
  // Another renderer may have made its context current since.
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    return Status::Unavailable("EGL cannot make the renderer's OpenGL context current");
  const mjrRect viewport = {0, 0, impl_->width, impl_->height};
  mjv_updateScene(mujoco_env->model(), mujoco_env->data(), &impl_->option, nullptr, &impl_->camera, mjCAT_ALL,
                  &impl_->scene);
  AddFloorMarks(mujoco_env->data()->xpos[3 * impl_->camera.trackbodyid], &impl_->scene);
  mjr_render(viewport, &impl_->scene, &impl_->gl);
  if (!text_left.empty() || !text_right.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, text_left.c_str(), text_right.c_str(), &impl_->gl);
  const size_t row = static_cast<size_t>(impl_->width) * 3;
  impl_->bottom_up.resize(row * impl_->height);
  mjr_readPixels(impl_->bottom_up.data(), nullptr, viewport, &impl_->gl);
  rgb->resize(impl_->bottom_up.size());
  for (int y = 0; y < impl_->height; ++y)
    std::memcpy(rgb->data() + row * y, impl_->bottom_up.data() + row * (impl_->height - 1 - y), row);
  return Status::OK();
}

}  // namespace lcerl::env
