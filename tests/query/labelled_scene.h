// A scene of one room holding one object per label, indexed with the default
// synonyms: enough for the question parser to resolve classes.
#pragma once

#include <initializer_list>
#include <memory>
#include <string>

#include "scene/scene.h"

namespace graft::testing {

inline scene::Scene labelled_scene(const std::string& id, std::initializer_list<const char*> labels) {
  scene::SceneBuilder built;
  built.id() = id;
  built.rooms().push_back({"room_0", "room", "", {}, {}, std::nullopt});
  for (const char* label : labels) {
    scene::ObjectNode object;
    object.id = label;
    object.label = label;
    built.objects().push_back(object);
  }
  built.vocabulary() = std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  return built.build();
}

}  // namespace graft::testing
