// Uses an installed QuadSAG: message types, the bus library and the robot model.
#include <cstdio>
#include <string>

#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/validate.hpp"
#include "quadsag/model/robot_model.hpp"

int main(int argc, char** argv) {
  std::string why;
  const bool valid = quadsag::bus::Validate(quadsag::bus::samples::RobotState(), &why);
  quadsag::model::RobotDescription desc;
  const bool loaded = argc > 1 && quadsag::model::LoadRobotDescription(argv[1], &desc, &why);
  if (!valid || !loaded) {
    std::fprintf(stderr, "consumer: %s\n", why.c_str());
    return 1;
  }
  const quadsag::model::RobotModel robot(desc);
  std::printf("consumer: robot mass %.2f kg\n", robot.total_mass());
  return 0;
}
