// The command line of cpp_host and cpp_host_plugin (see main.cpp).
#pragma once

#include "path.hpp"

#include <string>
#include <utility>
#include <vector>

namespace cpp_host {

struct Options {
    std::string scene = "scenes/default.scene", model = "microfacet", out, plugin, integrator = "direct";
    int width = 0, height = 0;  // 0: the scene file's
    unsigned threads = 1;
    PathOptions path;  // --spp, --max-depth, --env, --tile-stats
    // The other `--NAME VALUE` pairs: the models' parameters (--a, --alpha-u, ...), checked
    // against the library's registry once it is loaded (model_parameters in main.cpp).
    std::vector<std::pair<std::string, std::string>> parameters;
};

// The options of `argv`, checked; exits with a message on an unknown or invalid one.
Options parse_options(int argc, char **argv);

}  // namespace cpp_host
