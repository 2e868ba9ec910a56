// SPDX-License-Identifier: Apache-2.0
#include "sim/window_viewer.hpp"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sim/logged_state.hpp"
#include "sim/offscreen_renderer.hpp"

namespace hfpc::sim {

using Clock = std::chrono::steady_clock;

struct WindowViewer::Impl {
  const SimulatedRobot& robot;
  GLFWwindow* window = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool paused = false;
  bool step_requested = false;
  bool contacts = true;
  bool closed = false;
  // Mouse: which button is down and where the cursor was.
  bool left = false, right = false;
  double cursor_x = 0.0, cursor_y = 0.0;
  Clock::time_point wall_start = Clock::now();
  double sim_start_s = -1.0;
  Clock::time_point last_draw = Clock::time_point::min();
  std::string titles, values;

  explicit Impl(const SimulatedRobot& r) : robot(r) {}

  void draw() {
    const Vector3 palm = palm_position_world_m(robot);
    for (int k = 0; k < 3; ++k) camera.lookat[k] = palm[k];
    option.flags[mjVIS_CONTACTFORCE] = contacts ? 1 : 0;
    option.flags[mjVIS_CONTACTPOINT] = contacts ? 1 : 0;
    option.flags[mjVIS_TRANSPARENT] = contacts ? 1 : 0;
    mjv_updateScene(robot.mj_model(), robot.mj_data(), &option, nullptr, &camera, mjCAT_ALL, &scene);
    mjrRect viewport = {0, 0, 0, 0};
    glfwGetFramebufferSize(window, &viewport.width, &viewport.height);
    mjr_render(viewport, &scene, &context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, titles.c_str(), values.c_str(), &context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport,
                paused ? "PAUSED: space resumes, N steps one cycle" : "space pauses, C contacts, Esc quits", nullptr,
                &context);
  }
  void present() {
    draw();
    glfwSwapBuffers(window);
    last_draw = Clock::now();
  }
};

namespace {

WindowViewer::Impl& impl_of(GLFWwindow* window) {
  return *static_cast<WindowViewer::Impl*>(glfwGetWindowUserPointer(window));
}

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  WindowViewer::Impl& v = impl_of(window);
  if (key == GLFW_KEY_SPACE && action == GLFW_PRESS) v.paused = !v.paused;
  if ((key == GLFW_KEY_N || key == GLFW_KEY_RIGHT) && v.paused) v.step_requested = true;
  if (key == GLFW_KEY_C && action == GLFW_PRESS) v.contacts = !v.contacts;
  if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

void on_button(GLFWwindow* window, int button, int action, int) {
  WindowViewer::Impl& v = impl_of(window);
  if (button == GLFW_MOUSE_BUTTON_LEFT) v.left = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) v.right = action == GLFW_PRESS;
  glfwGetCursorPos(window, &v.cursor_x, &v.cursor_y);
}

void on_cursor(GLFWwindow* window, double x, double y) {
  WindowViewer::Impl& v = impl_of(window);
  const double dx = x - v.cursor_x, dy = y - v.cursor_y;
  v.cursor_x = x;
  v.cursor_y = y;
  if (!v.left && !v.right) return;
  int height = 1;
  glfwGetWindowSize(window, nullptr, &height);
  const int action = v.left ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V;
  mjv_moveCamera(v.robot.mj_model(), action, dx / height, dy / height, &v.scene, &v.camera);
}

void on_scroll(GLFWwindow* window, double, double dy) {
  WindowViewer::Impl& v = impl_of(window);
  mjv_moveCamera(v.robot.mj_model(), mjMOUSE_ZOOM, 0.0, -0.05 * dy, &v.scene, &v.camera);
}

}  // namespace

WindowViewer::WindowViewer(const SimulatedRobot& robot, const std::string& title, int width, int height)
    : impl_(std::make_unique<Impl>(robot)) {
  if (!glfwInit()) throw std::runtime_error("sim::WindowViewer: GLFW cannot start (no display? DISPLAY unset)");
  glfwWindowHint(GLFW_SAMPLES, 4);
  Impl& v = *impl_;
  v.window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (v.window == nullptr) {
    glfwTerminate();
    throw std::runtime_error("sim::WindowViewer: cannot open a window with an OpenGL context");
  }
  glfwMakeContextCurrent(v.window);
  glfwSwapInterval(0);
  glfwSetWindowUserPointer(v.window, &v);
  glfwSetKeyCallback(v.window, on_key);
  glfwSetMouseButtonCallback(v.window, on_button);
  glfwSetCursorPosCallback(v.window, on_cursor);
  glfwSetScrollCallback(v.window, on_scroll);
  mjv_defaultScene(&v.scene);
  mjv_defaultCamera(&v.camera);
  mjv_defaultOption(&v.option);
  mjr_defaultContext(&v.context);
  mjv_makeScene(robot.mj_model(), &v.scene, 2000);
  mjr_makeContext(robot.mj_model(), &v.context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_WINDOW, &v.context);
  v.camera.type = mjCAMERA_FREE;
  v.camera.distance = 0.9;
  v.camera.azimuth = 35.0;
  v.camera.elevation = -28.0;
}

WindowViewer::~WindowViewer() {
  Impl& v = *impl_;
  mjr_freeContext(&v.context);
  mjv_freeScene(&v.scene);
  if (v.window != nullptr) glfwDestroyWindow(v.window);
  glfwTerminate();
}

bool WindowViewer::closed() const { return impl_->closed; }

bool WindowViewer::after_cycle(double t_s, const std::string& text_titles, const std::string& text_values) {
  Impl& v = *impl_;
  if (v.closed) return false;
  v.titles = text_titles;
  v.values = text_values;
  if (v.sim_start_s < 0.0) v.sim_start_s = t_s;
  // Real time: the simulation waits for the wall clock (after a pause, the wall clock starts again from here).
  const auto due =
      v.wall_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s - v.sim_start_s));
  if (due > Clock::now()) std::this_thread::sleep_until(due);
  constexpr auto kFramePeriod = std::chrono::milliseconds(16);
  if (Clock::now() - v.last_draw >= kFramePeriod) {
    v.present();
    glfwPollEvents();
  }
  v.step_requested = false;
  bool waited = false;
  while (v.paused && !v.step_requested && !glfwWindowShouldClose(v.window)) {
    v.present();
    glfwWaitEventsTimeout(0.05);
    waited = true;
  }
  if (waited) {  // real time again from here; a single step is drawn at the next call
    v.wall_start = Clock::now();
    v.sim_start_s = t_s;
    v.last_draw = Clock::time_point::min();
  }
  if (glfwWindowShouldClose(v.window)) v.closed = true;
  return !v.closed;
}

void WindowViewer::screenshot(const std::filesystem::path& png) {
  Impl& v = *impl_;
  v.draw();
  mjrRect viewport = {0, 0, 0, 0};
  glfwGetFramebufferSize(v.window, &viewport.width, &viewport.height);
  RgbImage image;
  image.width = viewport.width;
  image.height = viewport.height;
  const std::size_t row = static_cast<std::size_t>(viewport.width) * 3;
  std::vector<unsigned char> bottom_up(row * static_cast<std::size_t>(viewport.height));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &v.context);
  image.rgb.resize(bottom_up.size());
  for (int y = 0; y < viewport.height; ++y)
    std::copy_n(bottom_up.data() + static_cast<std::size_t>(viewport.height - 1 - y) * row, row,
                image.rgb.data() + static_cast<std::size_t>(y) * row);
  write_png(png, image);
  glfwSwapBuffers(v.window);
}

}  // namespace hfpc::sim
