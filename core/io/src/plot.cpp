#include "apathy/plot.hpp"

#include "apathy/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

// stb_easy_font is header-only with static functions; its quads are the raster text.
#include <stb_easy_font.h>

namespace apathy {
namespace {

constexpr int kSupersample = 2;
// stb_easy_font's capitals are 7 units tall; a 9 px cap height is 9/7 of its size.
constexpr double kFontCapUnits = 7.0;

std::string hex(Colour c) {
    char s[8];
    std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
    return s;
}

std::string escape_xml(const std::string& text) {
    std::string out;
    for (char ch : text) {
        if (ch == '&')
            out += "&amp;";
        else if (ch == '<')
            out += "&lt;";
        else if (ch == '>')
            out += "&gt;";
        else if (ch == '"')
            out += "&quot;";
        else
            out += ch;
    }
    return out;
}

// A supersampled RGB canvas (white) onto which primitives are blended by coverage tests.
struct Canvas {
    int w, h;
    std::vector<float> rgb;
    Canvas(int width, int height) : w(width), h(height), rgb(static_cast<size_t>(width) * height * 3, 1.0f) {}

    void blend(int x, int y, Colour c) {
        if (x < 0 || y < 0 || x >= w || y >= h) return;
        const float a = c.a / 255.0f;
        float* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
        p[0] = p[0] * (1 - a) + a * c.r / 255.0f;
        p[1] = p[1] * (1 - a) + a * c.g / 255.0f;
        p[2] = p[2] * (1 - a) + a * c.b / 255.0f;
    }
    void fill_rect(double x0, double y0, double x1, double y1, Colour c) {
        if (x1 < x0) std::swap(x0, x1);
        if (y1 < y0) std::swap(y0, y1);
        // pixel centres (i + 0.5) inside the rectangle
        const int ia = static_cast<int>(std::ceil(x0 - 0.5)), ib = static_cast<int>(std::ceil(x1 - 0.5));
        const int ja = static_cast<int>(std::ceil(y0 - 0.5)), jb = static_cast<int>(std::ceil(y1 - 0.5));
        for (int j = std::max(0, ja); j < std::min(h, jb); ++j)
            for (int i = std::max(0, ia); i < std::min(w, ib); ++i) blend(i, j, c);
    }
    void segment(double x0, double y0, double x1, double y1, double half_width, Colour c) {
        const double dx = x1 - x0, dy = y1 - y0, length2 = dx * dx + dy * dy;
        const int ia = static_cast<int>(std::floor(std::min(x0, x1) - half_width)),
                  ib = static_cast<int>(std::ceil(std::max(x0, x1) + half_width));
        const int ja = static_cast<int>(std::floor(std::min(y0, y1) - half_width)),
                  jb = static_cast<int>(std::ceil(std::max(y0, y1) + half_width));
        for (int j = std::max(0, ja); j <= std::min(h - 1, jb); ++j)
            for (int i = std::max(0, ia); i <= std::min(w - 1, ib); ++i) {
                const double px = i + 0.5 - x0, py = j + 0.5 - y0;
                const double t = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0.0;
                const double ex = px - t * dx, ey = py - t * dy;
                if (ex * ex + ey * ey <= half_width * half_width) blend(i, j, c);
            }
    }
    void disc(double cx, double cy, double r, Colour c) { segment(cx, cy, cx, cy, r, c); }
};

}  // namespace

Colour emotion_colour(const std::string& emotion) {
    if (emotion == "neutral") return {150, 150, 150};
    if (emotion == "anger") return {25, 45, 140};
    if (emotion == "disgust") return {240, 130, 20};
    if (emotion == "fear") return {225, 195, 0};
    if (emotion == "happiness") return {140, 60, 190};
    if (emotion == "sadness") return {40, 150, 60};
    if (emotion == "surprise") return {80, 180, 235};
    static const Colour palette[] = {{140, 86, 75}, {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {127, 127, 127}};
    return palette[std::hash<std::string>{}(emotion) % 5];
}

Colour lifted(Colour c) {
    // A fifth of the way to white: anger's dark blue reads on a dark panel.
    auto lift = [](uint8_t v) { return static_cast<uint8_t>(v + (255 - v) / 5); };
    return {lift(c.r), lift(c.g), lift(c.b), c.a};
}

void Figure::line(double x0, double y0, double x1, double y1, Colour colour, double width, bool dashed) {
    Item item{Kind::line, x0, y0, x1, y1, width, colour};
    item.dashed = dashed;
    items_.push_back(item);
}

void Figure::polyline(const std::vector<double>& xs, const std::vector<double>& ys, Colour colour, double width) {
    for (size_t i = 1; i < std::min(xs.size(), ys.size()); ++i) line(xs[i - 1], ys[i - 1], xs[i], ys[i], colour, width);
}

void Figure::rectangle(double x, double y, double w, double h, Colour fill) { items_.push_back({Kind::rectangle, x, y, w, h, 0, fill}); }

void Figure::frame(double x, double y, double w, double h, Colour stroke, double width) {
    items_.push_back({Kind::frame, x, y, w, h, width, stroke});
}

void Figure::circle(double cx, double cy, double radius, Colour fill) { items_.push_back({Kind::circle, cx, cy, radius, 0, 0, fill}); }

void Figure::text(double x, double y, const std::string& text, Colour colour, double size, Anchor anchor, bool vertical) {
    Item item{Kind::text, x, y, 0, 0, size, colour};
    item.anchor = anchor;
    item.vertical = vertical;
    item.text = text;
    items_.push_back(item);
}

std::string Figure::svg() const {
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_ << "\" viewBox=\"0 0 " << width_ << " "
      << height_ << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
    auto opacity = [](Colour c) { return c.a == 255 ? std::string() : " opacity=\"" + std::to_string(c.a / 255.0) + "\""; };
    for (const Item& it : items_) {
        switch (it.kind) {
            case Kind::line:
                s << "<line x1=\"" << it.x0 << "\" y1=\"" << it.y0 << "\" x2=\"" << it.x1 << "\" y2=\"" << it.y1 << "\" stroke=\""
                  << hex(it.colour) << "\" stroke-width=\"" << it.width << "\" stroke-linecap=\"round\""
                  << (it.dashed ? " stroke-dasharray=\"6 4\"" : "") << opacity(it.colour) << "/>\n";
                break;
            case Kind::rectangle:
                s << "<rect x=\"" << it.x0 << "\" y=\"" << it.y0 << "\" width=\"" << it.x1 << "\" height=\"" << it.y1 << "\" fill=\""
                  << hex(it.colour) << "\"" << opacity(it.colour) << "/>\n";
                break;
            case Kind::frame:
                s << "<rect x=\"" << it.x0 << "\" y=\"" << it.y0 << "\" width=\"" << it.x1 << "\" height=\"" << it.y1
                  << "\" fill=\"none\" stroke=\"" << hex(it.colour) << "\" stroke-width=\"" << it.width << "\"/>\n";
                break;
            case Kind::circle:
                s << "<circle cx=\"" << it.x0 << "\" cy=\"" << it.y0 << "\" r=\"" << it.x1 << "\" fill=\"" << hex(it.colour) << "\""
                  << opacity(it.colour) << "/>\n";
                break;
            case Kind::text: {
                const char* anchor = it.anchor == Anchor::start ? "start" : it.anchor == Anchor::middle ? "middle" : "end";
                s << "<text x=\"" << it.x0 << "\" y=\"" << it.y0 << "\" font-size=\"" << it.width / 0.72 << "\" fill=\"" << hex(it.colour)
                  << "\" text-anchor=\"" << anchor << "\"";
                if (it.vertical) s << " transform=\"rotate(-90 " << it.x0 << " " << it.y0 << ")\"";
                s << ">" << escape_xml(it.text) << "</text>\n";
                break;
            }
        }
    }
    s << "</svg>\n";
    return s.str();
}

Image Figure::raster() const { return raster(Image{}); }

Image Figure::raster(const Image& background) const {
    const double k = kSupersample;
    Canvas c(width_ * kSupersample, height_ * kSupersample);
    if (background.width == width_ && background.height == height_)
        for (int y = 0; y < c.h; ++y)
            for (int x = 0; x < c.w; ++x)
                for (int ch = 0; ch < 3; ++ch)
                    c.rgb[(static_cast<size_t>(y) * c.w + x) * 3 + ch] =
                        background.rgba[(static_cast<size_t>(y / kSupersample) * width_ + x / kSupersample) * 4 + ch] / 255.0f;
    for (const Item& it : items_) {
        switch (it.kind) {
            case Kind::line: {
                const double half = std::max(0.5, it.width / 2) * k;
                if (!it.dashed) {
                    c.segment(it.x0 * k, it.y0 * k, it.x1 * k, it.y1 * k, half, it.colour);
                    break;
                }
                const double length = std::hypot(it.x1 - it.x0, it.y1 - it.y0);
                for (double t = 0; t < length; t += 10) {  // 6 px dash, 4 px gap, as in the SVG
                    const double a = t / length, b = std::min(length, t + 6) / length;
                    c.segment((it.x0 + a * (it.x1 - it.x0)) * k, (it.y0 + a * (it.y1 - it.y0)) * k, (it.x0 + b * (it.x1 - it.x0)) * k,
                              (it.y0 + b * (it.y1 - it.y0)) * k, half, it.colour);
                }
                break;
            }
            case Kind::rectangle:
                c.fill_rect(it.x0 * k, it.y0 * k, (it.x0 + it.x1) * k, (it.y0 + it.y1) * k, it.colour);
                break;
            case Kind::frame: {
                const double half = std::max(0.5, it.width / 2) * k, x0 = it.x0 * k, y0 = it.y0 * k, x1 = (it.x0 + it.x1) * k,
                             y1 = (it.y0 + it.y1) * k;
                c.segment(x0, y0, x1, y0, half, it.colour);
                c.segment(x1, y0, x1, y1, half, it.colour);
                c.segment(x1, y1, x0, y1, half, it.colour);
                c.segment(x0, y1, x0, y0, half, it.colour);
                break;
            }
            case Kind::circle:
                c.disc(it.x0 * k, it.y0 * k, it.x1 * k, it.colour);
                break;
            case Kind::text: {
                std::vector<char> text(it.text.begin(), it.text.end());
                text.push_back('\0');
                static thread_local std::vector<char> quads(1 << 18);
                const int count = stb_easy_font_print(0, 0, text.data(), nullptr, quads.data(), static_cast<int>(quads.size()));
                const double scale = it.width / kFontCapUnits * k;
                const double text_width = stb_easy_font_width(text.data()) * scale;
                const double shift = it.anchor == Anchor::start ? 0 : it.anchor == Anchor::middle ? -text_width / 2 : -text_width;
                const double ox = it.x0 * k, oy = it.y0 * k;
                for (int q = 0; q < count; ++q) {
                    const float* v = reinterpret_cast<const float*>(quads.data() + static_cast<size_t>(q) * 64);
                    // vertices 0 and 2 of a quad are opposite corners (16 bytes a vertex: x, y, z, rgba)
                    double ax = v[0] * scale + shift, ay = v[1] * scale - it.width * k, bx = v[8] * scale + shift,
                           by = v[9] * scale - it.width * k;
                    if (it.vertical) {  // rotate by -90 degrees about the anchor: (x, y) -> (y, -x)
                        c.fill_rect(ox + ay, oy - ax, ox + by, oy - bx, it.colour);
                    } else {
                        c.fill_rect(ox + ax, oy + ay, ox + bx, oy + by, it.colour);
                    }
                }
                break;
            }
        }
    }
    Image image{width_, height_, std::vector<uint8_t>(static_cast<size_t>(width_) * height_ * 4, 255)};
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            for (int ch = 0; ch < 3; ++ch) {
                double sum = 0;
                for (int j = 0; j < kSupersample; ++j)
                    for (int i = 0; i < kSupersample; ++i)
                        sum += c.rgb[(static_cast<size_t>(y * kSupersample + j) * c.w + x * kSupersample + i) * 3 + ch];
                image.rgba[(static_cast<size_t>(y) * width_ + x) * 4 + ch] =
                    static_cast<uint8_t>(std::lround(255 * sum / (kSupersample * kSupersample)));
            }
    return image;
}

void Figure::write(const std::string& stem, Existing existing) const {
    refuse_existing({stem + ".svg", stem + ".png"}, existing);
    write_file_atomically(stem + ".svg", svg(), existing);
    write_png(raster(), stem + ".png", existing);
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / std::max(1, count);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * magnitude >= raw) {
            step = m * magnitude;
            break;
        }
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
        ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
    return ticks;
}

double Axes::px(double x) const {
    const double a = log_x ? std::log10(xmin) : xmin, b = log_x ? std::log10(xmax) : xmax, v = log_x ? std::log10(x) : x;
    return left + (v - a) / (b - a) * width;
}

double Axes::py(double y) const {
    const double a = log_y ? std::log10(ymin) : ymin, b = log_y ? std::log10(ymax) : ymax, v = log_y ? std::log10(y) : y;
    return top + height - (v - a) / (b - a) * height;
}

void Axes::draw(Figure& f, const std::string& title, const std::string& x_title, const std::string& y_title) const {
    const Colour ink{40, 40, 40}, grid{225, 225, 225};
    char label[32];
    auto ticks_of = [](double lo, double hi, bool log) {
        if (!log) return nice_ticks(lo, hi);
        std::vector<double> t;
        for (double e = std::ceil(std::log10(lo) - 1e-9); e <= std::log10(hi) + 1e-9; e += 1) t.push_back(std::pow(10.0, e));
        return t;
    };
    auto format = [&](double v, bool log) {
        if (log)
            std::snprintf(label, sizeof label, "1e%d", static_cast<int>(std::lround(std::log10(v))));
        else
            std::snprintf(label, sizeof label, "%g", v);
        return std::string(label);
    };
    for (double t : ticks_of(xmin, xmax, log_x)) {
        f.line(px(t), top, px(t), top + height, grid);
        f.line(px(t), top + height, px(t), top + height + 4, ink);
        f.text(px(t), top + height + 16, format(t, log_x), ink, 8, Anchor::middle);
    }
    for (double t : ticks_of(ymin, ymax, log_y)) {
        f.line(left, py(t), left + width, py(t), grid);
        f.line(left - 4, py(t), left, py(t), ink);
        f.text(left - 7, py(t) + 4, format(t, log_y), ink, 8, Anchor::end);
    }
    f.frame(left, top, width, height, ink);
    f.text(left + width / 2, top - 10, title, ink, 10, Anchor::middle);
    f.text(left + width / 2, top + height + 34, x_title, ink, 9, Anchor::middle);
    f.text(left - 44, top + height / 2, y_title, ink, 9, Anchor::middle, true);
}

}  // namespace apathy
