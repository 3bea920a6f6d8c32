// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, contact/ for contacts rebuilt from overlaps, and analysis/ for the per-sphere fields
// of .vtu and pictures.
#include "io/formats_picture.hpp"

#include "io/packing_file.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace granpack::io {

namespace {

using RGB = std::array<double, 3>;

/// Google's turbo colour map (polynomial fit by its author), t in [0, 1].
RGB turbo(double t) {
    t = std::clamp(t, 0.0, 1.0);
    const double r =
        0.13572138 +
        t * (4.61539260 +
             t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
    const double g =
        0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 +
                                                              t * (4.27729857 + t * 2.82956604))));
    const double b =
        0.10667330 +
        t * (12.64194608 +
             t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
    return {std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0), std::clamp(b, 0.0, 1.0)};
}

const RGB kRattler{0.80, 0.80, 0.80};
const RGB kBackground{1.0, 1.0, 1.0};

/// 3 x 5 bitmap glyphs, one row per entry, bit 2 the leftmost pixel.
std::array<int, 5> glyph(char c) {
    switch (c) {
    case '0':
        return {7, 5, 5, 5, 7};
    case '1':
        return {2, 6, 2, 2, 7};
    case '2':
        return {7, 1, 7, 4, 7};
    case '3':
        return {7, 1, 7, 1, 7};
    case '4':
        return {5, 5, 7, 1, 1};
    case '5':
        return {7, 4, 7, 1, 7};
    case '6':
        return {7, 4, 7, 5, 7};
    case '7':
        return {7, 1, 1, 1, 1};
    case '8':
        return {7, 5, 7, 5, 7};
    case '9':
        return {7, 5, 7, 1, 7};
    case 'R':
        return {6, 5, 6, 5, 5};
    case 'Z':
        return {7, 1, 2, 4, 7};
    case '=':
        return {0, 7, 0, 7, 0};
    default:
        return {0, 0, 0, 0, 0};
    }
}

/// Frame of the orthographic camera: screen axes u (right), w (up), e toward the viewer.
struct View {
    Vec3 u, w, e;
    double scale = 1.0;        ///< pixels per a
    double x0 = 0.0, y0 = 0.0; ///< screen coordinates (a) of the picture's top-left corner
    double sx(const Vec3& r) const { return (r.dot(u) - x0) * scale; }
    double sy(const Vec3& r) const { return (y0 - r.dot(w)) * scale; }
    double depth(const Vec3& r) const { return -r.dot(e); } ///< larger is farther
};

void put(Image& img, int x, int y, const RGB& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    std::uint8_t* px = img.at(x, y);
    for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
}

void text(Image& img, int x, int y, const std::string& s, int scale, const RGB& c) {
    for (char ch : s) {
        const auto g = glyph(ch);
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col)
                if (g[row] & (4 >> col))
                    for (int a = 0; a < scale; ++a)
                        for (int b = 0; b < scale; ++b)
                            put(img, x + col * scale + b, y + row * scale + a, c);
        x += 4 * scale;
    }
}

void box(Image& img, int x, int y, int w, int h, const RGB& c) {
    for (int a = 0; a < h; ++a)
        for (int b = 0; b < w; ++b)
            put(img, x + b, y + a, c);
}

} // namespace

Image render_packing(const Packing& p, const std::vector<int>& coordination,
                     const std::vector<char>& rattler, const RenderOptions& opt) {
    const std::size_t n = p.size();
    if (coordination.size() != n || rattler.size() != n)
        throw std::invalid_argument(
            "render_packing: coordination and rattler need one entry per sphere");
    const int ss = std::max(1, opt.supersample);
    const int W = std::max(16, opt.size) * ss;

    const double phi = opt.azimuth_deg * M_PI / 180.0, th = opt.elevation_deg * M_PI / 180.0;
    View v;
    v.e = Vec3(std::cos(th) * std::cos(phi), std::cos(th) * std::sin(phi), std::sin(th));
    v.u = Vec3(-std::sin(phi), std::cos(phi), 0.0);
    v.w = v.e.cross(v.u);
    // The picture frames the cell grown by the largest radius (spheres stick out of it).
    const double Rmax = p.max_radius();
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
    for (int c = 0; c < 8; ++c) {
        Vec3 corner;
        for (int a = 0; a < 3; ++a)
            corner[a] = (c >> a & 1) ? p.cell.L[a] + Rmax : -Rmax;
        xmin = std::min(xmin, corner.dot(v.u));
        xmax = std::max(xmax, corner.dot(v.u));
        ymin = std::min(ymin, corner.dot(v.w));
        ymax = std::max(ymax, corner.dot(v.w));
    }
    const double span = std::max(xmax - xmin, ymax - ymin);
    v.scale = 0.94 * W / span;
    v.x0 = 0.5 * (xmin + xmax) - 0.5 * W / v.scale;
    v.y0 = 0.5 * (ymin + ymax) + 0.5 * W / v.scale;
    const int H = W;

    std::vector<float> zbuf(static_cast<std::size_t>(W) * H,
                            std::numeric_limits<float>::infinity());
    std::vector<RGB> colour(static_cast<std::size_t>(W) * H, kBackground);

    int zmin = std::numeric_limits<int>::max(), zmax = std::numeric_limits<int>::min();
    for (std::size_t i = 0; i < n; ++i)
        if (!rattler[i]) {
            zmin = std::min(zmin, coordination[i]);
            zmax = std::max(zmax, coordination[i]);
        }
    auto colour_of = [&](int z) {
        return turbo(zmax > zmin ? 0.1 + 0.8 * double(z - zmin) / double(zmax - zmin) : 0.5);
    };
    // Light from the upper left, in front: view-frame coordinates (u, w, e).
    const Vec3 light = Vec3(-0.45, 0.6, 0.66).normalized();

    for (std::size_t i = 0; i < n; ++i) {
        const double R = p.R[i];
        const double cx = v.sx(p.r[i]), cy = v.sy(p.r[i]), dc = v.depth(p.r[i]);
        const double rp = R * v.scale;
        const RGB base = rattler[i] ? kRattler : colour_of(coordination[i]);
        const int y_lo = std::max(0, static_cast<int>(std::floor(cy - rp)));
        const int y_hi = std::min(H - 1, static_cast<int>(std::ceil(cy + rp)));
        const int x_lo = std::max(0, static_cast<int>(std::floor(cx - rp)));
        const int x_hi = std::min(W - 1, static_cast<int>(std::ceil(cx + rp)));
        for (int py = y_lo; py <= y_hi; ++py) {
            const double dy = (cy - (py + 0.5)) / v.scale;
            for (int px = x_lo; px <= x_hi; ++px) {
                const double dx = (px + 0.5 - cx) / v.scale;
                const double d2 = dx * dx + dy * dy;
                if (d2 >= R * R) continue;
                const double dz = std::sqrt(R * R - d2);
                const auto idx = static_cast<std::size_t>(py) * W + px;
                const float depth = static_cast<float>(dc - dz);
                if (depth >= zbuf[idx]) continue;
                zbuf[idx] = depth;
                const Vec3 normal(dx / R, dy / R, dz / R);
                double shade = 0.3 + 0.7 * std::max(0.0, normal.dot(light));
                // A dark rim separates touching spheres of equal colour.
                if (d2 > 0.88 * R * R) shade *= 0.55;
                RGB c = base;
                if (rattler[i] && d2 < 0.09 * R * R) c = {0.15, 0.15, 0.15};
                for (int k = 0; k < 3; ++k)
                    c[k] *= shade;
                colour[idx] = c;
            }
        }
    }

    if (opt.cell_edges) {
        const double half_width = 0.6 * ss;
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 4; ++c) {
                const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
                Vec3 s = Vec3::Zero();
                s[b1] = (c & 1) ? p.cell.L[b1] : 0.0;
                s[b2] = (c & 2) ? p.cell.L[b2] : 0.0;
                Vec3 t = s;
                t[a] = p.cell.L[a];
                const double len = std::hypot(v.sx(t) - v.sx(s), v.sy(t) - v.sy(s));
                const int steps = std::max(2, static_cast<int>(2.0 * len));
                for (int k = 0; k <= steps; ++k) {
                    const Vec3 r = s + (t - s) * (double(k) / steps);
                    const double x = v.sx(r), y = v.sy(r);
                    const auto d = static_cast<float>(v.depth(r) - 1e-6);
                    for (int py = int(std::floor(y - half_width));
                         py <= int(std::ceil(y + half_width)); ++py)
                        for (int px = int(std::floor(x - half_width));
                             px <= int(std::ceil(x + half_width)); ++px) {
                            if (px < 0 || py < 0 || px >= W || py >= H) continue;
                            if (std::hypot(px + 0.5 - x, py + 0.5 - y) > half_width) continue;
                            const auto idx = static_cast<std::size_t>(py) * W + px;
                            if (d < zbuf[idx]) colour[idx] = {0.1, 0.1, 0.1};
                        }
                }
            }
    }

    // Box filter down to the output size, then the legend strip below the view.
    const int w_out = W / ss;
    const int glyph_scale = std::max(2, w_out / 250);
    const int legend_h = opt.legend ? 9 * glyph_scale : 0;
    Image img;
    img.width = w_out;
    img.height = H / ss + legend_h;
    img.rgb.assign(3 * static_cast<std::size_t>(img.width) * img.height, 255);
    for (int y = 0; y < H / ss; ++y)
        for (int x = 0; x < w_out; ++x) {
            RGB acc{0.0, 0.0, 0.0};
            for (int a = 0; a < ss; ++a)
                for (int b = 0; b < ss; ++b) {
                    const RGB& c = colour[static_cast<std::size_t>(y * ss + a) * W + x * ss + b];
                    for (int k = 0; k < 3; ++k)
                        acc[k] += c[k];
                }
            for (int k = 0; k < 3; ++k)
                acc[k] /= ss * ss;
            put(img, x, y, acc);
        }
    if (opt.legend) {
        const int y = H / ss + 2 * glyph_scale;
        const int sw = 5 * glyph_scale; // swatch size
        const RGB ink{0.1, 0.1, 0.1};
        int x = 2 * glyph_scale;
        text(img, x, y, "Z=", glyph_scale, ink);
        x += 9 * glyph_scale;
        if (zmin <= zmax)
            for (int z = zmin; z <= zmax; ++z) {
                box(img, x, y, sw, sw, colour_of(z));
                x += sw + glyph_scale;
                const std::string label = std::to_string(z);
                text(img, x, y, label, glyph_scale, ink);
                x += static_cast<int>(label.size()) * 4 * glyph_scale + 2 * glyph_scale;
            }
        box(img, x, y, sw, sw, kRattler);
        box(img, x + 2 * glyph_scale, y + 2 * glyph_scale, glyph_scale, glyph_scale,
            {0.15, 0.15, 0.15});
        x += sw + glyph_scale;
        text(img, x, y, "R", glyph_scale, ink);
    }
    return img;
}

void write_png(const std::string& path, const Image& img) {
    png_image im;
    std::memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = static_cast<png_uint_32>(img.width);
    im.height = static_cast<png_uint_32>(img.height);
    im.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&im, path.c_str(), 0, img.rgb.data(), 0, nullptr))
        throw FileError(path + ": cannot write the PNG: " + im.message);
}

Image read_png(const std::string& path) {
    png_image im;
    std::memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path.c_str()))
        throw FileError(path + ": not a readable PNG: " + im.message);
    im.format = PNG_FORMAT_RGB;
    Image img;
    img.width = static_cast<int>(im.width);
    img.height = static_cast<int>(im.height);
    img.rgb.resize(PNG_IMAGE_SIZE(im));
    if (!png_image_finish_read(&im, nullptr, img.rgb.data(), 0, nullptr))
        throw FileError(path + ": cannot decode the PNG: " + im.message);
    return img;
}

} // namespace granpack::io
