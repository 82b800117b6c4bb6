// main() of a harness in the normal (g++) builds: runs every file of the
// directories (or files) on the command line through LLVMFuzzerTestOneInput,
// in name order, once each: the seed corpus, the shipped config files a
// loader takes, and the regression inputs of every crash found so far
// (tests/fuzz/regressions/). A property violation, a sanitizer report (debug
// preset) or an escaping exception ends the process abnormally: the ctest
// test fuzz.replay.<name> fails and the last "replay:" line names the input.
// README.md files are documentation, not inputs.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& p) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  if (fs::is_directory(p)) {
    for (const fs::directory_entry& e : fs::directory_iterator(p)) {
      if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
  } else if (fs::is_regular_file(p)) {
    out.push_back(p);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t runs = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::filesystem::exists(argv[i])) {
      std::fprintf(stderr, "replay: %s does not exist\n", argv[i]);
      return 2;
    }
    for (const std::filesystem::path& input : inputs_of(argv[i])) {
      std::ifstream in(input, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::fprintf(stderr, "replay: %s (%zu bytes)\n", input.c_str(), bytes.size());
      (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++runs;
    }
  }
  if (runs == 0) {
    std::fprintf(stderr, "replay: no inputs\n");
    return 2;
  }
  std::printf("replay: %zu inputs, all passed\n", runs);
  return 0;
}
