// dexhand-generate-config: print config/daemon.yaml as the parameter table makes it
// (io/daemon_config_text.hpp), or with --check FILE say whether FILE equals it.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "dexhand/io/daemon_config_text.hpp"

int main(int argc, char** argv) {
  const std::string text = dexhand::default_daemon_config_yaml();
  if (argc == 1) {
    std::cout << text;
    return 0;
  }
  if (argc == 3 && std::strcmp(argv[1], "--check") == 0) {
    std::ifstream in(argv[2]);
    if (!in) {
      std::fprintf(stderr, "dexhand-generate-config: cannot read %s\n", argv[2]);
      return 2;
    }
    std::stringstream s;
    s << in.rdbuf();
    if (s.str() == text) return 0;
    std::fprintf(stderr, "%s differs from the generated text; regenerate it with\n"
                         "  dexhand-generate-config > %s\n", argv[2], argv[2]);
    return 1;
  }
  std::fprintf(stderr, "usage: dexhand-generate-config [--check FILE]\n"
                       "  prints config/daemon.yaml generated from the parameter table\n");
  return 2;
}
