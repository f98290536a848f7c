#include "airhunt/sim/instruction.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include <fmt/format.h>

#include "airhunt/world/catalog.hpp"

namespace airhunt::sim {
namespace {

using world::SurfaceClass;

std::string Spaced(std::string_view snake) {
  std::string s(snake);
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// Phrases used when writing an instruction, per surface the target stands on.
std::vector<std::string_view> SurfacePhrases(SurfaceClass s) {
  switch (s) {
    case SurfaceClass::kRoad: return {"on the road", "on the roadside", "by the road"};
    case SurfaceClass::kSidewalk: return {"on the sidewalk", "on the pavement"};
    case SurfaceClass::kGrass: return {"on the grass", "in the park", "on the lawn"};
    case SurfaceClass::kGarden: return {"in the garden", "in the backyard"};
    case SurfaceClass::kBeach: return {"on the beach", "on the sand"};
    case SurfaceClass::kWater: return {"on the canal", "on the water", "on the river"};
    case SurfaceClass::kForestFloor: return {"in the forest", "in the woods"};
    case SurfaceClass::kPlaza: return {"on the plaza", "in the square"};
    case SurfaceClass::kParking: return {"in the parking lot", "in the car park"};
    case SurfaceClass::kDirtPath: return {"on the dirt path", "on the trail"};
    case SurfaceClass::kRoof: return {"on the roof", "on a rooftop"};
    case SurfaceClass::kBridgeDeck: return {"on the bridge deck"};
    default: return {};
  }
}

enum class PhraseKind { kCategory, kType, kColour, kSurface, kFiller };

struct Phrase {
  std::vector<std::string> tokens;
  PhraseKind kind;
  int category = -1;     // kCategory, kType
  std::string value;     // colour / type name
  SurfaceClass surface = SurfaceClass::kUnknown;
};

std::vector<std::string> Tokenize(std::string_view text) {
  std::vector<std::string> tokens;
  std::string current;
  for (char c : text) {
    const auto uc = static_cast<unsigned char>(c);
    if (std::isalnum(uc)) {
      current.push_back(static_cast<char>(std::tolower(uc)));
    } else if (c == '_' || c == '-') {
      // "trash_bin" and "jet-ski" read as two words, like "trash bin".
      if (!current.empty()) tokens.push_back(std::move(current));
      current.clear();
    } else {
      if (!current.empty()) tokens.push_back(std::move(current));
      current.clear();
    }
  }
  if (!current.empty()) tokens.push_back(std::move(current));
  return tokens;
}

const std::vector<Phrase>& Vocabulary() {
  static const std::vector<Phrase> vocabulary = [] {
    std::vector<Phrase> v;
    auto add = [&](std::string_view text, PhraseKind kind, int category, std::string value, SurfaceClass s) {
      v.push_back(Phrase{Tokenize(text), kind, category, std::move(value), s});
    };
    for (int c = 0; c < world::CategoryCount(); ++c) {
      const world::CategoryInfo& info = world::CategoryInfoOf(c);
      add(info.name, PhraseKind::kCategory, c, "", SurfaceClass::kUnknown);
      add(std::string(info.name) + "s", PhraseKind::kCategory, c, "", SurfaceClass::kUnknown);
      for (std::string_view t : info.types) {
        if (!t.empty()) add(t, PhraseKind::kType, c, std::string(t), SurfaceClass::kUnknown);
      }
    }
    // A few everyday names for catalogue categories.
    const std::pair<const char*, const char*> aliases[] = {
        {"trash can", "trash_bin"}, {"garbage bin", "trash_bin"}, {"bin", "trash_bin"},
        {"umbrella", "beach_umbrella"}, {"parasol", "beach_umbrella"}, {"deck chair", "beach_chair"},
        {"lounger", "beach_chair"}, {"hydrant", "fire_hydrant"}, {"swimming pool", "pool"},
        {"slide", "playground_slide"}, {"swing", "swing_set"}, {"swings", "swing_set"},
        {"grill", "barbecue_grill"}, {"barbecue", "barbecue_grill"}, {"bbq", "barbecue_grill"},
        {"air conditioner", "ac_unit"}, {"cone", "traffic_cone"}, {"bike", "bicycle"},
        {"motorbike", "motorcycle"}, {"dish", "satellite_dish"}, {"skip", "dumpster"},
        {"flower pot", "planter"}, {"ship", "boat"}, {"canoe", "kayak"}, {"jetski", "jet_ski"}};
    for (auto [alias, name] : aliases) add(alias, PhraseKind::kCategory, *world::CategoryFromName(name), "", SurfaceClass::kUnknown);
    for (const world::ColourInfo& c : world::Colours()) {
      add(c.name, PhraseKind::kColour, -1, std::string(c.name), SurfaceClass::kUnknown);
    }
    add("grey", PhraseKind::kColour, -1, "gray", SurfaceClass::kUnknown);
    const std::pair<const char*, SurfaceClass> surfaces[] = {
        {"road", SurfaceClass::kRoad}, {"roadside", SurfaceClass::kRoad}, {"street", SurfaceClass::kRoad},
        {"sidewalk", SurfaceClass::kSidewalk}, {"pavement", SurfaceClass::kSidewalk},
        {"footpath", SurfaceClass::kSidewalk}, {"grass", SurfaceClass::kGrass}, {"park", SurfaceClass::kGrass},
        {"lawn", SurfaceClass::kGrass}, {"meadow", SurfaceClass::kGrass}, {"garden", SurfaceClass::kGarden},
        {"backyard", SurfaceClass::kGarden}, {"yard", SurfaceClass::kGarden}, {"beach", SurfaceClass::kBeach},
        {"sand", SurfaceClass::kBeach}, {"shore", SurfaceClass::kBeach}, {"canal", SurfaceClass::kWater},
        {"water", SurfaceClass::kWater}, {"river", SurfaceClass::kWater}, {"lake", SurfaceClass::kWater},
        {"pond", SurfaceClass::kWater}, {"forest", SurfaceClass::kForestFloor}, {"woods", SurfaceClass::kForestFloor},
        {"plaza", SurfaceClass::kPlaza}, {"square", SurfaceClass::kPlaza}, {"parking", SurfaceClass::kParking},
        {"parking lot", SurfaceClass::kParking}, {"car park", SurfaceClass::kParking},
        {"dirt path", SurfaceClass::kDirtPath}, {"trail", SurfaceClass::kDirtPath}, {"roof", SurfaceClass::kRoof},
        {"rooftop", SurfaceClass::kRoof}, {"roofs", SurfaceClass::kRoof}, {"bridge deck", SurfaceClass::kBridgeDeck}};
    for (auto [text, s] : surfaces) add(text, PhraseKind::kSurface, -1, "", s);
    // Longest phrases first so "car park" wins over "car" and "trash bin" over "bin".
    std::stable_sort(v.begin(), v.end(), [](const Phrase& a, const Phrase& b) { return a.tokens.size() > b.tokens.size(); });
    return v;
  }();
  return vocabulary;
}

}  // namespace

std::string GenerateInstruction(const world::Scene& scene, const world::SceneObject& target, Rng& rng) {
  const world::CategoryInfo& info = world::CategoryInfoOf(target.category);
  std::string noun;
  if (!target.colour.empty()) noun += target.colour + " ";
  if (!target.type.empty()) noun += Spaced(target.type) + " ";
  noun += Spaced(info.name);
  // {0}: the indefinite article the noun takes ("an orange tent", "a white boat").
  static constexpr const char* kOpenings[] = {"the {1}", "{0} {1}", "find the {1}", "look for {0} {1}"};
  const bool vowel = !noun.empty() && std::string_view("aeiou").find(noun.front()) != std::string_view::npos;
  std::string text = fmt::format(fmt::runtime(kOpenings[rng.UniformInt(0, 3)]), vowel ? "an" : "a", noun);
  const std::vector<std::string_view> phrases = SurfacePhrases(target.surface);
  if (!phrases.empty()) {
    text += " ";
    text += phrases[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(phrases.size()) - 1))];
  }
  // Sometimes a landmark: the nearest object of another category within 15 m.
  if (rng.Bernoulli(0.4)) {
    const world::SceneObject* nearest = nullptr;
    double best = 15.0;
    for (const world::SceneObject& o : scene.objects) {
      if (o.category == target.category || o.instance_id == target.instance_id) continue;
      const double d = (o.p_W - target.p_W).head<2>().norm();
      if (d < best) {
        best = d;
        nearest = &o;
      }
    }
    if (nearest != nullptr) text += " near the " + Spaced(world::CategoryInfoOf(nearest->category).name);
  }
  return text;
}

Result<ParsedInstruction> ParseInstruction(std::string_view text) {
  const std::vector<std::string> tokens = Tokenize(text);
  const std::vector<Phrase>& vocabulary = Vocabulary();
  struct Match {
    const Phrase* phrase;
    std::size_t position;
  };
  std::vector<Match> matches;
  for (std::size_t i = 0; i < tokens.size();) {
    const Phrase* found = nullptr;
    for (const Phrase& p : vocabulary) {
      if (i + p.tokens.size() > tokens.size()) continue;
      if (std::equal(p.tokens.begin(), p.tokens.end(), tokens.begin() + static_cast<std::ptrdiff_t>(i))) {
        found = &p;
        break;
      }
    }
    if (found == nullptr) {
      ++i;
      continue;
    }
    matches.push_back(Match{found, i});
    i += found->tokens.size();
  }
  // The target is the first object named: a category, or a type word that names its category
  // ("the red sedan"); a type followed by its category ("white gondola boat") is one mention.
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::size_t target_match = kNone;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const PhraseKind kind = matches[m].phrase->kind;
    if (kind == PhraseKind::kCategory || kind == PhraseKind::kType) {
      target_match = m;
      break;
    }
  }
  if (target_match == kNone) {
    return InvalidArgument(fmt::format(
        "instruction '{}': no object category recognised (it must name one of the catalogue's categories, "
        "e.g. car, boat, tent, trash bin; `airhunt world categories` lists them)",
        text));
  }
  ParsedInstruction out;
  out.category = matches[target_match].phrase->category;
  if (matches[target_match].phrase->kind == PhraseKind::kType) {
    out.type = matches[target_match].phrase->value;
    if (target_match + 1 < matches.size() && matches[target_match + 1].phrase->kind == PhraseKind::kCategory &&
        matches[target_match + 1].phrase->category == out.category) {
      ++target_match;
    }
  }
  out.category_name = std::string(world::CategoryInfoOf(out.category).name);
  // A colour belongs to the target when it comes before it.
  for (std::size_t m = 0; m < target_match; ++m) {
    if (matches[m].phrase->kind == PhraseKind::kColour) out.colour = matches[m].phrase->value;
  }
  for (std::size_t m = target_match + 1; m < matches.size(); ++m) {
    const Phrase& p = *matches[m].phrase;
    if (p.kind == PhraseKind::kCategory) {
      const std::string name(world::CategoryInfoOf(p.category).name);
      if (p.category != out.category &&
          std::find(out.nearby_categories.begin(), out.nearby_categories.end(), name) == out.nearby_categories.end()) {
        out.nearby_categories.push_back(name);
      }
    }
  }
  for (const Match& m : matches) {
    if (m.phrase->kind == PhraseKind::kSurface &&
        std::find(out.surroundings.begin(), out.surroundings.end(), m.phrase->surface) == out.surroundings.end()) {
      out.surroundings.push_back(m.phrase->surface);
    }
  }
  return out;
}

}  // namespace airhunt::sim
