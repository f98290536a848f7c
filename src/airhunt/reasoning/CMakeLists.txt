# Reasoning pathway: VLM task types, prompts, answer parsing, the OpenAI-compatible client and the
# asynchronous dispatcher. Depends on core only (never on the simulator or the maps).
find_package(CURL REQUIRED)

airhunt_module(NAME reasoning
  SOURCES vlm_types.cpp prompt_template.cpp answer_parser.cpp image_codec.cpp openai_client.cpp dispatcher.cpp
  DEPS airhunt::core nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_LIBS CURL::libcurl)
