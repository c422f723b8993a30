#pragma once

namespace dpsim {

// The Box2D version the simulator was built against, as "major.minor.revision".
const char* Box2dVersion();

}  // namespace dpsim
