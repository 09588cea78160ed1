// The plain driver of a fuzz target (no libFuzzer, any compiler): runs every file of the given
// corpus folders, then a bounded, seeded number of byte-level mutations of them (the edits of
// tests/service/intake_fuzz_test.cc: any byte, a lone high byte, cuts, repeats, hostile tokens,
// plus splices of two corpus files). A crash or a failed invariant aborts; before it does, the
// input is written to fuzz-crash-<target>-<pid> (in ADCC_FUZZ_CRASH_DIR or the current folder)
// so it can join the corpus.
//   usage: fuzz_<target>_replay [--mutations N] [--seed S] [--max-len L] CORPUS...
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

const std::string* g_current = nullptr;  // the input being run, for the crash handler
char g_crash_path[4096] = "";

void OnCrash(int sig) {
  // Async-signal-safe only: open/write/close.
  if (g_current != nullptr) {
    const int fd = open(g_crash_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ssize_t ignored = write(fd, g_current->data(), g_current->size());
      (void)ignored;
      close(fd);
      const char msg[] = "fuzz replay: crashing input written to ";
      ignored = write(2, msg, sizeof msg - 1);
      ignored = write(2, g_crash_path, strlen(g_crash_path));
      ignored = write(2, "\n", 1);
    }
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

void Run(const std::string& input) {
  g_current = &input;
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(input.data()), input.size());
  g_current = nullptr;
}

void Mutate(std::string& bytes, const std::vector<std::string>& corpus, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    if (bytes.empty()) {
      bytes.push_back(static_cast<char>(rng()));
      continue;
    }
    const size_t at = rng() % bytes.size();
    switch (rng() % 6) {
      case 0:  // any byte
        bytes[at] = static_cast<char>(rng());
        break;
      case 1:  // a byte that is not UTF-8 alone
        bytes[at] = static_cast<char>(0x80 | (rng() & 0x7f));
        break;
      case 2:  // cut
        bytes.erase(at, 1 + rng() % 16);
        break;
      case 3:  // repeat a piece
        bytes.insert(at, bytes.substr(rng() % bytes.size(), 1 + rng() % 24));
        break;
      case 4:  // hostile tokens
        bytes.insert(at, "\xe9\xff\x00<>\"'&{}[]:-1e308nan", 1 + rng() % 22);
        break;
      case 5: {  // splice: a piece of another corpus file
        const std::string& other = corpus[rng() % corpus.size()];
        if (!other.empty()) bytes.insert(at, other.substr(rng() % other.size(), 1 + rng() % 64));
        break;
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 0, max_len = 4096;
  uint64_t seed = 1;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::strtoll(argv[++i], nullptr, 10);
    };
    if (a == "--mutations") {
      mutations = value();
    } else if (a == "--seed") {
      seed = static_cast<uint64_t>(value());
    } else if (a == "--max-len") {
      max_len = value();
    } else if (std::filesystem::is_directory(a)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(a)) {
      files.emplace_back(a);
    } else {
      std::fprintf(stderr, "usage: %s [--mutations N] [--seed S] [--max-len L] CORPUS...\n(no file '%s')\n", argv[0],
                   a.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());  // a fixed order: the seeded run is reproducible
  if (files.empty()) {
    std::fprintf(stderr, "%s: no corpus files\n", argv[0]);
    return 2;
  }
  const char* dir = std::getenv("ADCC_FUZZ_CRASH_DIR");
  std::snprintf(g_crash_path, sizeof g_crash_path, "%s/fuzz-crash-%s-%d", dir != nullptr ? dir : ".",
                std::filesystem::path(argv[0]).filename().c_str(), static_cast<int>(getpid()));
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, OnCrash);

  std::vector<std::string> corpus;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    corpus.push_back(ss.str());
    Run(corpus.back());
  }
  std::mt19937_64 rng(seed);
  for (long n = 0; n < mutations; ++n) {
    std::string input = corpus[rng() % corpus.size()];
    Mutate(input, corpus, rng);
    if (static_cast<long>(input.size()) > max_len) input.resize(static_cast<size_t>(max_len));
    Run(input);
  }
  std::printf("%s: %zu corpus files + %ld mutations (seed %llu) run, 0 crashes\n",
              std::filesystem::path(argv[0]).filename().c_str(), corpus.size(), mutations,
              static_cast<unsigned long long>(seed));
  return 0;
}
