// SPDX-License-Identifier: Apache-2.0
#pragma once
// An interactive MuJoCo window (GLFW) on a simulated world, for `hfpc view`: the world drawn from a camera that
// follows the palm (left drag turns it, right drag lifts it, scroll zooms), the run paced to real time; space
// pauses and resumes, N or the right arrow steps one control cycle while paused, C shows or hides the contacts
// (points and force arrows), Esc or closing the window ends it. Built only when GLFW is found (HFPC_BUILD_VIEWER).
// Configuration-time tool: it allocates and blocks; never part of the control loop's computation.
#include <filesystem>
#include <memory>
#include <string>

#include "sim/simulated_robot.hpp"

namespace hfpc::sim {

class WindowViewer {
 public:
  /// Opens the window; std::runtime_error when there is no display or no GL context.
  WindowViewer(const SimulatedRobot& robot, const std::string& title, int width = 1280, int height = 720);
  ~WindowViewer();
  WindowViewer(const WindowViewer&) = delete;
  WindowViewer& operator=(const WindowViewer&) = delete;

  /// After a control cycle at simulated time t_s: waits until the wall clock has caught up (real time), draws a
  /// frame when one is due (60 per second of wall time), handles the keys, and while paused draws and waits here
  /// until the run resumes or steps. text_titles / text_values: the overlay's two columns. Returns false once the
  /// window is closed (and from then on draws nothing).
  bool after_cycle(double t_s, const std::string& text_titles, const std::string& text_values);
  /// Draws the present state and writes it as a PNG (std::runtime_error naming the file).
  void screenshot(const std::filesystem::path& png);
  bool closed() const;

  struct Impl;  ///< the window's state, reached from GLFW's callbacks (window_viewer.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hfpc::sim
