// The fuzz targets' driver for the default tests (any compiler, no libFuzzer): a seeded mutation
// loop over the target's seed inputs. Each iteration takes an input of the corpus (the seeds,
// and some inputs made on the way), applies one to four mutations (bit flips, random bytes,
// insertions and deletions, duplicated ranges, tokens that parsers trip on) and hands it to
// LLVMFuzzerTestOneInput, the same entry point libFuzzer calls (SUREFOOT_LIBFUZZER=ON builds
// the targets against libFuzzer instead, for coverage-guided runs: scripts/run-fuzz.sh).
// A target crashes, aborts or lets an exception escape on a bug; it returns 0 otherwise.
//
//   fuzz_TARGET [--iterations N] [--seed S] [--seconds T] [--trace FILE] [SEED_FILE_OR_DIR...]
// --trace writes each input to FILE before it runs: after a crash or a hang, FILE holds it.
// Exit 0 after N iterations (or T seconds); a failing input kills the process (a crash, an abort,
// a sanitizer report or an escaping exception): rerun with the same --seed to reproduce it.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Input = std::vector<std::uint8_t>;

// Tokens that parsers of text and numbers trip on.
const std::vector<std::string_view> kTokens = {
    "nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "0x7fffffff", "-0", "99999999999",
    "---\n", "...\n", "[", "]", "{", "}", ": ", "- ", "&a ", "*a", "!!binary ", "'", "\"", "#",
    "\n  ", "\t", "<", ">", "</", "/>", "<link name=\"x\">", "</link>", "<joint ", "<!--", "-->",
    "<![CDATA[", "]]>", "<?xml ", "&amp;", "&#0;", std::string_view("\0", 1), "\xff\xfe",
    "robot", "joints", "missing", "urdf", "time_step_s", "walk"};

Input ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Input(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void Mutate(Input* input, std::mt19937_64& random) {
  auto below = [&random](std::size_t n) {
    return n == 0 ? std::size_t{0} : static_cast<std::size_t>(random() % n);
  };
  const int mutations = 1 + static_cast<int>(below(4));
  for (int m = 0; m < mutations; ++m) {
    const std::size_t size = input->size();
    switch (below(7)) {
      case 0:  // flip a bit
        if (size > 0) (*input)[below(size)] ^= static_cast<std::uint8_t>(1u << below(8));
        break;
      case 1:  // a random byte
        if (size > 0) (*input)[below(size)] = static_cast<std::uint8_t>(random());
        break;
      case 2:  // insert random bytes
        for (std::size_t k = 0, n = 1 + below(8); k < n; ++k) {
          input->insert(input->begin() + static_cast<std::ptrdiff_t>(below(input->size() + 1)),
                        static_cast<std::uint8_t>(random()));
        }
        break;
      case 3:  // delete a range
        if (size > 0) {
          const std::size_t at = below(size);
          const std::size_t n = 1 + below(std::min<std::size_t>(size - at, 64));
          input->erase(input->begin() + static_cast<std::ptrdiff_t>(at),
                       input->begin() + static_cast<std::ptrdiff_t>(at + n));
        }
        break;
      case 4:  // duplicate a range (nesting, repetition)
        if (size > 0 && size < (1u << 20)) {
          const std::size_t at = below(size);
          const std::size_t n = 1 + below(std::min<std::size_t>(size - at, 256));
          const Input range(input->begin() + static_cast<std::ptrdiff_t>(at),
                            input->begin() + static_cast<std::ptrdiff_t>(at + n));
          const std::size_t times = 1 + below(16);
          for (std::size_t t = 0; t < times; ++t) {
            input->insert(input->begin() + static_cast<std::ptrdiff_t>(at), range.begin(),
                          range.end());
          }
        }
        break;
      case 5: {  // a token
        const std::string_view token = kTokens[below(kTokens.size())];
        input->insert(input->begin() + static_cast<std::ptrdiff_t>(below(size + 1)), token.begin(),
                      token.end());
        break;
      }
      default:  // truncate
        if (size > 0) input->resize(below(size));
        break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  long iterations = 2000;
  std::uint64_t seed = 1;
  double seconds = 0.0;
  std::string trace;
  std::vector<Input> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--iterations" && i + 1 < argc) {
      iterations = std::strtol(argv[++i], nullptr, 10);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (arg == "--seconds" && i + 1 < argc) {
      seconds = std::strtod(argv[++i], nullptr);
    } else if (arg == "--trace" && i + 1 < argc) {
      trace = argv[++i];
    } else {
      const std::filesystem::path path(argv[i]);
      if (std::filesystem::is_directory(path)) {
        for (const auto& entry : std::filesystem::directory_iterator(path)) {
          if (entry.is_regular_file()) corpus.push_back(ReadFile(entry.path()));
        }
      } else if (std::filesystem::is_regular_file(path)) {
        corpus.push_back(ReadFile(path));
      } else {
        std::fprintf(stderr, "%s: no such seed file or folder\n", argv[i]);
        return 2;
      }
    }
  }
  if (corpus.empty()) corpus.emplace_back();
  // The seeds themselves first, unmutated.
  for (const Input& input : corpus) LLVMFuzzerTestOneInput(input.data(), input.size());
  std::mt19937_64 random(seed);
  const auto start = std::chrono::steady_clock::now();
  long done = 0;
  for (; done < iterations; ++done) {
    if (seconds > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds) {
      break;
    }
    Input input = corpus[static_cast<std::size_t>(random() % corpus.size())];
    Mutate(&input, random);
    if (!trace.empty()) {
      std::ofstream(trace, std::ios::binary | std::ios::trunc)
          .write(reinterpret_cast<const char*>(input.data()), static_cast<std::streamsize>(input.size()));
    }
    LLVMFuzzerTestOneInput(input.data(), input.size());
    // Keep some mutants as starting points (bounded), so that mutations compound.
    if (random() % 8 == 0 && input.size() < (1u << 20)) {
      if (corpus.size() < 256) {
        corpus.push_back(std::move(input));
      } else {
        corpus[static_cast<std::size_t>(random() % corpus.size())] = std::move(input);
      }
    }
  }
  std::printf("%ld inputs (seed %llu) in %.1f s: no failure\n", done,
              static_cast<unsigned long long>(seed),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}
