// SPDX-License-Identifier: Apache-2.0
#include "sim/offscreen_renderer.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>
#include <png.h>

namespace hfpc::sim {

struct OffscreenRenderer::Impl {
  mjModel* model = nullptr;  ///< a copy, its force arrows scaled
  int width = 0;
  int height = 0;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;
  std::vector<unsigned char> bottom_up;  ///< mjr_readPixels' rows, bottom first
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
};

OffscreenRenderer::OffscreenRenderer(const mjModel_* model, int width, int height, double force_arrow_m_per_N)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  if (width <= 0 || height <= 0 || width > model->vis.global.offwidth || height > model->vis.global.offheight)
    throw std::runtime_error("sim::OffscreenRenderer: size " + std::to_string(width) + "x" + std::to_string(height) +
                             " must be positive and within the model's offscreen buffer " +
                             std::to_string(model->vis.global.offwidth) + "x" +
                             std::to_string(model->vis.global.offheight));
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.gl) throw std::runtime_error("sim::OffscreenRenderer: OSMesaCreateContextExt failed");
  r.model = mj_copyModel(nullptr, model);
  // MuJoCo draws a contact force f as an arrow of length vis.map.force * f / stat.meanmass.
  r.model->vis.map.force = static_cast<float>(force_arrow_m_per_N * r.model->stat.meanmass);
  r.model->vis.scale.forcewidth = 0.05f;
  r.gl_buffer.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (!OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(r.gl);
    mj_deleteModel(r.model);
    throw std::runtime_error("sim::OffscreenRenderer: OSMesaMakeCurrent failed");
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(r.model, &r.scene, 2000);
  mjr_makeContext(r.model, &r.context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
}

OffscreenRenderer::~OffscreenRenderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
  OSMesaDestroyContext(impl_->gl);
  mj_deleteModel(impl_->model);
}

RgbImage OffscreenRenderer::render(mjData_* data, const std::string& camera_name) {
  Impl& r = *impl_;
  const int cam = mj_name2id(r.model, mjOBJ_CAMERA, camera_name.c_str());
  if (cam < 0) throw std::runtime_error("sim::OffscreenRenderer: the model has no camera '" + camera_name + "'");
  r.camera.type = mjCAMERA_FIXED;
  r.camera.fixedcamid = cam;
  RgbImage image;
  draw_and_read(data, RenderOptions{}, image);
  return image;
}

void OffscreenRenderer::render(mjData_* data, const LookAtCamera& camera, const RenderOptions& options,
                               RgbImage& image) {
  Impl& r = *impl_;
  r.camera.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) r.camera.lookat[k] = camera.lookat_m[static_cast<std::size_t>(k)];
  r.camera.distance = camera.distance_m;
  r.camera.azimuth = camera.azimuth_deg;
  r.camera.elevation = camera.elevation_deg;
  draw_and_read(data, options, image);
}

void OffscreenRenderer::draw_and_read(mjData_* data, const RenderOptions& options, RgbImage& image) {
  Impl& r = *impl_;
  OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, r.width, r.height);
  r.option.flags[mjVIS_CONTACTFORCE] = options.contact_forces ? 1 : 0;
  // The dynamic bodies half transparent, so that the arrows between the palm and the object show.
  r.option.flags[mjVIS_TRANSPARENT] = options.contact_forces ? 1 : 0;
  mjv_updateScene(r.model, data, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  const mjrRect viewport = {0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.context);
  for (const OverlayText& text : options.overlays) {
    constexpr int kGrid[] = {mjGRID_TOPLEFT, mjGRID_TOPRIGHT, mjGRID_BOTTOMLEFT, mjGRID_BOTTOMRIGHT};
    mjr_overlay(mjFONT_NORMAL, kGrid[static_cast<int>(text.corner)], viewport, text.titles.c_str(), text.values.c_str(),
                &r.context);
  }
  image.width = r.width;
  image.height = r.height;
  const std::size_t row = static_cast<std::size_t>(r.width) * 3;
  r.bottom_up.resize(row * static_cast<std::size_t>(r.height));
  mjr_readPixels(r.bottom_up.data(), nullptr, viewport, &r.context);
  image.rgb.resize(r.bottom_up.size());
  for (int y = 0; y < r.height; ++y)
    std::copy_n(r.bottom_up.data() + static_cast<std::size_t>(r.height - 1 - y) * row, row,
                image.rgb.data() + static_cast<std::size_t>(y) * row);
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw std::runtime_error("sim::write_png: cannot open '" + path.string() + "' for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    throw std::runtime_error("sim::write_png: libpng failed writing '" + path.string() + "'");
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.rgb.data() + static_cast<std::size_t>(y) * row));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

}  // namespace hfpc::sim
