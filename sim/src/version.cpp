#include "dpsim/version.hpp"

#include <box2d/box2d.h>

#include <string>

namespace dpsim {

const char* Box2dVersion() {
  static const std::string version = std::to_string(b2_version.major) + "." +
                                     std::to_string(b2_version.minor) + "." +
                                     std::to_string(b2_version.revision);
  return version.c_str();
}

}  // namespace dpsim
