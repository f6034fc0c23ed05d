#pragma once
// Just enough SVG for the lab's report figures: maps with trajectories, line charts with axes,
// units and legends, and heat maps.
#include <string>
#include <utility>
#include <vector>

#include "sim/world.hpp"

namespace server {

// A linear map from data coordinates to a pixel rectangle (SVG y grows downwards).
struct PlotArea {
    double x0, x1, y0, y1;            // data range
    double left, top, width, height;  // pixels
    double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
    double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

class Svg {
public:
    Svg(double width, double height);
    void text(double x, double y, const std::string& s, int size = 12,
              const char* anchor = "middle", const char* extra = "");
    void line(double x1, double y1, double x2, double y2, const std::string& colour,
              double width = 1, const char* dash = "");
    void rect(double x, double y, double w, double h, const std::string& fill,
              const char* stroke = "none", double opacity = 1);
    void polyline(const PlotArea& f, const std::vector<sim::Vec2>& points,
                  const std::string& colour, double width = 1, const char* dash = "");
    // An arrow head at the last point of `points`, pointing along the last step.
    void arrow_head(const PlotArea& f, const std::vector<sim::Vec2>& points,
                    const std::string& colour);
    // Walls and obstacles of `world`, in `f`.
    void world(const PlotArea& f, const sim::WorldDef& world);
    // Axes on the edges of `f` with about `ticks` labelled ticks and the axis titles.
    void axes(const PlotArea& f, const std::string& x_title, const std::string& y_title,
              int ticks = 5);
    // Axes whose x is categorical: `categories` labelled at x = 0, 1, ... (f's x range should be
    // -0.5 .. n - 0.5), y as axes() draws it.
    void category_axes(const PlotArea& f, const std::vector<std::string>& categories,
                       const std::string& y_title, int ticks = 5);
    // A second y axis on the right edge (for a second series in another unit).
    void right_axis(const PlotArea& f, const std::string& y_title, int ticks = 5);
    // Legend entries (colour, label) stacked from (x, y).
    void legend(double x, double y, const std::vector<std::pair<std::string, std::string>>& items);
    std::string str() const;

private:
    // The y axis on the left edge: ticks, labels and the title.
    void left_axis(const PlotArea& f, const std::string& y_title, int ticks);

    double width_, height_;
    std::string body_;
};

// The i-th of 10 distinguishable colours.
std::string palette(std::size_t i);

// A colour for a value in [0, 1] (blue - white - red).
std::string heat(double v);

}  // namespace server
