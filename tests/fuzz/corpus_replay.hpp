// Replays every file of a fuzzer's corpus directories through its property, without
// libFuzzer: ctest runs each replay in every build (and under ASan + UBSan in CI's sanitizer
// build). The property aborts when it breaks; this returns 0 when it held for all.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace granlab::fuzz {

inline int replay_corpus(int argc, char** argv, const char* name, void (*check)(std::string_view)) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int a = 1; a < argc; ++a)
    for (const auto& e : fs::directory_iterator(argv[a]))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "%s: no corpus files given\n", name);
    return 1;
  }
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    check(bytes.str());
  }
  std::printf("%s: %zu inputs, property held for all\n", name, files.size());
  return 0;
}

}  // namespace granlab::fuzz
