// cli/ owns the granpack command line: argument parsing, progress display, summaries and exit
// codes. It may call every other layer.
#include "cli/format_commands.hpp"

#include "analysis/backbone.hpp"
#include "analysis/report.hpp"
#include "cli/commands.hpp"
#include "io/formats.hpp"
#include "io/formats_picture.hpp"
#include "io/shipped_files.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

namespace granpack::cli {

namespace {

namespace fs = std::filesystem;

/// What a text format does not say: the material the packing stands for.
struct MaterialArgs {
    std::optional<double> kappa, nu, P_kPa;
    std::string mu;
    int frame = -1;

    void add(CLI::App* cmd) {
        cmd->add_option("--kappa", kappa, "text inputs: stiffness number (else from the file)")
            ->check(CLI::PositiveNumber);
        cmd->add_option("--mu", mu, "text inputs: friction coefficient, a number or inf");
        cmd->add_option("--nu", nu, "text inputs: Poisson ratio");
        cmd->add_option("--P", P_kPa, "text inputs: pressure in kPa (metadata)")
            ->check(CLI::PositiveNumber);
        cmd->add_option("--frame", frame, "dumps and xyz: snapshot to read (0 first, -1 last)")
            ->capture_default_str();
    }
    io::ImportOptions options() const {
        io::ImportOptions o;
        o.kappa = kappa;
        o.nu = nu;
        o.pressure_kPa = P_kPa;
        o.frame = frame;
        if (!mu.empty()) {
            char* end = nullptr;
            const double x = std::strtod(mu.c_str(), &end);
            if (end == mu.c_str() || *end != '\0' || !(x >= 0.0))
                throw UsageError("--mu: '" + mu + "' is not a number >= 0 or inf");
            o.mu = x;
        }
        return o;
    }
};

io::Format choose_format(const std::string& path, const std::string& given, const char* flag) {
    if (!given.empty()) {
        try {
            return io::format_from_name(given);
        } catch (const io::FileError& e) {
            throw UsageError(std::string(flag) + ": " + e.what());
        }
    }
    const auto f = io::format_from_extension(path);
    if (!f)
        throw UsageError(path + ": cannot tell the format from the extension '" +
                         fs::path(path).extension().string() +
                         "' (known: .h5 .data .lmp .dump .lammpstrj .vtu .xyz .extxyz); use " +
                         flag);
    return *f;
}

/// Any readable packing file; unreadable input is a usage error (exit 2).
io::Imported load(const std::string& path, const std::string& from, const MaterialArgs& m) {
    const io::Format f = choose_format(path, from, "--from");
    if (!io::readable(f))
        throw UsageError(path + ": granpack writes " + io::format_name(f) +
                         " files but does not read them");
    try {
        return io::read_any(path, f, m.options());
    } catch (const io::FileError& e) {
        throw UsageError(e.what());
    }
}

struct ConvertArgs {
    std::string in, out, from, to;
    MaterialArgs material;
} convert_args;

struct PlotArgs {
    std::string in, out, from, python;
    MaterialArgs material;
} plot_args;

struct RenderArgs {
    std::string in, out, from;
    io::RenderOptions options;
    bool no_legend = false, no_cell = false;
    MaterialArgs material;
} render_args;

CLI::App *convert_cmd = nullptr, *plot_cmd = nullptr, *render_cmd = nullptr;

int run_convert() {
    const auto& a = convert_args;
    std::error_code ec;
    if (fs::equivalent(a.in, a.out, ec))
        throw UsageError("convert: output '" + a.out + "' is the input; refusing to overwrite it");
    if (fs::is_directory(a.out)) throw UsageError("convert: output '" + a.out + "' is a directory");
    const io::Format to = choose_format(a.out, a.to, "--to");
    const io::Imported im = load(a.in, a.from, a.material);
    io::write_any(a.out, im.packing, to);
    fmt::print("{} ({}) -> {} ({}): {} spheres, cell {} x {} x {}, {} contacts\n", a.in,
               io::format_name(im.format), a.out, io::format_name(to), im.packing.size(),
               im.packing.cell.L.x(), im.packing.cell.L.y(), im.packing.cell.L.z(),
               im.packing.contacts.size());
    return 0;
}

int run_plot() {
    const auto& a = plot_args;
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec) throw UsageError("--out: cannot create the directory '" + a.out + "': " + ec.message());
    fs::path json_path;
    const std::string ext = fs::path(a.in).extension().string();
    if (ext == ".json" && a.from.empty()) {
        if (!fs::is_regular_file(a.in)) throw UsageError(a.in + ": no such file");
        std::ifstream in(a.in);
        if (!nlohmann::json::accept(in)) throw UsageError(a.in + ": not a JSON file");
        json_path = a.in;
    } else {
        const io::Imported im = load(a.in, a.from, a.material);
        analysis::Options opt;
        opt.curves = true;
        opt.tangential_forces_known = im.tangential_forces_known;
        nlohmann::json report = analysis::analyze(im.packing, opt);
        report["file"] = a.in;
        json_path = fs::path(a.out) / "analysis.json";
        std::ofstream out(json_path);
        out << report.dump(1) << "\n";
        if (!out) throw std::runtime_error(json_path.string() + ": cannot write");
    }
    const std::string python = io::python_interpreter(a.python);
    // A missing script is an installation fault (exit 1), not a usage error.
    const fs::path script = io::shipped_file("scripts/plot.py", "GRANPACK_PLOT_SCRIPT");
    const int rc = io::run_program({python, script.string(), json_path.string(), "--out", a.out});
    if (rc == 3)
        throw std::runtime_error(python + " has no matplotlib: install Debian's python3-matplotlib "
                                          "(apt-get install python3-matplotlib) or pass --python");
    if (rc == 2) throw UsageError(a.in + ": the plotting script could not use this report");
    if (rc != 0)
        throw std::runtime_error("the plotting script failed (exit " + std::to_string(rc) + ")");
    return 0;
}

int run_render() {
    auto& a = render_args;
    const io::Imported im = load(a.in, a.from, a.material);
    const analysis::Backbone bb = analysis::find_backbone(im.packing);
    a.options.legend = !a.no_legend;
    a.options.cell_edges = !a.no_cell;
    const io::Image img =
        io::render_packing(im.packing, bb.backbone_contacts, bb.rattler, a.options);
    io::write_png(a.out, img);
    fmt::print("{}: {} x {} pixels, {} spheres ({} rattlers), z = {:.3f}\n", a.out, img.width,
               img.height, im.packing.size(), bb.n_rattlers, bb.z);
    return 0;
}

} // namespace

void add_format_commands(CLI::App& app) {
    {
        auto& a = convert_args;
        convert_cmd = app.add_subcommand(
            "convert",
            "Convert a packing between formats: .h5, LAMMPS .data/.lmp and "
            ".dump/.lammpstrj, .xyz/.extxyz, and .vtu (write only) (docs/IMPORT_EXPORT.md)");
        convert_cmd->add_option("in", a.in, "input file")->required();
        convert_cmd->add_option("out", a.out, "output file")->required();
        convert_cmd->add_option("--from", a.from,
                                "input format: h5, lammps-data, lammps-dump, xyz");
        convert_cmd->add_option("--to", a.to,
                                "output format: h5, lammps-data, lammps-dump, vtu, xyz");
        a.material.add(convert_cmd);
    }
    {
        auto& a = plot_args;
        plot_cmd = app.add_subcommand(
            "plot", "PNG figures of P(f), g(r), z(h) and the coordination histogram (matplotlib)");
        plot_cmd->add_option("file", a.in, "packing file, or an analysis JSON with curves")
            ->required();
        plot_cmd->add_option("--out", a.out, "output directory")->required();
        plot_cmd->add_option("--from", a.from, "input format when the extension does not tell");
        plot_cmd->add_option("--python", a.python,
                             "Python interpreter with matplotlib (default /usr/bin/python3)");
        a.material.add(plot_cmd);
    }
    {
        auto& a = render_args;
        render_cmd = app.add_subcommand(
            "render", "Picture of the packing: spheres coloured by coordination, rattlers grey");
        render_cmd->add_option("file", a.in, "packing file")->required();
        render_cmd->add_option("--out", a.out, "output PNG")->required();
        render_cmd->add_option("--from", a.from, "input format when the extension does not tell");
        render_cmd->add_option("--size", a.options.size, "picture width in pixels")
            ->check(CLI::Range(64, 8192))
            ->capture_default_str();
        render_cmd->add_option("--azimuth", a.options.azimuth_deg, "view azimuth, degrees")
            ->capture_default_str();
        render_cmd->add_option("--elevation", a.options.elevation_deg, "view elevation, degrees")
            ->check(CLI::Range(-90.0, 90.0))
            ->capture_default_str();
        render_cmd
            ->add_option("--supersample", a.options.supersample, "anti-aliasing samples per axis")
            ->check(CLI::Range(1, 4))
            ->capture_default_str();
        render_cmd->add_flag("--no-legend", a.no_legend, "no colour legend");
        render_cmd->add_flag("--no-cell", a.no_cell, "no cell edges");
        a.material.add(render_cmd);
    }
}

std::optional<int> run_format_commands() {
    if (convert_cmd && convert_cmd->parsed()) return run_convert();
    if (plot_cmd && plot_cmd->parsed()) return run_plot();
    if (render_cmd && render_cmd->parsed()) return run_render();
    return std::nullopt;
}

} // namespace granpack::cli
