#pragma once
// Vector figures for reports: a list of primitives drawn once and written both as SVG (exact)
// and as PNG (rasterised here, 2x supersampled, text from stb_easy_font). No GL, no fonts to ship.
#include "apathy/image.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace apathy {

/// The project's one colour type: the figures', and the viewer's through imgui_colour.
struct Colour {
    uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// The one emotion colour table, Fig. 1's on a white page: neutral grey, anger dark blue, disgust
/// orange, fear yellow, happiness violet, sadness green, surprise light blue; another emotion name
/// (a FaceWarehouse label, say) gets a colour of its own from a small palette.
Colour emotion_colour(const std::string& emotion);
/// A colour a fifth of the way to white: to read on a dark background (the viewer's panels), the
/// hue kept.
Colour lifted(Colour c);

enum class Anchor { start, middle, end };

class Figure {
public:
    Figure(int width, int height) : width_(width), height_(height) {}
    int width() const { return width_; }
    int height() const { return height_; }

    void line(double x0, double y0, double x1, double y1, Colour colour, double width = 1, bool dashed = false);
    void polyline(const std::vector<double>& xs, const std::vector<double>& ys, Colour colour, double width = 1);
    void rectangle(double x, double y, double w, double h, Colour fill);
    void frame(double x, double y, double w, double h, Colour stroke, double width = 1);
    void circle(double cx, double cy, double radius, Colour fill);
    /// Text with its baseline at y; `size` is the cap height in pixels; `vertical` reads bottom-up.
    void text(double x, double y, const std::string& text, Colour colour, double size = 9, Anchor anchor = Anchor::start,
              bool vertical = false);

    std::string svg() const;
    Image raster() const;
    /// Drawn over a photo of the figure's size (overlays: landmarks, a projected mesh).
    Image raster(const Image& background) const;
    /// Writes `stem`.svg and `stem`.png, each atomically.
    void write(const std::string& stem, Existing existing = Existing::keep) const;

private:
    enum class Kind { line, rectangle, frame, circle, text };
    struct Item {
        Kind kind;
        double x0, y0, x1, y1, width;  // line ends; rectangle corner and size; circle centre and radius
        Colour colour;
        bool dashed = false, vertical = false;
        Anchor anchor = Anchor::start;
        std::string text = {};
    };
    int width_, height_;
    std::vector<Item> items_;
};

/// A plotting area inside a figure mapping data to pixels (y up), with optional log axes.
struct Axes {
    double left, top, width, height;  ///< pixels
    double xmin, xmax, ymin, ymax;    ///< data
    bool log_x = false, log_y = false;
    double px(double x) const;
    double py(double y) const;
    /// Frame, ticks with labels, axis titles and a title above.
    void draw(Figure& f, const std::string& title, const std::string& x_title, const std::string& y_title) const;
};

/// Round tick positions covering [lo, hi] (about `count` of them).
std::vector<double> nice_ticks(double lo, double hi, int count = 5);

}  // namespace apathy
