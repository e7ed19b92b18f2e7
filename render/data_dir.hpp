// Where the program's data files are: the shaders and the scenario library, in
// share/magchain/{shaders,scenarios} beside the folder of the running executable or of
// one of its ancestors (an installed prefix: PREFIX/bin/magchain and
// PREFIX/share/magchain; the build tree: build/app/magchain and build/share/magchain,
// which the build fills). No path of the source tree is compiled in, so an installed or
// copied program runs anywhere (docs/install.md).
#pragma once
#include <string>

namespace magchain {

// The share/magchain folder found from the executable's location ("" if none). The
// environment variable MAGCHAIN_DATA_DIR, when set, is taken instead.
std::string data_dir();

// data_dir() + "/" + sub, or sub itself (relative to the working directory) when no data
// folder is found.
std::string data_path(const std::string& sub);

}  // namespace magchain
