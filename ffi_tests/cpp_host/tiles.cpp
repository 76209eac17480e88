#include "tiles.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace cpp_host {

Tile TileGrid::tile(int index) const {
    const int x0 = (index % columns) * kSize, y0 = (index / columns) * kSize;
    return {x0, y0, std::min(x0 + kSize, width), std::min(y0 + kSize, height)};
}

double render_tiles(const TileGrid &grid, unsigned threads, const std::function<void(int)> &render_tile) {
    std::atomic<int> next{0};
    auto work = [&]() {
        for (int index = next++; index < grid.count(); index = next++) render_tile(index);
    };
    auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; t++) pool.emplace_back(work);
    for (auto &t : pool) t.join();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

unsigned long long total_rays(const std::vector<unsigned long long> &rays_per_tile) {
    unsigned long long total = 0;
    for (auto rays : rays_per_tile) total += rays;
    return total;
}

}  // namespace cpp_host
