#pragma once
// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics. It may call
// geometry/, and analysis/ for contacts rebuilt from overlaps and the per-sphere fields of .vtu.
#include "io/packing_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace granpack::io {

/// The one line reader of the text formats (LAMMPS data and dump, extended XYZ): it counts
/// lines and names file, line and field in every error, "FILE:LINE: reason" (FileError).
class TextReader {
  public:
    /// FileError "FILE: no such file" or "FILE: cannot open".
    explicit TextReader(const std::string& path);
    /// The next line without its end of line (a trailing '\r' is dropped); false at the end.
    bool next(std::string& line);
    /// The next line; at the end of the file, fails with "unexpected end of file, expected WHAT".
    std::string need(const std::string& what);
    /// Throws FileError "FILE:LINE: why" for the line read last.
    [[noreturn]] void fail(const std::string& why) const;
    /// `token` as a finite double, else fails with "FIELD 'token' is not a number" (or "is not
    /// finite"). Locale-independent and correctly rounded, so written numbers read back exact.
    double number(const std::string& token, const std::string& field) const;
    /// `token` as an integer, else fails with "FIELD 'token' is not an integer".
    long integer(const std::string& token, const std::string& field) const;
    const std::string& path() const { return path_; }
    long line_number() const { return line_; }

  private:
    std::string path_;
    std::ifstream in_;
    long line_ = 0;
};

/// The whitespace-separated tokens of `s`.
std::vector<std::string> split(const std::string& s);
/// `s` up to its first '#'.
std::string strip_comment(const std::string& s);
/// Only whitespace (space, tab, \r, \n, \v, \f) or nothing: exactly the lines split() makes empty.
bool blank(const std::string& s);
/// The whole token as a double (a leading '+', inf and nan accepted); nullopt otherwise.
std::optional<double> to_double(const std::string& token);
/// The whole token as an integer; nullopt otherwise.
std::optional<long> to_long(const std::string& token);

/// A text file built in memory and written at once by close(), so a failed export leaves no
/// half-written file behind the error (FileError naming the file).
class TextWriter {
  public:
    explicit TextWriter(const std::string& path) : path_(path) {}
    template <class... T>
    void operator()(fmt::format_string<T...> f, T&&... args) {
        fmt::format_to(std::back_inserter(buf_), f, std::forward<T>(args)...);
    }
    void close();

  private:
    std::string path_;
    fmt::memory_buffer buf_;
};

} // namespace granpack::io
