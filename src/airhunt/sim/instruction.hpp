#pragma once
/// @file
/// Language instructions for simulated episodes: GenerateInstruction writes one for a target
/// object from its colour, type and surroundings ("the white boat on the canal", "a black trash
/// bin on the roadside"); ParseInstruction reads such text back into the target category, its
/// attributes and the surrounding surface classes, using the catalogue's vocabulary.

#include <string>
#include <string_view>
#include <vector>

#include "airhunt/core/rng.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"
#include "airhunt/world/semantic.hpp"

namespace airhunt::sim {

/// Text for finding `target` in `scene`: its colour, its type when it has one, the surface it
/// stands on, and sometimes a nearby object of another category. Deterministic for the rng state.
[[nodiscard]] std::string GenerateInstruction(const world::Scene& scene, const world::SceneObject& target, Rng& rng);

/// What an instruction asks for.
struct ParsedInstruction {
  int category = -1;            ///< catalogue index of the target (the first category named)
  std::string category_name;    ///< its catalogue name ("trash_bin")
  std::string colour;           ///< colour attribute of the target, "" when none is given
  std::string type;             ///< type attribute ("sedan"), "" when none is given
  std::vector<world::SurfaceClass> surroundings;  ///< surfaces named ("on the beach"), in order
  std::vector<std::string> nearby_categories;     ///< other categories named ("near a bench")
};

/// kInvalidArgument quoting the text when no catalogue category is named in it.
[[nodiscard]] Result<ParsedInstruction> ParseInstruction(std::string_view text);

}  // namespace airhunt::sim
