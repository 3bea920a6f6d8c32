// io/ owns files: the HDF5 packing file, the exchange formats, and the files granpack ships.
// It may call geometry/ and analysis/.
#include "io/shipped_files.hpp"

#include "io/packing_file.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <stdexcept>

extern char** environ;

namespace granpack::io {

namespace fs = std::filesystem;

namespace {

fs::path executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

} // namespace

fs::path shipped_file(const std::string& relative, const char* env_override) {
    std::vector<fs::path> tried;
    if (env_override)
        if (const char* env = std::getenv(env_override)) tried.emplace_back(env);
    const fs::path dir = executable_dir();
    if (!dir.empty())
        tried.push_back(dir.parent_path() / "share" / "granpack" / fs::path(relative).filename());
#ifdef GRANPACK_SOURCE_DIR
    tried.push_back(fs::path(GRANPACK_SOURCE_DIR) / relative);
#endif
    std::string why = "cannot find the shipped file " + relative + " (looked at:";
    for (const auto& p : tried) {
        if (fs::is_regular_file(p)) return p;
        why += " ";
        why += p.string();
    }
    why += ")";
    if (env_override) {
        why += "; set ";
        why += env_override;
    }
    throw FileError(why);
}

std::string python_interpreter(const std::string& given) {
    if (!given.empty()) return given;
    if (const char* env = std::getenv("GRANPACK_PYTHON")) return env;
    return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

int run_program(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& s : argv)
        args.push_back(const_cast<char*>(s.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
        throw std::runtime_error("cannot run '" + argv[0] + "'");
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) throw std::runtime_error("lost the child '" + argv[0] + "'");
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

} // namespace granpack::io
