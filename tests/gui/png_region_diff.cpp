// png_region_diff A.png B.png [X Y W H]: how many pixels of the region differ by more than 8
// levels in some channel, and the bounding box of those pixels ("changed N box X Y W H").
// png_region_diff --run A.png R G B: the longest horizontal run of pixels within 8 levels of that
// colour ("run LENGTH at X Y"), e.g. a dialog's title bar.
// The GUI test's eyes: it reads screenshots of the real window.
#include "apathy/error.hpp"
#include "apathy/image.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

int longest_run(const apathy::Image& image, int r, int g, int b) {
    int best = 0, best_x = 0, best_y = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0, run = 0; x < image.width; ++x) {
            const size_t i = 4 * (static_cast<size_t>(y) * static_cast<size_t>(image.width) + static_cast<size_t>(x));
            const bool near =
                std::abs(image.rgba[i] - r) <= 8 && std::abs(image.rgba[i + 1] - g) <= 8 && std::abs(image.rgba[i + 2] - b) <= 8;
            run = near ? run + 1 : 0;
            if (run > best) best = run, best_x = x - run + 1, best_y = y;
        }
    std::printf("run %d at %d %d\n", best, best_x, best_y);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 6 && std::string(argv[1]) == "--run") {
        try {
            return longest_run(apathy::read_image(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]), std::atoi(argv[5]));
        } catch (const apathy::Error& e) {
            std::fprintf(stderr, "png_region_diff: %s\n", e.what());
            return 2;
        }
    }
    if (argc != 3 && argc != 7) {
        std::fprintf(stderr, "usage: png_region_diff A.png B.png [X Y W H]\n");
        return 2;
    }
    try {
        const apathy::Image a = apathy::read_image(argv[1]), b = apathy::read_image(argv[2]);
        if (a.width != b.width || a.height != b.height) {
            std::fprintf(stderr, "png_region_diff: %s and %s differ in size\n", argv[1], argv[2]);
            return 2;
        }
        int x0 = 0, y0 = 0, w = a.width, h = a.height;
        if (argc == 7) x0 = std::atoi(argv[3]), y0 = std::atoi(argv[4]), w = std::atoi(argv[5]), h = std::atoi(argv[6]);
        long changed = 0;
        int lo_x = a.width, lo_y = a.height, hi_x = -1, hi_y = -1;
        for (int y = std::max(0, y0); y < std::min(a.height, y0 + h); ++y)
            for (int x = std::max(0, x0); x < std::min(a.width, x0 + w); ++x) {
                const size_t i = 4 * (static_cast<size_t>(y) * static_cast<size_t>(a.width) + static_cast<size_t>(x));
                bool differs = false;
                for (int c = 0; c < 3; ++c) differs |= std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])) > 8;
                if (!differs) continue;
                ++changed;
                lo_x = std::min(lo_x, x), lo_y = std::min(lo_y, y), hi_x = std::max(hi_x, x), hi_y = std::max(hi_y, y);
            }
        if (changed == 0) lo_x = lo_y = 0, hi_x = hi_y = -1;
        std::printf("changed %ld box %d %d %d %d\n", changed, lo_x, lo_y, hi_x - lo_x + 1, hi_y - lo_y + 1);
        return 0;
    } catch (const apathy::Error& e) {
        std::fprintf(stderr, "png_region_diff: %s\n", e.what());
        return 2;
    }
}
