// A VLM's reply text (the answer parser) against one request of each task.
#include "airhunt/reasoning/answer_parser.hpp"
#include "fuzz_input.hpp"

namespace {

airhunt::reasoning::Image TinyImage() {
  airhunt::reasoning::Image img;
  img.width = 4;
  img.height = 4;
  img.rgb.assign(4 * 4 * 3, 128);
  return img;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace airhunt::reasoning;
  static const Task0Request task0{"find the red tent on the beach", 3};
  static const Task1Request task1 = [] {
    Task1Request r;
    r.instruction = "find the red tent";
    for (int i = 0; i < 3; ++i) r.keyframes.push_back(Keyframe{static_cast<std::uint64_t>(10 + i), 1.0 * i, TinyImage()});
    return r;
  }();
  static const Task2Request task2 = [] {
    Task2Request r;
    r.instruction = "find the red tent";
    TaskKeyframe a;
    a.keyframe = Keyframe{7, 2.0, TinyImage()};
    a.candidates.push_back(CandidateObject{3, "bench", PixelBox{0, 0, 2, 2}, 0.4});
    a.candidates.push_back(CandidateObject{5, "tent", PixelBox{1, 1, 4, 4}, 0.8});
    TaskKeyframe b;
    b.keyframe = Keyframe{8, 3.0, TinyImage()};
    b.candidates.push_back(CandidateObject{9, "tent", PixelBox{0, 0, 4, 4}, 0.55});
    r.keyframes = {a, b};
    return r;
  }();
  const std::string text = airhunt::fuzz::AsString(data, size);
  (void)ParseAnswer(text, task0);
  (void)ParseAnswer(text, task1);
  (void)ParseAnswer(text, task2);
  return 0;
}
