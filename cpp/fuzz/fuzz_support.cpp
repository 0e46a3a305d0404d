#include <cstdio>
#include <cstdlib>

#include "fuzz_input.hpp"

namespace memnav::fuzz {

void violated(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

}  // namespace memnav::fuzz
