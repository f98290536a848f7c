#pragma once
// Small builders of VLM requests shared by the reasoning tests.

#include <string>

#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning::testing {

inline std::string PromptDir() { return std::string(AIRHUNT_SOURCE_DIR) + "/data/prompts"; }

// A w x h image whose pixel (x, y) is (x, y, x + y) mod 256, so images are not uniform.
inline Image MakeImage(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>(x % 256);
      p[1] = static_cast<std::uint8_t>(y % 256);
      p[2] = static_cast<std::uint8_t>((x + y) % 256);
    }
  }
  return img;
}

inline Task0Request MakeTask0(int k = 3) { return Task0Request{"find the tent on the beach", k}; }

inline Task1Request MakeTask1(int n, int w = 8, int h = 6) {
  Task1Request r;
  r.instruction = "find the tent on the beach";
  for (int i = 0; i < n; ++i) r.keyframes.push_back(Keyframe{static_cast<std::uint64_t>(100 + i), 1.0 * i, MakeImage(w, h)});
  return r;
}

// Two keyframes: image 1 holds objects 3 (bench) and 5 (tent), image 2 holds object 9 (tent).
inline Task2Request MakeTask2() {
  Task2Request r;
  r.instruction = "find the red tent on the beach";
  TaskKeyframe a;
  a.keyframe = Keyframe{7, 2.0, MakeImage(16, 12)};
  a.candidates.push_back(CandidateObject{3, "bench", PixelBox{1, 1, 5, 6}, 0.4});
  a.candidates.push_back(CandidateObject{5, "tent", PixelBox{6, 2, 15, 11}, 0.8});
  TaskKeyframe b;
  b.keyframe = Keyframe{8, 3.0, MakeImage(16, 12)};
  b.candidates.push_back(CandidateObject{9, "tent", PixelBox{0, 0, 16, 12}, 0.55});
  r.keyframes = {a, b};
  return r;
}

}  // namespace airhunt::reasoning::testing
