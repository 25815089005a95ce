#pragma once
// The sweep's line plots (framework/sweep/svg_plot.hpp) as pictures: the same panels, axes,
// ticks, error bars, markers, colours and legend as the SVG, rasterised on an RGB canvas at
// `zoom` pixels per SVG unit with the built-in bitmap font, so a PNG of Figs. 8 and 9 needs no
// plotting library and no SVG renderer.
#include <filesystem>
#include <vector>

#include "components/analysis/raster.hpp"
#include "framework/sweep/svg_plot.hpp"

namespace vb::analysis {

// "#rrggbb" to a colour; throws std::invalid_argument on anything else.
Rgb parse_hex_colour(const char* hex);

RgbImage render_plot(const std::vector<sweep::LinePlot>& panels, int panel_width = 480, int height = 360, int zoom = 2);
// Throws std::runtime_error when the file cannot be written.
void write_plot_png(const std::filesystem::path& path, const std::vector<sweep::LinePlot>& panels, int panel_width = 480,
                    int height = 360, int zoom = 2);

}  // namespace vb::analysis
