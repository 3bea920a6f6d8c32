#include "io/packing_file.hpp"

#include "io/validate.hpp"

#include "granpack/version.hpp"

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <variant>
#include <vector>

namespace granpack::io {

namespace {

// 2: provenance as typed data in /provenance (1: JSON strings in root attributes).
constexpr int kFormatVersion = 2;
/// Rows beyond this are refused before any allocation (a forged extent must not exhaust the
/// memory): 2^26 spheres or contacts, far above any packing granpack makes.
constexpr hsize_t kMaxRows = hsize_t(1) << 26;

/// Closes an HDF5 handle on scope exit.
struct Handle {
    hid_t id = -1;
    herr_t (*close)(hid_t) = nullptr;
    Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() {
        if (id >= 0 && close) close(id);
    }
    operator hid_t() const { return id; }
};

class Writer {
  public:
    Writer(const std::string& path, const std::string& shown) : shown_(shown) {
        fapl_ = H5Pcreate(H5P_FILE_ACCESS);
        file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl_);
        if (file_ < 0) throw FileError(shown_ + ": cannot create the file");
        // No modification times in object headers: equal states give byte-equal files.
        gcpl_ = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_obj_track_times(gcpl_, false);
        dcpl_ = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_obj_track_times(dcpl_, false);
        // Provenance groups keep their attributes in the order written, so a packing read
        // back and written again gives the same values in the same order (and the same bytes).
        ordered_gcpl_ = H5Pcopy(gcpl_);
        H5Pset_attr_creation_order(ordered_gcpl_, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    }
    ~Writer() {
        H5Pclose(ordered_gcpl_);
        H5Pclose(dcpl_);
        H5Pclose(gcpl_);
        if (file_ >= 0) H5Fclose(file_);
        H5Pclose(fapl_);
    }
    hid_t group(const char* name) {
        hid_t g = H5Gcreate2(file_, name, H5P_DEFAULT, gcpl_, H5P_DEFAULT);
        if (g < 0) fail(name);
        groups_.push_back(g);
        return g;
    }
    void close_groups() {
        for (hid_t g : groups_)
            H5Gclose(g);
        groups_.clear();
    }
    template <class T>
    void dataset(hid_t where, const char* name, hid_t type, const T* data, hsize_t rows,
                 hsize_t cols) {
        hsize_t dims[2] = {rows, cols};
        Handle space(H5Screate_simple(cols ? 2 : 1, dims, nullptr), H5Sclose);
        Handle ds(H5Dcreate2(where, name, type, space, H5P_DEFAULT, dcpl_, H5P_DEFAULT), H5Dclose);
        if (ds < 0) fail(name);
        if (rows > 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail(name);
    }
    void vectors(hid_t where, const char* name, const std::vector<Vec3>& v) {
        std::vector<double> flat(3 * v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
            for (int a = 0; a < 3; ++a)
                flat[3 * i + a] = v[i][a];
        dataset(where, name, H5T_NATIVE_DOUBLE, flat.data(), v.size(), 3);
    }
    void attr(hid_t where, const char* name, double x) {
        attr_raw(where, name, H5T_NATIVE_DOUBLE, &x);
    }
    void attr_i64(hid_t where, const char* name, long long x) {
        attr_raw(where, name, H5T_NATIVE_LLONG, &x);
    }
    void attr_u64(hid_t where, const char* name, unsigned long long x) {
        attr_raw(where, name, H5T_NATIVE_ULLONG, &x);
    }
    void attr(hid_t where, const char* name, const std::string& s) {
        Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(type, s.size() + 1);
        H5Tset_strpad(type, H5T_STR_NULLTERM);
        H5Tset_cset(type, H5T_CSET_UTF8);
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        if (a < 0 || H5Awrite(a, type, s.c_str()) < 0) fail(name);
    }
    void attr_bool(hid_t where, const char* name, bool b) {
        // An enum FALSE/TRUE on int8, as h5py writes numpy booleans (it reads them back so).
        Handle type(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose);
        const signed char f = 0, t = 1;
        H5Tenum_insert(type, "FALSE", &f);
        H5Tenum_insert(type, "TRUE", &t);
        const signed char x = b ? 1 : 0;
        attr_raw(where, name, type, &x);
    }
    void attr(hid_t where, const char* name, const std::vector<double>& v) {
        const hsize_t n = v.size();
        Handle space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
        Handle a(H5Acreate2(where, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
        if (a < 0 || (n && H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()) < 0)) fail(name);
    }
    /// One typed attribute per provenance value.
    void value(hid_t where, const NamedValue& nv) {
        const char* name = nv.name.c_str();
        std::visit(
            [&](const auto& x) {
                using T = std::decay_t<decltype(x)>;
                if constexpr (std::is_same_v<T, bool>)
                    attr_bool(where, name, x);
                else if constexpr (std::is_same_v<T, std::int64_t>)
                    attr_i64(where, name, x);
                else if constexpr (std::is_same_v<T, std::uint64_t>)
                    attr_u64(where, name, x);
                else
                    attr(where, name, x);
            },
            nv.value);
    }
    /// A group whose attributes keep their creation order (the provenance).
    hid_t ordered_group(hid_t parent, const std::string& name) {
        hid_t g = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, ordered_gcpl_, H5P_DEFAULT);
        if (g < 0) fail(name.c_str());
        groups_.push_back(g);
        return g;
    }
    hid_t root() const { return file_; }

  private:
    void attr_raw(hid_t where, const char* name, hid_t type, const void* x) {
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle a(H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        if (a < 0 || H5Awrite(a, type, x) < 0) fail(name);
    }
    [[noreturn]] void fail(const char* what) {
        throw FileError(shown_ + ": cannot write '" + what + "'");
    }
    std::string shown_;
    hid_t fapl_ = -1, file_ = -1, gcpl_ = -1, dcpl_ = -1, ordered_gcpl_ = -1;
    std::vector<hid_t> groups_;
};

class Reader {
  public:
    explicit Reader(const std::string& path) : path_(path) {
        if (!std::filesystem::exists(path)) throw FileError(path + ": no such file");
        if (H5Fis_hdf5(path.c_str()) <= 0) throw FileError(path + ": not an HDF5 file");
        std::error_code ec;
        file_bytes_ = std::filesystem::file_size(path, ec);
        if (ec) throw FileError(path + ": cannot read its size: " + ec.message());
        // Strong close: every object still open in the file goes with it, so a damaged file
        // whose error path leaves a handle behind is not kept open (found by fuzzing).
        Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
        H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
        file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
        if (file_ < 0) throw FileError(path + ": cannot open");
    }
    ~Reader() {
        if (file_ >= 0) H5Fclose(file_);
    }
    bool has(const char* obj) const { return H5Lexists(file_, obj, H5P_DEFAULT) > 0; }
    /// Dataset of doubles or integers with the expected column count (0: 1-D) and, unless
    /// expect_rows is -1, the expected row count; returns its rows. Type class, rank and extent
    /// are checked before anything is read or allocated (a rank-3 dataset overflowed dims[2]).
    template <class T>
    std::vector<T> read(const char* name, hid_t type, hsize_t cols, hsize_t& rows,
                        hsize_t expect_rows = hsize_t(-1)) const {
        if (!has_path(name)) fail(name, "missing");
        Handle ds(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
        if (ds < 0) fail(name, "cannot open (not a dataset?)");
        std::size_t element_bytes = 0;
        {
            Handle ftype(H5Dget_type(ds), H5Tclose);
            check_class(name, ftype, H5Tget_class(type) == H5T_INTEGER);
            // A damaged header can declare a number of any size: the library's conversion
            // buffer would follow it (fuzzing: 2 GB allocated inside H5Dread).
            element_bytes = H5Tget_size(ftype);
            if (element_bytes == 0 || element_bytes > 16)
                fail(name, "has elements of " + std::to_string(element_bytes) +
                               " bytes, not a number of at most 16 bytes");
        }
        Handle space(H5Dget_space(ds), H5Sclose);
        if (space < 0) fail(name, "cannot read its shape");
        const std::string shape =
            cols ? "expected shape (rows, " + std::to_string(cols) + ")" : "expected a 1-D array";
        if (H5Sget_simple_extent_type(space) != H5S_SIMPLE)
            fail(name, "is a scalar or empty dataspace, " + shape);
        const int rank = H5Sget_simple_extent_ndims(space);
        if (rank != (cols ? 2 : 1)) fail(name, "has rank " + std::to_string(rank) + ", " + shape);
        hsize_t dims[2] = {0, 0};
        if (H5Sget_simple_extent_dims(space, dims, nullptr) != rank)
            fail(name, "cannot read its shape");
        if (cols && dims[1] != cols)
            fail(name, "has " + std::to_string(dims[1]) + " columns, " + shape);
        rows = dims[0];
        if (expect_rows != hsize_t(-1) && rows != expect_rows)
            fail(name,
                 "has " + std::to_string(rows) + " rows, expected " + std::to_string(expect_rows));
        if (rows > kMaxRows)
            fail(name, "has " + std::to_string(rows) + " rows, more than the " +
                           std::to_string(kMaxRows) + " this reader accepts");
        // A forged extent in a small file must not allocate and fill gigabytes (fuzzing found
        // 10 s spent on one 21 kB file): the values must fit in the file, allowing for
        // compression of up to 64:1.
        const double need = static_cast<double>(rows) * static_cast<double>(cols ? cols : 1) *
                            static_cast<double>(sizeof(T));
        if (need > 64.0 * static_cast<double>(file_bytes_) + 1048576.0)
            fail(name, "declares " + std::to_string(rows) + " rows, more than a file of " +
                           std::to_string(file_bytes_) + " bytes can hold");
        {
            // Chunked storage: libhdf5 allocates a whole chunk to read any part of it, and a
            // chunk's size comes from the (possibly damaged) header, not from the data.
            Handle plist(H5Dget_create_plist(ds), H5Pclose);
            if (plist >= 0 && H5Pget_layout(plist) == H5D_CHUNKED) {
                hsize_t chunk[2] = {0, 0};
                if (H5Pget_chunk(plist, rank, chunk) != rank)
                    fail(name, "has an unreadable chunk layout");
                double bytes = static_cast<double>(element_bytes);
                for (int k = 0; k < rank; ++k)
                    bytes *= static_cast<double>(chunk[k]);
                if (bytes > 64.0 * 1048576.0)
                    fail(name, "is stored in chunks of " + std::to_string(bytes / 1048576.0) +
                                   " MB, more than the 64 MB this reader accepts");
            }
        }
        std::vector<T> out(rows * (cols ? cols : 1));
        if (!out.empty() && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
            fail(name, "cannot read");
        return out;
    }
    std::vector<Vec3> vectors(const char* name, hsize_t expect_rows) const {
        hsize_t rows = 0;
        const auto flat = read<double>(name, H5T_NATIVE_DOUBLE, 3, rows, expect_rows);
        std::vector<Vec3> v(rows);
        for (std::size_t i = 0; i < rows; ++i)
            v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
        return v;
    }
    double attr(const char* obj, const char* name) const {
        double x = 0;
        attr_raw(obj, name, H5T_NATIVE_DOUBLE, &x);
        return x;
    }
    long long attr_i64(const char* obj, const char* name) const {
        long long x = 0;
        attr_raw(obj, name, H5T_NATIVE_LLONG, &x);
        return x;
    }
    unsigned long long attr_u64(const char* obj, const char* name) const {
        unsigned long long x = 0;
        attr_raw(obj, name, H5T_NATIVE_ULLONG, &x);
        return x;
    }
    std::string attr_string(const char* obj, const char* name) const {
        Handle a(open_attr(obj, name), H5Aclose);
        Handle type(H5Aget_type(a), H5Tclose);
        if (H5Tget_class(type) != H5T_STRING) fail(attr_field(obj, name), "is not a string");
        check_one(a, obj, name);
        if (H5Tis_variable_str(type) > 0) {
            char* s = nullptr;
            Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
            H5Tset_size(mem, H5T_VARIABLE);
            if (H5Aread(a, mem, &s) < 0) fail(attr_field(obj, name), "cannot read");
            std::string out = s ? s : "";
            H5free_memory(s);
            return out;
        }
        std::vector<char> buf(H5Tget_size(type) + 1, '\0');
        if (H5Aread(a, type, buf.data()) < 0) fail(attr_field(obj, name), "cannot read");
        return std::string(buf.data());
    }
    [[noreturn]] void fail(const std::string& field, const std::string& why) const {
        throw FileError(path_ + ": field '" + field + "': " + why);
    }
    /// Every attribute of group `obj` as a typed value, by name.
    std::vector<NamedValue> values(const std::string& obj) const {
        if (!has_path(obj.c_str())) fail(obj, "missing group");
        // In the order written where the file kept it (granpack does), else by name.
        std::vector<std::string> names;
        auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
            static_cast<std::vector<std::string>*>(out)->push_back(name);
            return 0;
        };
        hsize_t idx = 0;
        if (H5Aiterate_by_name(file_, obj.c_str(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect,
                               &names, H5P_DEFAULT) < 0) {
            names.clear();
            idx = 0;
            H5Aiterate_by_name(file_, obj.c_str(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect,
                               &names, H5P_DEFAULT);
        }
        std::vector<NamedValue> out;
        for (const auto& n : names)
            out.push_back({n, value(obj, n)});
        return out;
    }
    ProvenanceValue value(const std::string& obj, const std::string& name) const {
        const std::string field = obj + "@" + name;
        Handle a(open_attr(obj.c_str(), name.c_str()), H5Aclose);
        Handle type(H5Aget_type(a), H5Tclose);
        Handle space(H5Aget_space(a), H5Sclose);
        const H5S_class_t shape = H5Sget_simple_extent_type(space);
        switch (H5Tget_class(type)) {
        case H5T_STRING:
            return attr_string(obj.c_str(), name.c_str());
        case H5T_ENUM: {
            check_one(a, obj.c_str(), name.c_str()); // one value: it is read into one variable
            signed char x = 0;
            if (H5Aread(a, H5T_NATIVE_SCHAR, &x) < 0) fail(field, "cannot read");
            return x != 0;
        }
        case H5T_INTEGER:
            check_one(a, obj.c_str(), name.c_str());
            if (H5Tget_sign(type) == H5T_SGN_NONE) {
                unsigned long long x = 0;
                if (H5Aread(a, H5T_NATIVE_ULLONG, &x) < 0) fail(field, "cannot read");
                return static_cast<std::uint64_t>(x);
            } else {
                long long x = 0;
                if (H5Aread(a, H5T_NATIVE_LLONG, &x) < 0) fail(field, "cannot read");
                return static_cast<std::int64_t>(x);
            }
        case H5T_FLOAT: {
            if (shape == H5S_SCALAR) {
                double x = 0.0;
                if (H5Aread(a, H5T_NATIVE_DOUBLE, &x) < 0) fail(field, "cannot read");
                return x;
            }
            std::vector<double> v;
            if (shape == H5S_SIMPLE) {
                v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
                if (!v.empty() && H5Aread(a, H5T_NATIVE_DOUBLE, v.data()) < 0)
                    fail(field, "cannot read");
            }
            return v;
        }
        default:
            fail(field, "is not a string, flag, integer or real");
        }
    }
    /// A flag as attr_bool (and h5py) writes it, read by value().
    bool attr_flag(const char* obj, const char* name) const {
        const ProvenanceValue v = value(obj, name);
        if (const bool* b = std::get_if<bool>(&v)) return *b;
        fail(attr_field(obj, name), "is not a flag (true or false)");
    }
    bool has_attr(const char* obj, const char* name) const {
        return H5Aexists_by_name(file_, obj, name, H5P_DEFAULT) > 0;
    }

  private:
    bool has_path(const char* name) const {
        std::string s(name), acc;
        std::size_t pos = 0;
        while ((pos = s.find('/', pos + 1)) != std::string::npos) {
            if (H5Lexists(file_, s.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
        }
        return H5Lexists(file_, name, H5P_DEFAULT) > 0;
    }
    static std::string attr_field(const char* obj, const char* name) {
        const std::string o(obj);
        return (o == "/" ? "" : o) + "@" + name;
    }
    hid_t open_attr(const char* obj, const char* name) const {
        if (std::string(obj) != "/" && !has_path(obj)) fail(obj, "missing group");
        if (H5Aexists_by_name(file_, obj, name, H5P_DEFAULT) <= 0)
            fail(attr_field(obj, name), "missing");
        const hid_t a = H5Aopen_by_name(file_, obj, name, H5P_DEFAULT, H5P_DEFAULT);
        if (a < 0) fail(attr_field(obj, name), "cannot open");
        return a;
    }
    /// An attribute read into one value must hold exactly one: an array of 1000 values read
    /// into a scalar was a stack buffer overflow.
    void check_one(hid_t a, const char* obj, const char* name) const {
        Handle space(H5Aget_space(a), H5Sclose);
        if (space < 0) fail(attr_field(obj, name), "cannot read its shape");
        const H5S_class_t cls = H5Sget_simple_extent_type(space);
        const hssize_t npoints = H5Sget_simple_extent_npoints(space);
        if (cls == H5S_NULL || npoints != 1)
            fail(attr_field(obj, name), "holds " + std::to_string(npoints < 0 ? 0 : npoints) +
                                            " values, expected a single value");
    }
    /// Integer fields must be stored as integers (a float would be truncated without a word);
    /// real fields take floats or integers (exact up to 2^53).
    void check_class(const std::string& field, hid_t ftype, bool integer) const {
        const H5T_class_t c = H5Tget_class(ftype);
        if (integer && c != H5T_INTEGER)
            fail(field, c == H5T_FLOAT ? "is stored as a floating-point number, expected an integer"
                                       : "is not an integer");
        if (!integer && c != H5T_FLOAT && c != H5T_INTEGER) fail(field, "is not a number");
    }
    void attr_raw(const char* obj, const char* name, hid_t type, void* x) const {
        Handle a(open_attr(obj, name), H5Aclose);
        {
            Handle ftype(H5Aget_type(a), H5Tclose);
            check_class(attr_field(obj, name), ftype, H5Tget_class(type) == H5T_INTEGER);
        }
        check_one(a, obj, name);
        if (H5Aread(a, type, x) < 0) fail(attr_field(obj, name), "cannot read");
    }
    std::string path_;
    hid_t file_ = -1;
    std::uintmax_t file_bytes_ = 0;
};

/// A JSON value of a format-1 file as a typed value: nested objects and arrays of objects
/// become flat names (run.time -> run_time, intervals[k].phi_lo -> intervals_phi_lo[k]).
void flatten(const std::string& name, const nlohmann::json& v, std::vector<NamedValue>& out) {
    if (v.is_boolean()) {
        out.push_back({name, v.get<bool>()});
    } else if (v.is_number_unsigned()) {
        out.push_back({name, v.get<std::uint64_t>()});
    } else if (v.is_number_integer()) {
        out.push_back({name, v.get<std::int64_t>()});
    } else if (v.is_number()) {
        out.push_back({name, v.get<double>()});
    } else if (v.is_string()) {
        out.push_back({name, v.get<std::string>()});
    } else if (v.is_object()) {
        for (const auto& [k, x] : v.items())
            flatten(name.empty() ? k : name + "_" + k, x, out);
    } else if (v.is_array()) {
        std::map<std::string, std::vector<double>> columns;
        std::vector<double> plain;
        for (const auto& e : v) {
            if (e.is_object()) {
                for (const auto& [k, x] : e.items())
                    if (x.is_number() || x.is_boolean())
                        columns[k].push_back(x.is_boolean() ? (x.get<bool>() ? 1.0 : 0.0)
                                                            : x.get<double>());
            } else if (e.is_number()) {
                plain.push_back(e.get<double>());
            }
        }
        if (columns.empty()) out.push_back({name, plain});
        for (auto& [k, c] : columns)
            out.push_back({name + "_" + k, std::move(c)});
    }
}

void read_provenance(const Reader& rd, Packing& p) {
    p.recipe = rd.attr_string("provenance", "origin");
    p.provenance.parameters = rd.values("provenance/parameters");
    const long long count = rd.attr_i64("provenance/stages", "count");
    for (long long k = 0; k < count; ++k) {
        const std::string g = "provenance/stages/" + std::to_string(k);
        StageRecord r;
        r.recipe = rd.attr_string(g.c_str(), "recipe");
        r.index = static_cast<int>(rd.attr_i64(g.c_str(), "index"));
        r.kind = rd.attr_string(g.c_str(), "kind");
        for (auto& nv : rd.values(g))
            if (nv.name != "recipe" && nv.name != "index" && nv.name != "kind")
                r.values.push_back(std::move(nv));
        p.provenance.stages.push_back(std::move(r));
    }
}

/// Format 1: the history as text in @recipe, parameters and stage log as JSON strings. The
/// records get no recipe name (the log did not say which recipe each stage belonged to); the
/// text stays the origin, so history() and the analysis report read as before.
void read_provenance_v1(const Reader& rd, const std::string& path, Packing& p) {
    p.recipe = rd.attr_string("/", "recipe");
    nlohmann::json params, log;
    try {
        params = nlohmann::json::parse(rd.attr_string("/", "parameters"));
        log = nlohmann::json::parse(rd.attr_string("/", "stage_log"));
    } catch (const nlohmann::json::exception& e) { // parse_error, or out_of_range (1e999)
        throw FileError(path + ": field '@parameters' or '@stage_log': not JSON: " + e.what());
    }
    // A damaged file may hold any JSON here (the fuzzer found a stage whose "kind" was a
    // number): every entry must be an object of the expected types, or the file is refused.
    try {
        if (params.is_object())
            for (const auto& [k, v] : params.items())
                flatten(k, v, p.provenance.parameters);
        if (log.is_array())
            for (const auto& e : log) {
                if (!e.is_object())
                    throw FileError(path + ": field '@stage_log': an entry is not an object");
                StageRecord r;
                r.index = e.value("stage", 0);
                r.kind = e.value("kind", std::string());
                nlohmann::json rest = e;
                rest.erase("stage");
                rest.erase("kind");
                flatten("", rest, r.values);
                p.provenance.stages.push_back(std::move(r));
            }
    } catch (const nlohmann::json::exception& e) {
        throw FileError(path +
                        ": field '@parameters' or '@stage_log': unexpected content: " + e.what());
    }
}

/// /series (docs/FORMAT.md): one group per stage series, written only when there is one (files
/// without series keep their bytes).
void write_series(Writer& w, const std::string& path, const std::vector<StageSeries>& all) {
    const hid_t top = w.ordered_group(w.root(), "series");
    w.attr_i64(top, "count", static_cast<long long>(all.size()));
    for (std::size_t k = 0; k < all.size(); ++k) {
        const StageSeries& s = all[k];
        const hid_t g = w.ordered_group(top, std::to_string(k));
        w.attr(g, "recipe", s.recipe);
        w.attr_i64(g, "index", s.index);
        w.attr(g, "kind", s.kind);
        w.attr_i64(g, "record", s.record);
        w.attr_i64(g, "steps", static_cast<long long>(s.steps()));
        std::string names;
        for (const auto& c : s.columns) {
            if (c.values.size() != s.steps() || c.name == "reports" || c.name.empty() ||
                c.name.find_first_of("/ .") != std::string::npos)
                throw FileError(path + ": series " + std::to_string(k) + " column '" + c.name +
                                "' is malformed");
            names += (names.empty() ? "" : " ") + c.name;
            w.dataset(g, c.name.c_str(), H5T_NATIVE_DOUBLE, c.values.data(), c.values.size(), 0);
        }
        w.attr(g, "columns", names);
        // The step reports as one JSON array text (bytes), a dataset: attributes are limited to
        // 64 kB and one report with its curves is tens of kB.
        std::string text = "[";
        for (std::size_t j = 0; j < s.reports.size(); ++j)
            text += (j ? "," : "") + s.reports[j];
        text += "]";
        w.dataset(g, "reports", H5T_NATIVE_UCHAR, text.data(), text.size(), 0);
    }
}

void read_series(const Reader& rd, Packing& p) {
    const long long count = rd.attr_i64("series", "count");
    if (count < 0 || count > 100000)
        rd.fail("series@count", "is " + std::to_string(count) + ", not a series count");
    for (long long k = 0; k < count; ++k) {
        const std::string g = "series/" + std::to_string(k);
        StageSeries s;
        s.recipe = rd.attr_string(g.c_str(), "recipe");
        s.index = static_cast<int>(rd.attr_i64(g.c_str(), "index"));
        s.kind = rd.attr_string(g.c_str(), "kind");
        const long long record = rd.attr_i64(g.c_str(), "record");
        if (record < 0 || record > 1000000)
            rd.fail(g + "@record", "is " + std::to_string(record) + ", not a stage record index");
        s.record = static_cast<int>(record);
        const long long steps = rd.attr_i64(g.c_str(), "steps");
        if (steps < 1 || steps > 1000000)
            rd.fail(g + "@steps", "is " + std::to_string(steps) + ", expected 1 to 1000000");
        std::istringstream names(rd.attr_string(g.c_str(), "columns"));
        for (std::string name; names >> name;) {
            if (name == "reports" || name.find_first_of("/.") != std::string::npos)
                rd.fail(g + "@columns", "names a column '" + name + "'");
            for (const auto& c : s.columns)
                if (c.name == name) rd.fail(g + "@columns", "names '" + name + "' twice");
            const std::string ds = g + "/" + name;
            hsize_t rows = 0;
            SeriesColumn c{name, rd.read<double>(ds.c_str(), H5T_NATIVE_DOUBLE, 0, rows,
                                                 static_cast<hsize_t>(steps))};
            for (double x : c.values)
                if (!std::isfinite(x)) rd.fail(ds, "holds a value that is not finite");
            s.columns.push_back(std::move(c));
        }
        if (s.columns.empty()) rd.fail(g + "@columns", "names no column");
        const std::string rp = g + "/reports";
        hsize_t bytes = 0;
        const auto raw = rd.read<unsigned char>(rp.c_str(), H5T_NATIVE_UCHAR, 0, bytes);
        nlohmann::json reports;
        try {
            reports = nlohmann::json::parse(raw.begin(), raw.end());
        } catch (const nlohmann::json::exception& e) { // parse_error, or out_of_range (1e999)
            rd.fail(rp, std::string("not JSON: ") + e.what());
        }
        if (!reports.is_array() || reports.size() != static_cast<std::size_t>(steps))
            rd.fail(rp, "expected a JSON array of " + std::to_string(steps) + " step reports");
        for (const auto& r : reports) {
            if (!r.is_object()) rd.fail(rp, "a step report is not a JSON object");
            s.reports.push_back(r.dump());
        }
        p.provenance.series.push_back(std::move(s));
    }
}

} // namespace

void write_packing(const std::string& path, const Packing& p) {
    const std::string tmp = path + ".tmp";
    {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        Writer w(tmp, path);
        const hid_t root = w.root();
        w.attr(root, "format", std::string("granpack-packing"));
        w.attr_i64(root, "format_version", kFormatVersion);
        w.attr(root, "granpack_version", std::string(granpack::version));
        w.attr_u64(root, "seed", p.seed);
        // The readable history, for people looking at the file; not read back.
        w.attr(root, "recipe", p.history());
        w.attr(root, "time", p.time);
        w.attr_u64(root, "steps", p.steps);

        const hid_t cell = w.group("cell");
        w.dataset(cell, "L", H5T_NATIVE_DOUBLE, p.cell.L.data(), 3, 0);
        w.dataset(cell, "Ldot", H5T_NATIVE_DOUBLE, p.cell.Ldot.data(), 3, 0);

        const hid_t par = w.group("particles");
        w.vectors(par, "position", p.r);
        w.vectors(par, "velocity", p.v);
        w.vectors(par, "angular_velocity", p.omega);
        w.dataset(par, "radius", H5T_NATIVE_DOUBLE, p.R.data(), p.R.size(), 0);
        // Written when the ids are not 1..n in row order (a checkpoint inside equilibrate, a
        // packing imported with its own LAMMPS ids).
        if (!p.id.empty()) w.dataset(par, "id", H5T_NATIVE_INT64, p.id.data(), p.id.size(), 0);

        const hid_t con = w.group("contacts");
        const std::size_t nc = p.contacts.size();
        std::vector<int> ij(2 * nc);
        std::vector<double> N(nc), h(nc);
        std::vector<Vec3> T(nc), nn(nc);
        for (std::size_t k = 0; k < nc; ++k) {
            ij[2 * k] = p.contacts[k].i;
            ij[2 * k + 1] = p.contacts[k].j;
            N[k] = p.contacts[k].N;
            h[k] = p.contacts[k].h;
            T[k] = p.contacts[k].T;
            nn[k] = p.contacts[k].n;
        }
        w.dataset(con, "pairs", H5T_NATIVE_INT, ij.data(), nc, 2);
        w.dataset(con, "normal_force", H5T_NATIVE_DOUBLE, N.data(), nc, 0);
        w.dataset(con, "deflection", H5T_NATIVE_DOUBLE, h.data(), nc, 0);
        w.vectors(con, "tangential_force", T);
        w.vectors(con, "normal", nn);

        const hid_t mat = w.group("material");
        w.attr(mat, "kappa", p.material.kappa);
        w.attr(mat, "nu", p.material.nu);
        w.attr(mat, "mu", p.material.mu);
        w.attr(mat, "zeta", p.material.zeta);
        // Variants of the tangential law: written only when not the paper's law.
        if (!p.material.paper_tangential_law()) {
            w.attr_bool(mat, "walton", p.material.walton);
            w.attr_bool(mat, "rotate_T", p.material.rotate_T);
            w.attr_bool(mat, "coulomb_total", p.material.coulomb_total);
        }
        w.attr(mat, "pressure_target", p.pressure_target);
        w.attr(mat, "pressure_kPa", p.pressure_kPa);

        const hid_t prog = w.group("progress");
        w.attr_i64(prog, "stage", p.progress.stage);
        w.attr_u64(prog, "stage_steps", p.progress.stage_steps);
        w.attr_i64(prog, "probe_start", p.progress.probe_start);

        const hid_t prov = w.ordered_group(w.root(), "provenance");
        w.attr(prov, "origin", p.recipe);
        const hid_t params = w.ordered_group(prov, "parameters");
        for (const auto& nv : p.provenance.parameters)
            w.value(params, nv);
        const hid_t stages = w.ordered_group(prov, "stages");
        w.attr_i64(stages, "count", static_cast<long long>(p.provenance.stages.size()));
        for (std::size_t k = 0; k < p.provenance.stages.size(); ++k) {
            const StageRecord& r = p.provenance.stages[k];
            const hid_t g = w.ordered_group(stages, std::to_string(k));
            w.attr(g, "recipe", r.recipe);
            w.attr_i64(g, "index", r.index);
            w.attr(g, "kind", r.kind);
            for (const auto& nv : r.values) {
                if (nv.name == "recipe" || nv.name == "index" || nv.name == "kind")
                    throw FileError(path + ": stage record field '" + nv.name + "' is reserved");
                w.value(g, nv);
            }
        }
        if (!p.provenance.series.empty()) write_series(w, path, p.provenance.series);
        w.close_groups();
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp);
        throw FileError(path + ": cannot rename the temporary file: " + ec.message());
    }
}

Packing read_packing(const std::string& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Reader rd(path);
    if (!rd.has("particles") || !rd.has("cell"))
        throw FileError(path + ": not a granpack packing file (no 'particles' or 'cell' group)");
    const std::string fmt = rd.attr_string("/", "format");
    if (fmt != "granpack-packing")
        rd.fail("@format", "is '" + fmt + "', expected granpack-packing");
    const long long ver = rd.attr_i64("/", "format_version");
    if (ver > kFormatVersion)
        rd.fail("@format_version",
                "is " + std::to_string(ver) + ", newer than this granpack reads");
    Packing p;
    p.seed = rd.attr_u64("/", "seed");
    if (ver >= 2)
        read_provenance(rd, p);
    else
        read_provenance_v1(rd, path, p);
    if (rd.has("series")) read_series(rd, p);
    p.time = rd.attr("/", "time");
    p.steps = rd.attr_u64("/", "steps");
    hsize_t rows = 0;
    auto L = rd.read<double>("cell/L", H5T_NATIVE_DOUBLE, 0, rows);
    if (rows != 3) rd.fail("cell/L", "expected 3 lengths");
    auto Ld = rd.read<double>("cell/Ldot", H5T_NATIVE_DOUBLE, 0, rows);
    if (rows != 3) rd.fail("cell/Ldot", "expected 3 rates");
    p.cell.L = Vec3(L[0], L[1], L[2]);
    p.cell.Ldot = Vec3(Ld[0], Ld[1], Ld[2]);
    for (int a = 0; a < 3; ++a)
        if (!(p.cell.L[a] > 0.0)) rd.fail("cell/L", "lengths must be positive");
    p.R = rd.read<double>("particles/radius", H5T_NATIVE_DOUBLE, 0, rows);
    const hsize_t n = rows;
    for (double Ri : p.R)
        if (!(Ri > 0.0)) rd.fail("particles/radius", "radii must be positive");
    p.r = rd.vectors("particles/position", n);
    p.v = rd.vectors("particles/velocity", n);
    p.omega = rd.vectors("particles/angular_velocity", n);
    if (rd.has("particles/id")) { // absent: spheres numbered 1..n in file order
        hsize_t id_rows = 0;
        p.id = rd.read<std::int64_t>("particles/id", H5T_NATIVE_INT64, 0, id_rows, n);
    }

    hsize_t nc = 0;
    auto ij = rd.read<int>("contacts/pairs", H5T_NATIVE_INT, 2, nc);
    auto N = rd.read<double>("contacts/normal_force", H5T_NATIVE_DOUBLE, 0, rows);
    if (rows != nc) rd.fail("contacts/normal_force", "length differs from contacts/pairs");
    auto h = rd.read<double>("contacts/deflection", H5T_NATIVE_DOUBLE, 0, rows);
    if (rows != nc) rd.fail("contacts/deflection", "length differs from contacts/pairs");
    auto T = rd.vectors("contacts/tangential_force", nc);
    auto nn = rd.vectors("contacts/normal", nc);
    p.contacts.resize(nc);
    for (std::size_t k = 0; k < nc; ++k) {
        auto& c = p.contacts[k];
        c.i = ij[2 * k];
        c.j = ij[2 * k + 1];
        if (c.i < 0 || c.j < 0 || c.i >= static_cast<int>(n) || c.j >= static_cast<int>(n) ||
            c.i == c.j)
            rd.fail("contacts/pairs", "row " + std::to_string(k) + " names a sphere out of range");
        c.N = N[k];
        c.h = h[k];
        c.T = T[k];
        c.n = nn[k];
    }
    p.material.kappa = rd.attr("material", "kappa");
    p.material.nu = rd.attr("material", "nu");
    p.material.mu = rd.attr("material", "mu");
    p.material.zeta = rd.attr("material", "zeta");
    if (rd.has_attr("material", "walton")) p.material.walton = rd.attr_flag("material", "walton");
    if (rd.has_attr("material", "rotate_T"))
        p.material.rotate_T = rd.attr_flag("material", "rotate_T");
    if (rd.has_attr("material", "coulomb_total"))
        p.material.coulomb_total = rd.attr_flag("material", "coulomb_total");
    p.pressure_target = rd.attr("material", "pressure_target");
    p.pressure_kPa = rd.attr("material", "pressure_kPa");
    if (!(p.material.kappa > 0.0)) rd.fail("material@kappa", "must be positive");
    if (!(p.material.mu >= 0.0)) rd.fail("material@mu", "must be >= 0");
    const long long stage = rd.attr_i64("progress", "stage");
    if (stage < 0 || stage > 1000000)
        rd.fail("progress@stage", "is " + std::to_string(stage) + ", not a stage index");
    p.progress.stage = static_cast<int>(stage);
    p.progress.stage_steps = rd.attr_u64("progress", "stage_steps");
    p.progress.probe_start = rd.attr_i64("progress", "probe_start");
    // Positions, radii, cell, material and contacts checked as every reader does.
    validate_packing(p, path);
    check_geometry_on_entry(p, path);
    return p;
}

} // namespace granpack::io
