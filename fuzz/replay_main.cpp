// A main() for the fuzz targets when they are built without libFuzzer: runs the target once on
// every file named on the command line (folders recursively), so ctest replays the corpus with
// any compiler. Prints the number of inputs; any crash fails the test.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
void run_file(const std::filesystem::path& p, long& count) {
  std::ifstream in(p, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The file as it is (a saved fuzz input), then under every reader choice (a mesh file of the
  // corpus: the first byte of an input picks the reader or the options).
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  ++count;
  for (std::uint8_t k = 0; k < 7; ++k) {
    std::vector<std::uint8_t> input;
    input.reserve(bytes.size() + 1);
    input.push_back(k);
    input.insert(input.end(), bytes.begin(), bytes.end());
    LLVMFuzzerTestOneInput(input.data(), input.size());
    ++count;
  }
}
}  // namespace

int main(int argc, char** argv) {
  long count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path root(argv[i]);
    if (std::filesystem::is_directory(root)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
        if (e.is_regular_file() && e.file_size() <= (std::uintmax_t{8} << 20))
          run_file(e.path(), count);
      }
    } else if (std::filesystem::is_regular_file(root)) {
      run_file(root, count);
    }
  }
  std::printf("replayed %ld inputs\n", count);
  return count > 0 ? 0 : 1;
}
