#include "options.hpp"

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace cpp_host {

Options parse_options(int argc, char **argv) {
    Options options;
    options.threads = std::max(1u, std::thread::hardware_concurrency());
    for (int i = 1; i < argc; i++) {
        std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) fail("missing value after " + arg);
            return argv[++i];
        };
        auto number = [&]() { return std::atoi(value().c_str()); };
        if (arg == "--scene") options.scene = value();
        else if (arg == "--model") options.model = value();
        else if (arg == "--out") options.out = value();
        else if (arg == "--plugin") options.plugin = value();
        else if (arg == "--width") options.width = number();
        else if (arg == "--height") options.height = number();
        else if (arg == "--threads") options.threads = static_cast<unsigned>(std::max(1, number()));
        else if (arg == "--integrator") options.integrator = value();
        else if (arg == "--spp") options.path.spp = number();
        else if (arg == "--max-depth") options.path.max_depth = number();
        else if (arg == "--tile-stats") options.path.tile_stats = value();
        else if (arg == "--env") options.path.env = value();
        else if (arg == "--energy-compensation") options.path.bsdf_flags |= ANISO_BSDF_FLAG_ENERGY_COMPENSATION;
        else if (arg == "--facet-sampling") {
            const std::string sampling = value();
            if (sampling == "distribution") options.path.bsdf_flags |= ANISO_BSDF_FLAG_SAMPLE_DISTRIBUTION;
            else if (sampling != "visible") fail("--facet-sampling must be visible or distribution");
        }
        else if (arg.rfind("--", 0) == 0 && arg.size() > 2) options.parameters.emplace_back(arg.substr(2), value());
        else fail("unknown option " + arg);
    }
    if (options.integrator != "direct" && options.integrator != "path") fail("--integrator must be direct or path");
    if (options.path.spp < 1 || options.path.max_depth < 1) fail("--spp and --max-depth must be at least 1");
    if (options.out.empty()) fail("--out FILE.png is required");
    return options;
}

}  // namespace cpp_host
