// quadsag_keygen FILE: writes a new random 256-bit bus key (64 hex digits, mode 0600) for an
// authenticated bus. It never overwrites a file, and refuses a path inside a git checkout so
// that a key is never committed by accident.
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "quadsag/bus/auth.hpp"

namespace {

constexpr char kUsage[] = R"(usage: quadsag_keygen FILE

Writes a new random key for an authenticated bus to FILE (mode 0600; an existing file is never
overwritten). Keep it outside the repository, e.g. ~/.config/quadsag/bus.key, then give it to a
graph: `bus_key_file: ~/.config/quadsag/bus.key` in the graph's YAML, `--key FILE` for
`tools/sag launch` and `tools/sag run`, or QUADSAG_BUS_KEY_FILE in the environment. Copy the same
file to every machine of the robot.
exit status: 0 written, 2 bad usage or the file cannot be written.
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc != 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "quadsag_keygen: expected one FILE\n%s", kUsage);
    return 2;
  }
  const std::string path = argv[1];
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : path.substr(0, slash);
  char real_dir[PATH_MAX];
  if (realpath(dir.c_str(), real_dir) == nullptr) {
    std::fprintf(stderr, "quadsag_keygen: no folder '%s' for the key\n", dir.c_str());
    return 2;
  }
  if (const std::string repo = quadsag::bus::GitCheckoutHolding(std::string(real_dir) + "/key");
      !repo.empty()) {
    std::fprintf(stderr,
                 "quadsag_keygen: '%s' is inside the git checkout %s: keep keys outside the "
                 "repository (e.g. ~/.config/quadsag/bus.key)\n",
                 path.c_str(), repo.c_str());
    return 2;
  }
  std::string error;
  if (!quadsag::bus::WriteNewBusKey(path, &error)) {
    std::fprintf(stderr, "quadsag_keygen: %s\n", error.c_str());
    return 2;
  }
  std::printf("quadsag_keygen: wrote a new bus key to %s (mode 0600)\n", path.c_str());
  return 0;
}
