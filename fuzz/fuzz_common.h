#pragma once
// Shared by the fuzz targets: what an importer may do with bad input is throw
// its documented error (ParseError, StudyError, Cancelled). Anything else
// escaping (std::out_of_range, a json::type_error, std::bad_alloc...) is a bug:
// the harness aborts so libFuzzer records the input.
#include <cstdio>
#include <cstdlib>
#include <exception>

#define JW_FUZZ_UNEXPECTED(e)                                                   \
  do {                                                                          \
    std::fprintf(stderr, "fuzz: undocumented exception escaped: %s\n", (e));  \
    std::abort();                                                               \
  } while (0)
