// Catalogue files (data/bearings, data/materials, data/lubricants): the values a scene
// leaves to a named bearing, material or lubricant. with_catalogue_values() copies each such
// value into the scene, so that what runs reads only the scene and the scene written beside
// the results (scene.toml) holds every value: it re-runs without data/ (docs/output.md).
#pragma once

#include "scene/scene.hpp"

namespace bearingsim::app {

// The scene with every catalogue key (default "catalogue" in scene_keys()) set: a key the
// scene sets wins; the others come from the named file, checked against their key's limits
// (errors name the file: "data/bearings/6208.toml: bearing.depth: must be ..."). A catalogue
// whose keys the scene sets all is not read (its file need not exist). Throws SceneError.
Scene with_catalogue_values(const Scene& scene);

}  // namespace bearingsim::app
