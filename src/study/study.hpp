#pragma once
// study/ owns studies of many samples (`granpack paper`): the task graph in dependency order, its
// run over threads or MPI ranks, the reuse of finished samples, results.json and the report.
// It may call protocol/, io/ and the layers below; how a sample's preparation is shown and how
// it is analysed are its caller's (cli/), handed in as SampleWork.
#include "geometry/packing.hpp"
#include "protocol/recipe.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granpack::study {

/// A study that cannot be planned (unknown state, a size that is not 4 k^3); the message
/// names the option ("--n: ...", "--sizes: ...", "--states: ...").
struct StudyError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct StudyOptions {
    int n = 4000;                                                   ///< spheres per sample
    int samples = 5;                                                ///< samples per state
    std::vector<std::string> states{"A", "A'", "B", "C", "D", "Z"}; ///< sources are added
    std::string out = "paper";                                      ///< the study directory DIR
    int jobs = 1;               ///< samples prepared at once in threads (one per rank under MPI)
    int threads = 1;            ///< OpenMP threads per sample (RecipeParams::threads)
    std::uint64_t seed = 1;     ///< seed of sample 1; sample k uses seed + k - 1
    bool existing_only = false; ///< prepare nothing: only the samples already in DIR
    std::vector<int> sizes;     ///< extra n of the finite-size series (DIR/n<N>/...)
    /// Recipes given as data (`granpack sensitivity`'s variants): a state of `states` with the
    /// name of one of these is that recipe instead of a shipped one or a file; their sources
    /// are loaded by name and shared.
    std::vector<protocol::Recipe> recipes;
    std::string command = "paper"; ///< the command named in progress lines and errors
};

/// One sample of one state at one n: a node of the task graph.
struct Sample {
    std::string state;
    int n = 0;
    int sample = 0;    ///< 1 .. samples
    int source = -1;   ///< index of the sample it starts from (C from A, QS from D), -1: none
    std::string file;  ///< DIR[/n<N>]/<state_file_stem>/s<k>.h5
    std::string json;  ///< its analysis, beside it (.json)
    std::string label; ///< "STATE sK [nN]" in progress lines and messages
};

/// A finished sample: its analysis as written to Sample::json and read back (so NaN reads as
/// null, the same on every path), and the preparation's wall time when the study made it.
struct SampleResult {
    nlohmann::json report;
    std::optional<double> prepare_wall_s;
};

/// The work on one sample, given by the caller.
struct SampleWork {
    /// How a preparation shows its progress and notes (`shared_screen`: several samples run
    /// at once); the study prepares each sample with protocol::prepare and io's files.
    std::function<protocol::Hooks(bool shared_screen)> display;
    /// Unset: that preparation. Set (tests of the scheduling): a stand-in that prepares
    /// `recipe` with `params` into sample.file from the packing in file `from` ("" for a state
    /// without a source) and returns the packing.
    std::function<Packing(const protocol::Recipe& recipe, const protocol::RecipeParams& params,
                          const Sample& sample, const std::string& from, bool shared_screen)>
        prepare;
    /// The analysis of a finished packing (the study adds "file", "state" and "sample").
    std::function<nlohmann::json(const Packing&)> analyze;
    /// A duration as the progress lines write it (the elapsed time in "done" messages).
    std::function<std::string(double seconds)> duration;
};

/// A study run to its end on the scheduling rank.
struct StudyResults {
    StudyOptions options;
    std::vector<int> sizes;            ///< options.n first, then the extra sizes
    std::vector<std::string> order;    ///< states, every source before the states made from it
    std::size_t requested = 0;         ///< distinct states asked for
    std::vector<Sample> samples;       ///< the task graph, in order of `sizes`, then `order`
    std::vector<SampleResult> results; ///< per sample
};

/// The MPI ranks of a study run under mpirun: MPI_Init on construction, MPI_Finalize on
/// destruction (also when an exception unwinds). Without mpirun, or built without MPI, one rank.
/// At most one per process, made and used by the main thread only; only a study makes one.
class MpiRanks {
  public:
    MpiRanks();
    ~MpiRanks();
    MpiRanks(const MpiRanks&) = delete;
    MpiRanks& operator=(const MpiRanks&) = delete;
    int rank = 0, size = 1;
    bool threads_ok = false; ///< MPI_THREAD_FUNNELED: rank 0 may prepare in a second thread
};

/// Plan the study, then prepare (or reuse) and analyse every sample: a sample starts once its
/// source sample is done; a finished file made with the same parameters is reused, and its
/// analysis too when its .json exists. In `jobs` threads, or, built with MPI and run under
/// mpirun with `ranks` of size > 1, over the ranks (rank 0 schedules, prepares one sample at a
/// time itself and gathers). Returns the results on the scheduling rank, nullopt on the others.
/// Throws StudyError for a bad plan and std::runtime_error "paper: LABEL: reason" when a sample
/// fails.
std::optional<StudyResults> run_study(const StudyOptions& options, const SampleWork& work,
                                      const MpiRanks* ranks = nullptr);

/// Write `j` to `path` through `path`.tmp renamed at the end (never a half-written file).
void write_json_file(const std::string& path, const nlohmann::json& j);

} // namespace granpack::study
