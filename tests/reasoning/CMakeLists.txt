# cpp-httplib (fake VLM server in tests): Debian ships it compiled with OpenSSL, zlib and brotli
# support, and the header's class layout depends on those defines, so take them from its
# pkg-config file rather than including the header bare.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

airhunt_test(NAME reasoning_vlm_types SOURCES vlm_types_test.cpp DEPS airhunt::reasoning)
airhunt_test(NAME reasoning_prompt_template SOURCES prompt_template_test.cpp DEPS airhunt::reasoning)
airhunt_test(NAME reasoning_answer_parser SOURCES answer_parser_test.cpp DEPS airhunt::reasoning)
airhunt_test(NAME reasoning_image_codec SOURCES image_codec_test.cpp DEPS airhunt::reasoning)
airhunt_test(NAME reasoning_openai_client SOURCES openai_client_test.cpp tsan_suppressions.cpp DEPS airhunt::reasoning PkgConfig::CPPHTTPLIB)
airhunt_test(NAME reasoning_dispatcher SOURCES dispatcher_test.cpp DEPS airhunt::reasoning)
# Tests with worker threads: labelled concurrency so `make test-tsan` runs them under ThreadSanitizer.
airhunt_test(NAME reasoning_dispatcher_concurrency SOURCES dispatcher_concurrency_test.cpp DEPS airhunt::reasoning
  LABELS unit concurrency)
airhunt_test(NAME reasoning_dispatcher_http SOURCES dispatcher_http_test.cpp tsan_suppressions.cpp DEPS airhunt::reasoning PkgConfig::CPPHTTPLIB
  LABELS concurrency)
# Hostile loopback endpoints (issue 23): every fault comes back as an answer of its kind, and
# failed queries back off. Labelled concurrency: `make test-tsan` runs it under ThreadSanitizer.
airhunt_test(NAME reasoning_hostile_endpoint SOURCES hostile_endpoint_test.cpp tsan_suppressions.cpp
  DEPS airhunt::reasoning PkgConfig::CPPHTTPLIB LABELS concurrency)
