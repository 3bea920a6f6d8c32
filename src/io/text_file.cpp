// io/ owns files: the HDF5 packing file (docs/FORMAT.md) and the exchange formats of
// docs/IMPORT_EXPORT.md. It reads and writes Packings and never decides physics.
#include "io/text_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace granpack::io {

TextReader::TextReader(const std::string& path) : path_(path), in_(path) {
    if (!std::filesystem::exists(path)) throw FileError(path + ": no such file");
    if (!in_) throw FileError(path + ": cannot open");
}

bool TextReader::next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
}

std::string TextReader::need(const std::string& what) {
    std::string line;
    if (!next(line)) fail("unexpected end of file, expected " + what);
    return line;
}

void TextReader::fail(const std::string& why) const {
    throw FileError(path_ + ":" + std::to_string(line_) + ": " + why);
}

double TextReader::number(const std::string& token, const std::string& field) const {
    const auto x = to_double(token);
    if (!x) fail(field + " '" + token + "' is not a number");
    if (!std::isfinite(*x)) fail(field + " '" + token + "' is not finite");
    return *x;
}

long TextReader::integer(const std::string& token, const std::string& field) const {
    const auto x = to_long(token);
    if (!x) fail(field + " '" + token + "' is not an integer");
    return *x;
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string t; in >> t;)
        out.push_back(t);
    return out;
}

std::string strip_comment(const std::string& s) {
    const auto k = s.find('#');
    return k == std::string::npos ? s : s.substr(0, k);
}

bool blank(const std::string& s) {
    // every character split() treats as a separator: a line of a lone '\r' (left by "\r\r\n")
    // is blank, not a line of no tokens whose first token is read (found by fuzzing)
    return s.find_first_not_of(" \t\n\v\f\r") == std::string::npos;
}

std::optional<double> to_double(const std::string& t) {
    double x = 0.0;
    const char* end = t.data() + t.size();
    const char* b = t.data();
    if (b != end && *b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, end, x);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    return x;
}

std::optional<long> to_long(const std::string& t) {
    long x = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (ec != std::errc() || ptr != t.data() + t.size()) return std::nullopt;
    return x;
}

void TextWriter::close() {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path_ + ": cannot create the file");
    out.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    if (!out) throw FileError(path_ + ": cannot write");
}

} // namespace granpack::io
