// The scene's key table (key_table.cpp): for scene.cpp only; the public view of it is
// scene_keys() in scene.hpp.
#pragma once

#include <vector>

#include "scene/scene.hpp"

namespace bearingsim::app {

// Every key of a scene in table order (the order of docs/keys.md and of a written scene).
std::vector<KeySpec> make_keys();

}  // namespace bearingsim::app
