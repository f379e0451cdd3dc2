#pragma once
// What a fuzz target calls when an input broke a property: print why and abort, so libFuzzer
// saves the input and the replay test fails naming it.
#include <cstdio>
#include <cstdlib>

#define SWARMNAV_FUZZ_CHECK(cond, what)                                                                  \
  do {                                                                                                   \
    if (!(cond)) {                                                                                       \
      std::fprintf(stderr, "fuzz property broken at %s:%d: %s (%s)\n", __FILE__, __LINE__, what, #cond); \
      std::abort();                                                                                      \
    }                                                                                                    \
  } while (0)
