#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "app/model_check.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hfpc: hybrid force/position control of a KUKA LWR4+ (simulated in MuJoCo)"};
  app.require_subcommand(1);
  std::string urdf_path = HFPC_DEFAULT_URDF;
  CLI::App* model_check = app.add_subcommand("model-check", "Print the robot's frames, masses and mass matrix");
  model_check->add_option("--urdf", urdf_path, "Robot description")->capture_default_str()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    if (model_check->parsed()) return hfpc::app::run_model_check(urdf_path, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
