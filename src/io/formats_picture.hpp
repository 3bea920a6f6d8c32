#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, contact/ for contacts rebuilt from overlaps, and analysis/ for the per-sphere fields
// of .vtu and pictures.
#include "geometry/packing.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granpack::io {

/// An RGB picture, 8 bits per channel, rows top to bottom.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb; ///< 3 * width * height
    std::uint8_t* at(int x, int y) { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
    const std::uint8_t* at(int x, int y) const {
        return &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    }
};

/// How render_packing looks at the cell.
struct RenderOptions {
    int size = 800;              ///< width of the picture in pixels (height adds the legend)
    double azimuth_deg = 35.0;   ///< view direction about z, degrees
    double elevation_deg = 25.0; ///< view direction above the xy plane, degrees
    int supersample = 2;         ///< samples per pixel along each axis (anti-aliasing)
    bool cell_edges = true;      ///< draw the 12 edges of the periodic cell
    bool legend = true;          ///< a strip of colour swatches labelled with z and R
};

/// Orthographic picture of the spheres of one periodic cell, each coloured by its coordination
/// number `coordination[i]` (turbo colour map over the range present), rattlers light grey
/// with a dark centre dot, Lambert shading. Every sphere is a disc rasterised with its exact
/// depth sqrt(R^2 - d^2) into a z-buffer: in an orthographic view that is the ray-cast
/// picture, at O(pixels covered) per sphere.
Image render_packing(const Packing& p, const std::vector<int>& coordination,
                     const std::vector<char>& rattler, const RenderOptions& opt = {});

/// Write an 8-bit RGB PNG through libpng; throws FileError naming the file.
void write_png(const std::string& path, const Image& img);

/// Read back an 8-bit RGB or RGBA PNG (alpha dropped), for tests and tools; throws FileError.
Image read_png(const std::string& path);

} // namespace granpack::io
