#include "cli/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace server {
namespace {

std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.2f", v);
    return buffer;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '<')
            out += "&lt;";
        else if (c == '>')
            out += "&gt;";
        else if (c == '&')
            out += "&amp;";
        else
            out += c;
    }
    return out;
}

// A "nice" tick step for a range, about `ticks` steps.
double tick_step(double range, int ticks) {
    const double raw = range / std::max(1, ticks);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
        if (raw <= m * magnitude)
            return m * magnitude;
    }
    return 10 * magnitude;
}

std::string tick_label(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    return buffer;
}

}  // namespace

Svg::Svg(double width, double height) : width_(width), height_(height) {}

void Svg::text(double x, double y, const std::string& s, int size, const char* anchor,
               const char* extra) {
    body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-size=\"" + std::to_string(size) +
             "\" text-anchor=\"" + anchor + "\" " + extra + ">" + escape(s) + "</text>\n";
}

void Svg::line(double x1, double y1, double x2, double y2, const std::string& colour, double width,
               const char* dash) {
    body_ += "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" +
             num(y2) + "\" stroke=\"" + colour + "\" stroke-width=\"" + num(width) + "\"" +
             (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "") + "/>\n";
}

void Svg::rect(double x, double y, double w, double h, const std::string& fill, const char* stroke,
               double opacity) {
    body_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" +
             num(h) + "\" fill=\"" + fill + "\" stroke=\"" + stroke + "\" fill-opacity=\"" +
             num(opacity) + "\"/>\n";
}

void Svg::polyline(const PlotArea& f, const std::vector<sim::Vec2>& points,
                   const std::string& colour, double width, const char* dash) {
    if (points.empty())
        return;
    body_ += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" + num(width) +
             "\"" + (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "") + " points=\"";
    for (const auto& p : points)
        body_ += num(f.px(p.x())) + "," + num(f.py(p.y())) + " ";
    body_ += "\"/>\n";
}

void Svg::arrow_head(const PlotArea& f, const std::vector<sim::Vec2>& points,
                     const std::string& colour) {
    if (points.size() < 2)
        return;
    const sim::Vec2 tip(f.px(points.back().x()), f.py(points.back().y()));
    sim::Vec2 from(f.px(points[points.size() - 2].x()), f.py(points[points.size() - 2].y()));
    for (std::size_t k = points.size() - 2; k > 0 && (tip - from).norm() < 4; --k) {
        from = {f.px(points[k - 1].x()), f.py(points[k - 1].y())};
    }
    if ((tip - from).norm() == 0)
        return;
    const sim::Vec2 d = (tip - from).normalized() * 7, n(-d.y() / 2, d.x() / 2);
    const sim::Vec2 a = tip - d + n, b = tip - d - n;
    body_ += "<polygon fill=\"" + colour + "\" points=\"" + num(tip.x()) + "," + num(tip.y()) +
             " " + num(a.x()) + "," + num(a.y()) + " " + num(b.x()) + "," + num(b.y()) + "\"/>\n";
}

void Svg::world(const PlotArea& f, const sim::WorldDef& world) {
    const sim::Box& b = world.bounds;
    rect(f.px(b.x0), f.py(b.y1), f.px(b.x1) - f.px(b.x0), f.py(b.y0) - f.py(b.y1), "none", "#222");
    for (const auto& w : world.walls) {
        line(f.px(w.a.x()), f.py(w.a.y()), f.px(w.b.x()), f.py(w.b.y()), "#222", 2.5);
    }
    for (const auto& o : world.obstacles) {
        std::string points;
        for (const auto& p : o.points)
            points += num(f.px(p.x())) + "," + num(f.py(p.y())) + " ";
        body_ += "<polygon fill=\"#888\" stroke=\"#222\" points=\"" + points + "\"/>\n";
    }
}

void Svg::axes(const PlotArea& f, const std::string& x_title, const std::string& y_title,
               int ticks) {
    line(f.left, f.top + f.height, f.left + f.width, f.top + f.height, "#222");
    const double xs = tick_step(f.x1 - f.x0, ticks);
    for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1 + 1e-9; x += xs) {
        line(f.px(x), f.top + f.height, f.px(x), f.top + f.height + 4, "#222");
        text(f.px(x), f.top + f.height + 16, tick_label(x), 10);
    }
    text(f.left + f.width / 2, f.top + f.height + 32, x_title, 12);
    left_axis(f, y_title, ticks);
}

void Svg::category_axes(const PlotArea& f, const std::vector<std::string>& categories,
                        const std::string& y_title, int ticks) {
    line(f.left, f.top + f.height, f.left + f.width, f.top + f.height, "#222");
    for (std::size_t k = 0; k < categories.size(); ++k) {
        const double x = f.px(static_cast<double>(k));
        line(x, f.top + f.height, x, f.top + f.height + 4, "#222");
        text(x, f.top + f.height + 16, categories[k], 11);
    }
    left_axis(f, y_title, ticks);
}

void Svg::left_axis(const PlotArea& f, const std::string& y_title, int ticks) {
    line(f.left, f.top, f.left, f.top + f.height, "#222");
    const double ys = tick_step(f.y1 - f.y0, ticks);
    for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9; y += ys) {
        line(f.left - 4, f.py(y), f.left, f.py(y), "#222");
        text(f.left - 6, f.py(y) + 3, tick_label(y), 10, "end");
    }
    const std::string rotate =
        "transform=\"rotate(-90 " + num(f.left - 34) + " " + num(f.top + f.height / 2) + ")\"";
    text(f.left - 34, f.top + f.height / 2, y_title, 12, "middle", rotate.c_str());
}

void Svg::right_axis(const PlotArea& f, const std::string& y_title, int ticks) {
    const double x = f.left + f.width;
    line(x, f.top, x, f.top + f.height, "#222");
    const double ys = tick_step(f.y1 - f.y0, ticks);
    for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1 + 1e-9; y += ys) {
        line(x, f.py(y), x + 4, f.py(y), "#222");
        text(x + 6, f.py(y) + 3, tick_label(y), 10, "start");
    }
    const std::string rotate =
        "transform=\"rotate(90 " + num(x + 34) + " " + num(f.top + f.height / 2) + ")\"";
    text(x + 34, f.top + f.height / 2, y_title, 12, "middle", rotate.c_str());
}

void Svg::legend(double x, double y,
                 const std::vector<std::pair<std::string, std::string>>& items) {
    for (std::size_t i = 0; i < items.size(); ++i) {
        const double yy = y + 16.0 * static_cast<double>(i);
        line(x, yy - 4, x + 18, yy - 4, items[i].first, 2.5);
        text(x + 24, yy, items[i].second, 11, "start");
    }
}

std::string Svg::str() const {
    return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width_) + "\" height=\"" +
           num(height_) + "\" viewBox=\"0 0 " + num(width_) + " " + num(height_) +
           "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" "
           "fill=\"white\"/>\n" +
           body_ + "</svg>\n";
}

std::string palette(std::size_t i) {
    static const std::array<const char*, 10> kColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                         "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                         "#bcbd22", "#17becf"};
    return kColours[i % kColours.size()];
}

std::string heat(double v) {
    v = std::clamp(v, 0.0, 1.0);
    const auto channel = [](double c) { return static_cast<int>(std::lround(255 * c)); };
    const double r = v < 0.5 ? 2 * v : 1.0, b = v < 0.5 ? 1.0 : 2 * (1 - v);
    const double g = 1 - 2 * std::abs(v - 0.5);
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", channel(0.2 + 0.8 * r),
                  channel(0.2 + 0.8 * g), channel(0.2 + 0.8 * b));
    return buffer;
}

}  // namespace server
