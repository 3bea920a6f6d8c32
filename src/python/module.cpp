// python/ owns the pybind11 module `granpack`: packings as numpy arrays, recipes, analysis.
// It may call every layer below the command line (geometry ... protocol, analysis, io, rigidity).
#include "analysis/backbone.hpp"
#include "analysis/bond_order.hpp"
#include "analysis/report.hpp"
#include "geometry/lattice.hpp"
#include "granpack/version.hpp"
#include "io/formats.hpp"
#include "io/formats_picture.hpp"
#include "io/validate.hpp"
#include "md/equilibrium.hpp"
#include "protocol/moduli_check.hpp"
#include "protocol/prepare.hpp"
#include "protocol/recipe.hpp"
#include "protocol/stage.hpp"
#include "protocol/treatment2.hpp"
#include "rigidity/moduli.hpp"
#include "rigidity/rigidity.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>

namespace py = pybind11;
using namespace pybind11::literals;
using nlohmann::json;

namespace granpack::python {

namespace {

/// The Python Packing: the state record plus whether its tangential forces are known (false
/// after reading a text format, so analyze writes M_1, M_2 as None).
struct PyPacking {
    Packing p;
    bool tangential_forces_known = true;
};

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

py::array_t<double> vectors_to_numpy(const std::vector<Vec3>& v) {
    py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i)
        for (int k = 0; k < 3; ++k)
            m(i, k) = v[i][k];
    return a;
}

py::array_t<double> doubles_to_numpy(const std::vector<double>& v) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

template <class T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
    py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

py::array_t<bool> flags_to_numpy(const std::vector<char>& v) {
    py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
    bool* d = a.mutable_data();
    for (std::size_t i = 0; i < v.size(); ++i)
        d[i] = v[i] != 0;
    return a;
}

std::vector<Vec3> numpy_to_vectors(const DoubleArray& a, py::ssize_t rows, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 3 || (rows >= 0 && a.shape(0) != rows))
        throw py::value_error(std::string(name) + " must have shape (" +
                              (rows >= 0 ? std::to_string(rows) : std::string("n")) + ", 3)");
    auto u = a.unchecked<2>();
    std::vector<Vec3> v(static_cast<std::size_t>(a.shape(0)));
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
        v[i] = Vec3(u(i, 0), u(i, 1), u(i, 2));
    return v;
}

std::vector<double> numpy_to_doubles(const DoubleArray& a, py::ssize_t rows, const char* name) {
    if (a.ndim() != 1 || (rows >= 0 && a.shape(0) != rows))
        throw py::value_error(std::string(name) + " must have shape (" +
                              (rows >= 0 ? std::to_string(rows) : std::string("n")) + ",)");
    return std::vector<double>(a.data(), a.data() + a.shape(0));
}

Vec3 numpy_to_vec3(const DoubleArray& a, const char* name) {
    if (a.ndim() != 1 || a.shape(0) != 3)
        throw py::value_error(std::string(name) + " must have 3 entries");
    return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

/// nlohmann::json to plain Python objects (dict, list, float, int, bool, str, None).
py::object to_python(const json& j) {
    switch (j.type()) {
    case json::value_t::object: {
        py::dict d;
        for (auto it = j.begin(); it != j.end(); ++it)
            d[py::str(it.key())] = to_python(it.value());
        return d;
    }
    case json::value_t::array: {
        py::list l;
        for (const auto& x : j)
            l.append(to_python(x));
        return l;
    }
    case json::value_t::string:
        return py::str(j.get<std::string>());
    case json::value_t::boolean:
        return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
        return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
        return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
        return py::float_(j.get<double>());
    default:
        return py::none();
    }
}

/// A Python scalar or sequence to json; infinite floats become "inf" (what RecipeParams reads).
json from_python(const py::handle& h, const std::string& key) {
    if (h.is_none()) return nullptr;
    if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
    if (py::isinstance<py::int_>(h)) return h.cast<long long>();
    if (py::isinstance<py::float_>(h)) {
        const double x = h.cast<double>();
        if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
        return x;
    }
    if (py::isinstance<py::str>(h)) return h.cast<std::string>();
    // A list of numbers: the list fields of stages (pressure_path's pressures).
    if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
        json a = json::array();
        for (const auto& e : h)
            a.push_back(from_python(e, key));
        return a;
    }
    throw py::type_error("parameter '" + key + "': expected a number, a string or a list");
}

json equilibrium_json(const Packing& p) {
    const auto eq = md::check_equilibrium(p);
    json e;
    for (const auto& c : eq.criteria)
        e[c.name] = {{"value", c.value}, {"threshold", c.threshold}, {"met", c.met()}};
    e["all_met"] = eq.all_met();
    return e;
}

/// A packing built or edited in Python enters the library as a file enters the readers:
/// io::validate_packing and the geometric check (interpenetrating or piled-up spheres refused,
/// stale contacts rebuilt with a warning). Errors raise ValueError naming the field.
void check_entry(Packing& p) {
    try {
        io::validate_packing(p, "packing");
        io::check_geometry_on_entry(p, "packing");
    } catch (const io::FileError& e) {
        throw py::value_error(e.what());
    }
}
/// The same for functions that only read: checked on a copy, the caller's packing untouched.
void check_entry(const Packing& p) {
    Packing q = p;
    check_entry(q);
}

/// A shipped recipe by name (A, B, ..., see recipes()) or a TOML file by path.
protocol::Recipe recipe_named(const std::string& name) {
    try {
        return protocol::load_recipe(name);
    } catch (const protocol::RecipeError& e) {
        throw py::value_error(e.what());
    }
}

/// The recipe's run-wide parameters with the keyword overrides (the parameters of
/// protocol/parameters.def); unknown keys raise TypeError, bad values ValueError.
protocol::RecipeParams recipe_params(const protocol::Recipe& recipe, const py::kwargs& overrides) {
    protocol::RecipeParams params = recipe.params();
    json j = json::object();
    for (const auto& [k, v] : overrides) {
        const std::string key = k.cast<std::string>();
        if (!protocol::find_parameter(key))
            throw py::type_error("keyword arguments: field '" + key +
                                 "': unknown parameter (known: " + protocol::parameter_names() +
                                 ")");
        j[key] = from_python(v, key);
    }
    try {
        params.update(j, "keyword arguments");
    } catch (const protocol::RecipeError& e) {
        throw py::value_error(e.what());
    }
    return params;
}

/// Every run parameter of `params` (the keywords run_recipe and equilibrate accept).
json all_parameters(const protocol::RecipeParams& params) {
    json j = json::object();
    for (const auto& d : protocol::parameter_table())
        j[d.name] = d.get(params);
    return j;
}

/// A one-stage recipe that starts from the packing given, its fields checked by the stage's
/// schema (no TOML text in between).
protocol::Recipe one_stage_recipe(const std::string& kind, const py::kwargs& fields) {
    json j = json::object();
    for (const auto& [k, v] : fields) {
        const std::string key = k.cast<std::string>();
        j[key] = from_python(v, key);
    }
    protocol::Recipe r;
    r.name = "python";
    r.source = "python";
    r.origin = "run_stage";
    try {
        r.stages.push_back(protocol::make_stage(kind, j, "run_stage"));
    } catch (const protocol::RecipeError& e) {
        throw py::value_error(e.what());
    }
    return r;
}

json result_json(const protocol::RecipeResult& r) {
    json e;
    for (const auto& c : r.report.criteria)
        e[c.name] = {{"value", c.value}, {"threshold", c.threshold}, {"met", c.met()}};
    e["all_met"] = r.report.all_met();
    return {{"equilibrium", e},
            {"wall_s", r.wall_s},
            {"md_steps", r.md_steps},
            {"max_strain_rate", r.max_strain_rate}};
}

protocol::Hooks hooks_for(const py::object& progress) {
    protocol::Hooks h;
    if (!progress.is_none()) {
        h.progress = [progress](const protocol::Progress& pr) {
            py::gil_scoped_acquire gil;
            progress(py::dict("stage"_a = pr.stage, "phi"_a = pr.phi,
                              "stress_error"_a = pr.stress_error, "kinetic"_a = pr.kinetic,
                              "max_force"_a = pr.max_force, "time"_a = pr.time,
                              "elapsed_s"_a = pr.elapsed_s, "probing"_a = pr.probing));
        };
    }
    return h;
}

std::optional<io::Format> format_arg(const std::optional<std::string>& name) {
    if (!name) return std::nullopt;
    try {
        return io::format_from_name(*name);
    } catch (const io::FileError& e) {
        throw py::value_error(e.what());
    }
}

} // namespace

} // namespace granpack::python

using namespace granpack;
using namespace granpack::python;

PYBIND11_MODULE(_granpack, m) {
    m.doc() = "granpack: assemble, equilibrate and characterise packings of elastic, frictional "
              "spheres (Agnolin & Roux, PRE 76, 061302, 2007). Reduced units: diameter a = 1, "
              "mass of a sphere of diameter 1 = 1, pressure P = 1.";
    m.attr("__version__") = std::string(granpack::version);

    py::register_exception<io::FileError>(m, "FileError", PyExc_OSError);

    py::class_<PyPacking>(m, "Packing",
                          R"(The state of a packing in reduced units (a = 1, m = 1, P = 1).

Arrays are returned as numpy copies: assign to a property to change the packing,
e.g. ``p.positions = p.positions + 0.01`` (positions are wrapped into the cell).)")
        .def(
            py::init([](const DoubleArray& positions, const DoubleArray& radii,
                        const DoubleArray& cell, std::optional<DoubleArray> velocities,
                        std::optional<DoubleArray> angular_velocities, double kappa, double mu,
                        double nu, double zeta, double pressure_kPa) {
                PyPacking pp;
                Packing& p = pp.p;
                p.cell.L = numpy_to_vec3(cell, "cell");
                for (int a = 0; a < 3; ++a)
                    if (!(p.cell.L[a] > 0.0))
                        throw py::value_error("cell lengths must be positive");
                p.r = numpy_to_vectors(positions, -1, "positions");
                const auto n = static_cast<py::ssize_t>(p.r.size());
                for (auto& r : p.r)
                    r = p.cell.wrap(r);
                p.R = numpy_to_doubles(radii, n, "radii");
                for (double R : p.R)
                    if (!(R > 0.0)) throw py::value_error("radii must be positive");
                p.v = velocities ? numpy_to_vectors(*velocities, n, "velocities")
                                 : std::vector<Vec3>(p.r.size(), Vec3::Zero());
                p.omega = angular_velocities
                              ? numpy_to_vectors(*angular_velocities, n, "angular_velocities")
                              : std::vector<Vec3>(p.r.size(), Vec3::Zero());
                p.material = Material{kappa, nu, mu, zeta};
                p.pressure_kPa = pressure_kPa;
                p.recipe = "made in Python";
                return pp;
            }),
            "positions"_a, "radii"_a, "cell"_a, "velocities"_a = py::none(),
            "angular_velocities"_a = py::none(), "kappa"_a = 39000.0, "mu"_a = 0.0, "nu"_a = 0.3,
            "zeta"_a = 0.98, "pressure_kPa"_a = 10.0,
            R"(Packing(positions (n, 3), radii (n,), cell (3,), velocities=None, angular_velocities=None,
        kappa=39000, mu=0, nu=0.3, zeta=0.98, pressure_kPa=10)

A packing without contacts; call rebuild_contacts() to make every overlapping pair a contact.)")
        .def_property_readonly(
            "n", [](const PyPacking& s) { return s.p.size(); }, "number of spheres")
        .def("__len__", [](const PyPacking& s) { return s.p.size(); })
        .def_property_readonly(
            "ids", [](const PyPacking& s) { return to_numpy(sphere_ids(s.p)); },
            "each sphere's id, shape (n,), 1-based: the order it was made or imported in, kept "
            "when a run renumbers the spheres for speed (prepare's renumber_interval)")
        .def_property(
            "positions", [](const PyPacking& s) { return vectors_to_numpy(s.p.r); },
            [](PyPacking& s, const DoubleArray& a) {
                s.p.r = numpy_to_vectors(a, static_cast<py::ssize_t>(s.p.size()), "positions");
                for (auto& r : s.p.r)
                    r = s.p.cell.wrap(r);
            },
            "sphere centres, shape (n, 3), units a, wrapped in the cell")
        .def_property(
            "radii", [](const PyPacking& s) { return doubles_to_numpy(s.p.R); },
            [](PyPacking& s, const DoubleArray& a) {
                s.p.R = numpy_to_doubles(a, static_cast<py::ssize_t>(s.p.size()), "radii");
            },
            "radii, shape (n,), units a (0.5 for the paper's equal spheres)")
        .def_property(
            "velocities", [](const PyPacking& s) { return vectors_to_numpy(s.p.v); },
            [](PyPacking& s, const DoubleArray& a) {
                s.p.v = numpy_to_vectors(a, static_cast<py::ssize_t>(s.p.size()), "velocities");
            },
            "peculiar (non-affine) velocities, shape (n, 3), units a/tau")
        .def_property(
            "angular_velocities", [](const PyPacking& s) { return vectors_to_numpy(s.p.omega); },
            [](PyPacking& s, const DoubleArray& a) {
                s.p.omega =
                    numpy_to_vectors(a, static_cast<py::ssize_t>(s.p.size()), "angular_velocities");
            },
            "angular velocities, shape (n, 3), units 1/tau")
        .def_property(
            "cell", [](const PyPacking& s) { return vectors_to_numpy({s.p.cell.L}).reshape({3}); },
            [](PyPacking& s, const DoubleArray& a) { s.p.cell.L = numpy_to_vec3(a, "cell"); },
            "edge lengths (L_x, L_y, L_z) of the rectangular periodic cell, units a")
        .def_property(
            "cell_rate",
            [](const PyPacking& s) { return vectors_to_numpy({s.p.cell.Ldot}).reshape({3}); },
            [](PyPacking& s, const DoubleArray& a) {
                s.p.cell.Ldot = numpy_to_vec3(a, "cell_rate");
            },
            "dL/dt of the cell, units a/tau")
        .def_property_readonly(
            "contacts",
            [](const PyPacking& s) {
                const auto& c = s.p.contacts;
                py::array_t<int> pairs({static_cast<py::ssize_t>(c.size()), py::ssize_t(2)});
                auto pm = pairs.mutable_unchecked<2>();
                std::vector<double> N(c.size()), h(c.size());
                std::vector<Vec3> T(c.size()), nn(c.size());
                for (std::size_t k = 0; k < c.size(); ++k) {
                    pm(k, 0) = c[k].i;
                    pm(k, 1) = c[k].j;
                    N[k] = c[k].N;
                    h[k] = c[k].h;
                    T[k] = c[k].T;
                    nn[k] = c[k].n;
                }
                return py::dict("pairs"_a = pairs, "normal_force"_a = doubles_to_numpy(N),
                                "tangential_force"_a = vectors_to_numpy(T),
                                "deflection"_a = doubles_to_numpy(h),
                                "normal"_a = vectors_to_numpy(nn));
            },
            R"(dict of numpy arrays, one row per contact: pairs (nc, 2) int with i < j, normal_force N
(nc,) in P a^2, tangential_force T exerted by i on j (nc, 3), deflection h (nc,) in a,
normal (nc, 3) unit vector from i to the nearest image of j)")
        .def(
            "set_contacts",
            [](PyPacking& s, const IntArray& pairs, const DoubleArray& normal_force,
               std::optional<DoubleArray> tangential_force, std::optional<DoubleArray> deflection) {
                if (pairs.ndim() != 2 || pairs.shape(1) != 2)
                    throw py::value_error("pairs must have shape (nc, 2)");
                const py::ssize_t nc = pairs.shape(0);
                const auto N = numpy_to_doubles(normal_force, nc, "normal_force");
                const auto T = tangential_force
                                   ? numpy_to_vectors(*tangential_force, nc, "tangential_force")
                                   : std::vector<Vec3>(nc, Vec3::Zero());
                const auto h = deflection ? numpy_to_doubles(*deflection, nc, "deflection")
                                          : std::vector<double>(nc, 0.0);
                auto u = pairs.unchecked<2>();
                std::vector<ContactState> c(static_cast<std::size_t>(nc));
                const int n = static_cast<int>(s.p.size());
                for (py::ssize_t k = 0; k < nc; ++k) {
                    int i = u(k, 0), j = u(k, 1);
                    if (i < 0 || j < 0 || i >= n || j >= n || i == j)
                        throw py::value_error("contact " + std::to_string(k) +
                                              " names a sphere out of range");
                    Vec3 Tk = T[k];
                    if (i > j) { // stored with i < j: T is the force by i on j, so it flips
                        std::swap(i, j);
                        Tk = -Tk;
                    }
                    c[k].i = i;
                    c[k].j = j;
                    c[k].N = N[k];
                    c[k].T = Tk;
                    c[k].h = h[k];
                    const Vec3 d = s.p.cell.branch(s.p.r[i], s.p.r[j]);
                    c[k].n = d / d.norm();
                }
                s.p.contacts = std::move(c);
                s.tangential_forces_known = tangential_force.has_value();
            },
            "pairs"_a, "normal_force"_a, "tangential_force"_a = py::none(),
            "deflection"_a = py::none(),
            "Replace the contacts: pairs (nc, 2), N (nc,), optional T (nc, 3) and h (nc,); without "
            "T "
            "the tangential forces count as unknown.")
        .def(
            "rebuild_contacts",
            [](PyPacking& s) {
                io::rebuild_contacts(s.p, "packing");
                s.tangential_forces_known = false;
            },
            "Make every overlapping pair a contact with the Hertz force of the material and T = 0.")
        .def_readwrite("tangential_forces_known", &PyPacking::tangential_forces_known,
                       "False when T is not known (packings read from text formats); analyze then "
                       "reports M_1, M_2 as None")
        .def_property(
            "kappa", [](const PyPacking& s) { return s.p.material.kappa; },
            [](PyPacking& s, double x) { s.p.material.kappa = x; }, "stiffness number (Et/P)^(2/3)")
        .def_property(
            "mu", [](const PyPacking& s) { return s.p.material.mu; },
            [](PyPacking& s, double x) { s.p.material.mu = x; },
            "friction coefficient (inf: no sliding)")
        .def_property(
            "nu", [](const PyPacking& s) { return s.p.material.nu; },
            [](PyPacking& s, double x) { s.p.material.nu = x; }, "Poisson ratio")
        .def_property(
            "zeta", [](const PyPacking& s) { return s.p.material.zeta; },
            [](PyPacking& s, double x) { s.p.material.zeta = x; },
            "normal damping, fraction of critical")
        .def_property(
            "pressure_kPa", [](const PyPacking& s) { return s.p.pressure_kPa; },
            [](PyPacking& s, double x) { s.p.pressure_kPa = x; },
            "the physical P the packing stands for, kPa")
        .def_property_readonly(
            "pressure_target", [](const PyPacking& s) { return s.p.pressure_target; },
            "Sigma, the target pressure, units of P")
        .def_property_readonly(
            "seed", [](const PyPacking& s) { return s.p.seed; }, "random seed of the recipe")
        .def_property_readonly(
            "recipe", [](const PyPacking& s) { return s.p.history(); },
            "readable history of how the packing was made (from its stage records)")
        .def_property_readonly(
            "parameters",
            [](const PyPacking& s) {
                return to_python(protocol::to_json(s.p.provenance.parameters));
            },
            "every parameter of the recipe that made it, as a dict")
        .def_property_readonly(
            "stages",
            [](const PyPacking& s) {
                py::list l;
                for (const auto& r : s.p.provenance.stages) {
                    json j = protocol::to_json(r.values);
                    j["recipe"] = r.recipe;
                    j["index"] = r.index;
                    j["kind"] = r.kind;
                    l.append(to_python(j));
                }
                return l;
            },
            "one dict per stage that made the packing: recipe, index, kind and its record")
        .def_property_readonly(
            "time", [](const PyPacking& s) { return s.p.time; }, "simulated time, tau")
        .def_property_readonly(
            "steps", [](const PyPacking& s) { return s.p.steps; }, "MD steps done so far")
        .def_property_readonly(
            "phi", [](const PyPacking& s) { return s.p.phi(); }, "solid fraction")
        .def_property_readonly(
            "volume", [](const PyPacking& s) { return s.p.cell.volume(); }, "cell volume, a^3")
        .def(
            "copy", [](const PyPacking& s) { return s; }, "An independent copy.")
        .def("__repr__", [](const PyPacking& s) {
            return "<granpack.Packing n=" + std::to_string(s.p.size()) +
                   " phi=" + std::to_string(s.p.phi()) +
                   " contacts=" + std::to_string(s.p.contacts.size()) + ">";
        });

    m.def(
        "load",
        [](const std::string& path, std::optional<std::string> format, std::optional<double> kappa,
           std::optional<double> mu, std::optional<double> nu, std::optional<double> pressure_kPa,
           int frame) {
            io::ImportOptions o;
            o.kappa = kappa;
            o.mu = mu;
            o.nu = nu;
            o.pressure_kPa = pressure_kPa;
            o.frame = frame;
            const auto f = format_arg(format);
            io::Imported im = f ? io::read_any(path, *f, o) : io::read_any(path, o);
            return PyPacking{std::move(im.packing), im.tangential_forces_known};
        },
        "path"_a, "format"_a = py::none(), "kappa"_a = py::none(), "mu"_a = py::none(),
        "nu"_a = py::none(), "pressure_kPa"_a = py::none(), "frame"_a = -1,
        R"(Read a packing: granpack .h5, LAMMPS data (.data, .lmp) or dump (.dump, .lammpstrj),
extended XYZ (.xyz, .extxyz). format ("h5", "lammps-data", "lammps-dump", "xyz") overrides the
extension. kappa, mu, nu, pressure_kPa override what the file states; frame picks a snapshot
(-1 the last). Text formats rebuild the contacts from the overlaps (Hertz N, T = 0).
Raises granpack.FileError naming the file and line.)");
    m.def(
        "save",
        [](const PyPacking& s, const std::string& path, std::optional<std::string> format) {
            const auto f = format_arg(format);
            const auto ext = io::format_from_extension(path);
            if (!f && !ext)
                throw py::value_error(path +
                                      ": cannot tell the format from the extension; pass format=");
            io::write_any(path, s.p, f ? *f : *ext);
        },
        "packing"_a, "path"_a, "format"_a = py::none(),
        R"(Write a packing: .h5 (full state), .data/.lmp (LAMMPS atom_style sphere), .dump/.lammpstrj,
.xyz/.extxyz, or .vtu (ParaView: spheres with radius, velocity, coordination, rattler, Q6 and
the contact network). format overrides the extension.)");

    m.def(
        "fcc_lattice",
        [](int k, double phi, double kT, std::uint64_t seed) {
            return PyPacking{fcc_lattice(k, phi, kT, seed), true};
        },
        "k"_a, "phi"_a, "kT"_a = 0.0, "seed"_a = 1,
        "n = 4 k^3 equal spheres of diameter 1 on an FCC lattice at solid fraction phi, Maxwell "
        "velocities at temperature kT.");

    m.def(
        "recipes", [] { return protocol::builtin_recipe_names(); },
        "Names of the recipes shipped with granpack (recipes/*.toml, MODEL.md section 6).");

    m.def(
        "recipe_defaults",
        [](const std::string& recipe) {
            return to_python(all_parameters(recipe_named(recipe).params()));
        },
        "recipe"_a = "A",
        "The run-wide parameters of a recipe (shipped name or TOML path) as a dict: the keywords "
        "run_recipe accepts.");

    m.def(
        "run_recipe",
        [](const std::string& name, std::optional<PyPacking> source, const py::object& progress,
           const py::kwargs& overrides) {
            const protocol::Recipe recipe = recipe_named(name);
            const protocol::RecipeParams params = recipe_params(recipe, overrides);
            if (!recipe.source.empty() && !source)
                throw py::value_error("recipe '" + name + "' starts from a packing of state '" +
                                      recipe.source + "': pass it as source=");
            PyPacking out;
            if (source && !recipe.source.empty()) {
                out = *source;
                out.p.progress = RecipeProgress{};
            }
            out.p.provenance.parameters = params.to_values();
            protocol::RecipeResult r;
            {
                const protocol::Hooks hooks = hooks_for(progress);
                py::gil_scoped_release nogil;
                r = protocol::run_recipe(recipe, params, out.p, hooks);
            }
            return py::make_tuple(out, to_python(result_json(r)));
        },
        "recipe"_a = "A", "source"_a = py::none(), "progress"_a = py::none(),
        R"(run_recipe(recipe="A", source=None, progress=None, **overrides) -> (Packing, dict)

Run a recipe (a shipped name from recipes(), or a TOML file) from its first stage, with any
run-wide parameter of recipe_defaults(recipe) overridden by keyword (n, seed, mu, P_kPa,
kappa, zeta, I_max, max_time, threads, ...). Recipes built on another state (B, C, ...) take
that packing as source. progress(dict) is called at every equilibrium check. Returns the new
packing and {"equilibrium": criteria, "wall_s", "md_steps", "max_strain_rate"}.)");

    m.def(
        "prepare",
        [](const std::string& name, const std::string& out, std::optional<std::string> from_file,
           bool resume, double checkpoint_s, const py::object& progress,
           const py::kwargs& overrides) {
            const protocol::Recipe recipe = recipe_named(name);
            const protocol::RecipeParams params = recipe_params(recipe, overrides);
            try {
                protocol::check_sphere_count(recipe, params);
            } catch (const protocol::RecipeError& e) {
                throw py::value_error(e.what());
            }
            if (!(checkpoint_s >= 0.0))
                throw py::value_error("checkpoint_s: must be a number >= 0 (seconds)");
            protocol::PrepareOptions po;
            po.from = from_file.value_or("");
            po.fresh = !resume;
            po.checkpoint_s = checkpoint_s;
            const protocol::PackingFiles files{io::read_packing, io::write_packing};
            PyPacking r;
            try {
                const protocol::Hooks hooks = hooks_for(progress);
                py::gil_scoped_release nogil;
                r.p = protocol::prepare(recipe, params, out, po, files, hooks);
            } catch (const protocol::RecipeError& e) {
                throw py::value_error(e.what());
            }
            return r;
        },
        "recipe"_a, "out"_a, "from_file"_a = py::none(), "resume"_a = true, "checkpoint_s"_a = 60.0,
        "progress"_a = py::none(),
        R"(prepare(recipe, out, from_file=None, resume=True, checkpoint_s=60, progress=None, **overrides) -> Packing

Prepare a recipe into the HDF5 file `out`, as `granpack prepare` does: run-wide parameters
overridden by keyword (n, seed, ...); a recipe built on another state (C from A, B from D) starts
from from_file, or prepares its source first into OUT.source-STATE.h5 (reused when there).
A checkpoint OUT.checkpoint.h5 is written every checkpoint_s seconds and at every stage end; with
resume=True an existing checkpoint made with the same parameters is resumed (bit for bit the
uninterrupted run), with resume=False it is ignored. An exception raised by progress(dict)
interrupts the run, leaving the checkpoint.)");

    m.def(
        "run_stage",
        [](PyPacking& s, const std::string& kind, const std::string& name,
           const py::object& progress, const py::kwargs& fields) {
            const protocol::Recipe stage = one_stage_recipe(kind, fields);
            const protocol::RecipeParams params = recipe_named(name).params();
            if (s.p.size() > 0) check_entry(s.p); // a lattice stage starts from nothing
            protocol::RecipeResult r;
            {
                const protocol::Hooks hooks = hooks_for(progress);
                py::gil_scoped_release nogil;
                s.p.progress = RecipeProgress{};
                r = protocol::run_recipe(stage, params, s.p, hooks);
            }
            return to_python(result_json(r));
        },
        "packing"_a, "kind"_a, "recipe"_a = "A", "progress"_a = py::none(),
        R"(run_stage(packing, kind, recipe="A", progress=None, **fields) -> dict

One stage (kind: lattice, melt, grow, to_md, expand, mix, set, equilibrate, hold; fields in
docs/STAGES.md) applied in place, with the stage's own fields as keywords and the run-wide
parameters of `recipe`; its record is appended to packing.stages. Unknown kinds or fields and
values out of range raise ValueError naming them.)");

    m.def(
        "equilibrate",
        [](PyPacking& s, const std::string& name, const py::object& progress,
           const py::kwargs& overrides) {
            const protocol::RecipeParams params = recipe_params(recipe_named(name), overrides);
            check_entry(s.p);
            protocol::RecipeResult r;
            {
                const protocol::Hooks hooks = hooks_for(progress);
                py::gil_scoped_release nogil;
                s.p.progress = RecipeProgress{};
                r = protocol::equilibrate(params, s.p, hooks);
            }
            return to_python(result_json(r));
        },
        "packing"_a, "recipe"_a = "A", "progress"_a = py::none(),
        R"(equilibrate(packing, recipe="A", progress=None, **overrides) -> dict

The equilibrate stage alone, in place: stress-controlled MD with the packing's material until
every MODEL.md section 4 criterion holds, with the run-wide parameters of `recipe` overridden by
keyword (max_time, I_max, probe_time, ...).)");

    m.def(
        "analyze",
        [](const PyPacking& s, bool curves, double rattler_tolerance, std::vector<double> dc,
           double fit_h_max, bool treatment_II, bool divalent_list, bool rigidity) {
            check_entry(s.p);
            analysis::Options o;
            o.curves = curves;
            o.rattler_tolerance = rattler_tolerance;
            o.dc = std::move(dc);
            o.fit_h_max = fit_h_max;
            o.divalent_list = divalent_list;
            o.tangential_forces_known = s.tangential_forces_known;
            json r;
            {
                py::gil_scoped_release nogil;
                std::optional<analysis::TreatmentII> t2;
                if (treatment_II) t2 = protocol::treatment_II(s.p, o);
                r = analysis::analyze(s.p, o, t2 ? &*t2 : nullptr);
                r["equilibrium"] = equilibrium_json(s.p);
                if (rigidity) r.update(rigidity::rigidity_json(s.p));
            }
            return to_python(r);
        },
        "packing"_a, "curves"_a = true, "rattler_tolerance"_a = 1e-4,
        "dc"_a = std::vector<double>{1.1, 1.2, 1.3, 1.35, 1.4}, "fit_h_max"_a = 0.05,
        "treatment_II"_a = false, "divalent_list"_a = false, "rigidity"_a = false,
        R"(The analysis report of docs/ANALYSIS.md as a dict (the JSON of granpack analyze --json,
plus "equilibrium"): phi, z, z_star, x0, forces, pair_correlation, z_h, order, motifs, ...
curves=False leaves out the P(f), g(r), z(h) arrays; rigidity=True adds ranks and stiffness.)");

    m.def(
        "moduli",
        [](const PyPacking& s, bool sliding, bool check_md, double strain) {
            rigidity::ModuliOptions o;
            o.sliding = sliding;
            json r;
            {
                py::gil_scoped_release nogil;
                const rigidity::Moduli mo = rigidity::elastic_moduli(s.p, o);
                r = rigidity::to_json(mo);
                if (check_md && mo.solved) {
                    protocol::ModuliCheckOptions co;
                    co.strain = strain;
                    r.update(protocol::to_json(protocol::check_moduli_md(s.p, mo, co), co));
                }
            }
            return to_python(r);
        },
        "packing"_a, "sliding"_a = false, "check_md"_a = false, "strain"_a = 0.0,
        R"(The static elastic tensor of docs/ANALYSIS.md "Elastic moduli" as a dict (the JSON of
granpack moduli --json): {"moduli": {"K1": {"C": 6x6, "B", "G", ...}, "K1_K2": ..., "B", "G",
"G_over_G_voigt", ...}}; sliding=True lets contacts at the Coulomb limit slide; check_md=True
adds the finite-strain MD check ("check_md"; strain 0: automatic).)");

    m.def(
        "backbone",
        [](const PyPacking& s, double rattler_tolerance, int min_contacts) {
            check_entry(s.p);
            const analysis::Backbone b =
                analysis::find_backbone(s.p, rattler_tolerance, min_contacts);
            return py::dict("rattler"_a = flags_to_numpy(b.rattler),
                            "backbone_contacts"_a = to_numpy(b.backbone_contacts),
                            "contact_in_backbone"_a = flags_to_numpy(b.contact_in_backbone),
                            "n_rattlers"_a = b.n_rattlers, "n_contacts"_a = b.n_contacts,
                            "n_backbone_contacts"_a = b.n_backbone_contacts, "z"_a = b.z,
                            "z_star"_a = b.z_star, "x0"_a = b.x0, "mean_force"_a = b.mean_force,
                            "min_contacts"_a = b.min_contacts);
        },
        "packing"_a, "rattler_tolerance"_a = 1e-4, "min_contacts"_a = 0,
        R"(Rattlers and backbone by iterative removal: per-sphere arrays rattler (bool) and
backbone_contacts (int), per-contact contact_in_backbone, and z, z_star, x0.)");

    m.def(
        "bond_order",
        [](const PyPacking& s, double dc) {
            check_entry(s.p);
            analysis::BondOrder b;
            try {
                b = analysis::bond_order(s.p, dc);
            } catch (const std::invalid_argument& e) {
                throw py::value_error(e.what());
            }
            return py::dict("Q4"_a = doubles_to_numpy(b.Q4), "Q6"_a = doubles_to_numpy(b.Q6),
                            "bonds"_a = to_numpy(b.bonds),
                            "crystalline"_a = flags_to_numpy(b.crystalline),
                            "cluster"_a = to_numpy(b.cluster), "Q4_global"_a = b.Q4_global,
                            "Q6_global"_a = b.Q6_global, "Q6_local_mean"_a = b.Q6_local_mean,
                            "x_cr"_a = b.x_cr, "Z"_a = b.Z);
        },
        "packing"_a, "dc"_a = 1.4,
        "Local bond order at cut-off dc (a): per-sphere Q4, Q6, bonds, crystalline flag and "
        "cluster id, and the global Q4, Q6.");

    m.def(
        "render",
        [](const PyPacking& s, const std::string& path, int size, double azimuth,
           double elevation) {
            check_entry(s.p);
            const analysis::Backbone b = analysis::find_backbone(s.p);
            io::RenderOptions o;
            o.size = size;
            o.azimuth_deg = azimuth;
            o.elevation_deg = elevation;
            io::write_png(path, io::render_packing(s.p, b.backbone_contacts, b.rattler, o));
        },
        "packing"_a, "path"_a, "size"_a = 800, "azimuth"_a = 35.0, "elevation"_a = 25.0,
        "Write a PNG picture of the packing, spheres coloured by coordination, rattlers grey.");
}
