// The image in 16x16 tiles, rendered by a pool of threads that take the next tile in turn.
#pragma once

#include <functional>
#include <vector>

namespace cpp_host {

// The pixels [x0, x1) x [y0, y1) of one tile.
struct Tile {
    int x0, y0, x1, y1;
};

struct TileGrid {
    static constexpr int kSize = 16;
    int width, height, columns, rows;
    TileGrid(int width, int height)
        : width(width), height(height), columns((width + kSize - 1) / kSize), rows((height + kSize - 1) / kSize) {}
    int count() const { return columns * rows; }
    Tile tile(int index) const;
};

// `render_tile(index)` for every tile of `grid` on `threads` threads; the wall time in seconds.
double render_tiles(const TileGrid &grid, unsigned threads, const std::function<void(int)> &render_tile);

// The sum of the tiles' ray counts.
unsigned long long total_rays(const std::vector<unsigned long long> &rays_per_tile);

}  // namespace cpp_host
