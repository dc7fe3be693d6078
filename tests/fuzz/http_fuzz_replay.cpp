// The HTTP fuzzer's corpus, and the hostile-request corpus it starts from, through its
// property (corpus_replay.hpp).
//   http_fuzz_replay DIR...
#include "corpus_replay.hpp"
#include "http_fuzz_check.hpp"

int main(int argc, char** argv) {
  return granlab::fuzz::replay_corpus(argc, argv, "http_fuzz_replay", [](std::string_view s) {
    granlab::fuzz::check_http_request(s);
  });
}
