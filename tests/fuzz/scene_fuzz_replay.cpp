// The scene fuzzer's corpus through its property (corpus_replay.hpp).
//   scene_fuzz_replay DIR...
#include "corpus_replay.hpp"
#include "scene_fuzz_check.hpp"

int main(int argc, char** argv) {
  return granlab::fuzz::replay_corpus(argc, argv, "scene_fuzz_replay", [](std::string_view s) {
    granlab::fuzz::check_scene_text(s);
  });
}
