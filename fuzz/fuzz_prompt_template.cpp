// Prompt template files (data/prompts/*.txt, `--prompts DIR`): parse, then render.
#include "airhunt/reasoning/prompt_template.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using airhunt::reasoning::PromptTemplate;
  const airhunt::Result<PromptTemplate> t = PromptTemplate::Parse(
      airhunt::fuzz::AsString(data, size), "fuzz.txt", {"instruction", "num_images", "candidates"}, {"instruction"});
  if (t.ok()) {
    (void)t->Render({{"instruction", "the red tent"}, {"num_images", "2"}, {"candidates", "Image 1: object 3"}});
  }
  return 0;
}
