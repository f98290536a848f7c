// ThreadSanitizer suppressions for the test executables that run the cpp-httplib fake server.
// Debian's libcpp-httplib.so is compiled without -fsanitize=thread, so TSan cannot see the
// synchronisation inside its server thread pool and reports races between its own worker
// threads (both stacks entirely inside the library). Only frames in that library are
// suppressed; the client, the dispatcher and the test code stay fully checked. Linked only into
// the tests that need it; harmless without TSan (nothing calls it).
extern "C" const char* __tsan_default_suppressions();
extern "C" const char* __tsan_default_suppressions() {
  return "race:libcpp-httplib.so\n"
         "called_from_lib:libcpp-httplib.so\n";
}
