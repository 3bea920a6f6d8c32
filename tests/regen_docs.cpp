// Rewrites the documentation generated from the code (docs/PARAMETERS.md, docs/STAGES.md) in
// the source tree, or in the folder given as the only argument; prints what changed. The
// Docs.* tests only compare: run this (scripts/regen_docs.sh) when they fail.
#include "generated_docs.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    if (argc > 2) {
        std::fprintf(stderr, "usage: regen_docs [DOCS_DIR] (default: the source tree's docs/)\n");
        return 2;
    }
    const fs::path dir = argc == 2 ? fs::path(argv[1]) : fs::path(GRANPACK_SOURCE_DIR) / "docs";
    for (const auto& doc : granpack::test::generated_docs()) {
        const fs::path path = dir / doc.name;
        std::ifstream in(path, std::ios::binary);
        const std::string old{std::istreambuf_iterator<char>(in), {}};
        if (in.is_open() && old == doc.text) {
            std::printf("%s: up to date\n", path.c_str());
            continue;
        }
        std::ofstream out(path, std::ios::binary);
        out << doc.text;
        if (!out.flush()) {
            std::fprintf(stderr, "regen_docs: cannot write %s\n", path.c_str());
            return 1;
        }
        std::printf("%s: rewritten\n", path.c_str());
    }
    return 0;
}
