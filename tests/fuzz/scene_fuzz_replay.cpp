// Replays every file of the fuzzer's corpus through the fuzz property, without libFuzzer:
// ctest runs it in every build (and under ASan + UBSan in the sanitizer build of CI).
//   scene_fuzz_replay DIR...
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "scene_fuzz_check.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int a = 1; a < argc; ++a)
    for (const auto& e : fs::directory_iterator(argv[a]))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "scene_fuzz_replay: no corpus files given\n");
    return 1;
  }
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    granlab::fuzz::check_scene_text(text.str());  // aborts on a broken property
  }
  std::printf("scene_fuzz_replay: %zu inputs, property held for all\n", files.size());
  return 0;
}
