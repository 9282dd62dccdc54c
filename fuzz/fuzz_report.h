#pragma once
// How a fuzzer reports an exception that is not an InputError: print it and abort, which
// libFuzzer records as a crash (and saves the input that caused it). With the environment
// variable ADAPTRACE_FUZZ_VERBOSE set, each input's outcome is printed too (to see why the
// seeds are accepted or rejected: run a target on files, e.g. fuzz_mesh_obj -runs=0 DIR).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_targets.h"

namespace adaptrace::fuzz {

// `body(std::string* rejection)` returns an Outcome (fuzz_targets.h).
template <typename Body>
int RunReportingExceptions(Body body) {
  static const bool verbose = std::getenv("ADAPTRACE_FUZZ_VERBOSE") != nullptr;
  try {
    std::string rejection;
    const Outcome outcome = body(verbose ? &rejection : nullptr);
    if (verbose) {
      std::fprintf(stderr, "==fuzz== %s\n",
                   outcome == Outcome::kAccepted ? "accepted" : ("rejected: " + rejection).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "==fuzz== uncaught %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "==fuzz== uncaught exception of a type not derived from std::exception\n");
    std::abort();
  }
  return 0;
}

}  // namespace adaptrace::fuzz
