#include "cli/paper.hpp"

#include "analysis/report.hpp"
#include "cli/commands.hpp"
#include "cli/prepare.hpp"
#include "cli/progress.hpp"
#include "cli/summary.hpp"
#include "geometry/lattice.hpp"
#include "io/packing_file.hpp"
#include "protocol/recipe.hpp"
#include "rigidity/rigidity.hpp"

#include <fmt/core.h>
#include <functional>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#ifdef GRANPACK_HAVE_MPI
#include <mpi.h>
#endif

namespace granpack::cli {

namespace {

namespace fs = std::filesystem;

struct PaperArgs {
    int n = 4000;
    int samples = 5;
    std::vector<std::string> states{"A", "A'", "B", "C", "D", "Z"};
    std::string out = "paper";
    int jobs = 1;
    int threads = 1;
    std::uint64_t seed = 1;
    bool rigidity = true;
    bool report = true;
    bool existing_only = false;
    std::vector<int> sizes; ///< extra n of the finite-size series (DIR/n<N>/...)
} args;

CLI::App* cmd = nullptr;

std::string dir_name(const std::string& state) {
    std::string s = state;
    for (char& c : s)
        if (c == '\'') c = 'p';
    return s;
}

struct Task {
    std::string state;
    int n = 0;
    int sample = 0;
    int source = -1; ///< index of the task this one starts from
    std::string file, json;
    bool done = false, failed = false, claimed = false;
    nlohmann::json report;                ///< the sample's analysis, once done
    std::optional<double> prepare_wall_s; ///< when this sample was prepared by granpack paper
};

std::string task_label(const Task& t) {
    std::string label = t.state + " s" + std::to_string(t.sample);
    if (t.n != args.n) label += " n" + std::to_string(t.n);
    return label;
}

void write_json(const std::string& path, const nlohmann::json& j) {
    const std::string tmp = path + ".tmp";
    std::ofstream(tmp) << j.dump(1) << "\n";
    fs::rename(tmp, path);
}

/// The quantities of the paper's tables, as paths into an analysis report.
const std::vector<std::pair<std::string, std::vector<std::string>>>& table_keys() {
    static const std::vector<std::pair<std::string, std::vector<std::string>>> k = {
        {"phi", {"phi"}},
        {"z", {"z"}},
        {"z_star", {"z_star"}},
        {"x0", {"x0"}},
        {"x2", {"divalent", "x2"}},
        {"Z2", {"forces", "Z_2"}},
        {"Z5_3", {"forces", "Z_5_3"}},
        {"X1", {"forces", "X_1"}},
        {"M1", {"forces", "M_1"}},
        {"M2", {"forces", "M_2"}},
        {"N2", {"forces", "N_2"}},
        {"N3", {"forces", "N_3"}},
        {"sliding_fraction", {"forces", "sliding_fraction"}},
        {"rigidity_k", {"rigidity", "k"}},
        {"rigidity_h", {"rigidity", "h"}},
        {"delta_phi_rigid", {"delta_phi_rigid"}},
        {"h_over_Nf_backbone", {"rigidity", "h_over_Nf_backbone"}},
        {"divalent_mechanisms", {"rigidity", "divalent_mechanisms"}},
    };
    return k;
}

const nlohmann::json* at_path(const nlohmann::json& j, const std::vector<std::string>& path) {
    const nlohmann::json* cur = &j;
    for (const auto& p : path) {
        if (!cur->is_object() || !cur->contains(p)) return nullptr;
        cur = &(*cur)[p];
    }
    return cur;
}

nlohmann::json stats(const std::vector<double>& x) {
    double m = 0.0;
    for (double v : x)
        m += v;
    m /= x.empty() ? 1.0 : static_cast<double>(x.size());
    double s = 0.0;
    for (double v : x)
        s += (v - m) * (v - m);
    s = x.size() > 1 ? std::sqrt(s / static_cast<double>(x.size() - 1)) : 0.0;
    return {{"mean", m}, {"std", s}, {"samples", x.size()}};
}

nlohmann::json state_results(const std::vector<nlohmann::json>& reports,
                             const std::vector<double>& walls) {
    nlohmann::json out;
    for (const auto& [name, path] : table_keys()) {
        std::vector<double> v;
        for (const auto& r : reports)
            if (const auto* x = at_path(r, path); x && x->is_number())
                v.push_back(x->get<double>());
        if (!v.empty()) out[name] = stats(v);
    }
    // Coordination fractions x_i (I) and the bond-order indicators per d_c.
    for (int i = 0; i < 13; ++i) {
        std::vector<double> v;
        for (const auto& r : reports)
            if (const auto* x = at_path(r, {"coordination", "x_i"});
                x && x->size() > std::size_t(i))
                v.push_back((*x)[i].get<double>());
        if (!v.empty()) out["x_" + std::to_string(i)] = stats(v);
    }
    if (!reports.empty() && reports[0].contains("order"))
        for (const auto& [dc, _] : reports[0]["order"].items())
            for (const char* key : {"Q6_global", "Q6_local_mean", "Q4_local_mean", "x_cr", "Z",
                                    "Z_cr", "Q6_crystalline_mean", "cluster_mass_average"}) {
                std::vector<double> v;
                for (const auto& r : reports)
                    if (const auto* x = at_path(r, {"order", dc, key}); x && x->is_number())
                        v.push_back(x->get<double>());
                if (!v.empty()) out["order"][dc][key] = stats(v);
            }
    // Rigidity verdicts, as the fraction of samples for which they hold.
    for (const char* key : {"identity_holds", "positive_definite"}) {
        std::vector<double> v;
        for (const auto& r : reports)
            if (const auto* x = at_path(r, {"rigidity", key}); x && x->is_boolean())
                v.push_back(x->get<bool>() ? 1.0 : 0.0);
        if (!v.empty()) out[std::string("rigidity_") + key] = stats(v);
    }
    out["wall_s"] = stats(walls);
    return out;
}

/// One sample, prepared (or reused, or resumed from its checkpoint) and analysed (or its
/// analysis reused): what a thread of the threaded path and an MPI rank both run. `from` is the
/// file of its source sample ("" for a state without a source). Returns the analysis as written
/// to t.json and read back (so NaN reads as null, the same on every path).
struct SampleResult {
    nlohmann::json report;
    std::optional<double> prepare_wall_s;
};

SampleResult prepare_and_analyse(const protocol::Recipe& rec, const std::string& state, int n,
                                 int sample, const std::string& file, const std::string& json,
                                 const std::string& from, const std::string& label, bool shared) {
    const auto ts = std::chrono::steady_clock::now();
    protocol::RecipeParams par = rec.params();
    par.n = n;
    par.seed = args.seed + static_cast<std::uint64_t>(sample - 1);
    par.threads = args.threads;
    Packing p;
    bool reuse = false;
    if (fs::exists(file)) {
        p = io::read_packing(file);
        reuse = protocol::same_parameters(p, par);
        if (!reuse) {
            fmt::print(stderr, "paper: {} was made with other parameters: preparing again\n", file);
            fs::remove(json);
        }
    }
    if (!reuse) {
        PrepareOptions po;
        po.label = label;
        po.shared_screen = shared;
        po.replace_stale = true;
        po.from = from;
        p = prepare_to_file(rec, par, file, po);
        const double prep_wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
        write_json(file + ".wall.json", {{"prepare_wall_s", prep_wall}});
    }
    if (!fs::exists(json)) {
        analysis::Options ao;
        ao.curves = true;
        nlohmann::json r = analysis::analyze(p, ao);
        r["file"] = file;
        r["state"] = state;
        r["sample"] = sample;
        r["equilibrium"] = equilibrium_json(p);
        if (args.rigidity) r.update(rigidity::rigidity_json(p));
        write_json(json, r);
    }
    SampleResult out;
    std::ifstream in(json);
    out.report = nlohmann::json::parse(in);
    std::ifstream w(file + ".wall.json");
    if (w) out.prepare_wall_s = nlohmann::json::parse(w).value("prepare_wall_s", 0.0);
    return out;
}

#ifdef GRANPACK_HAVE_MPI
/// MPI for `granpack paper` under mpirun: MPI_Init on construction, MPI_Finalize on
/// destruction (also when an exception leaves run_paper). Only the main thread calls MPI.
struct MpiSession {
    int rank = 0, size = 1;
    bool threads_ok = false; ///< MPI_THREAD_FUNNELED: rank 0 may prepare in a second thread
    MpiSession() {
        int provided = MPI_THREAD_SINGLE;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        threads_ok = provided >= MPI_THREAD_FUNNELED;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    ~MpiSession() { MPI_Finalize(); }
};

enum MpiTag : int { tag_task = 1, tag_stop = 2, tag_result = 3 };

void send_string(const std::string& s, int dest, int tag) {
    MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

/// A message from `source` (or any rank), waited for by polling so that an idle rank does not
/// spin a core the way a blocking MPI_Recv does in Open MPI.
std::optional<std::pair<MPI_Status, std::string>> poll_message(int source, bool wait) {
    for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
            int count = 0;
            MPI_Get_count(&st, MPI_CHAR, &count);
            std::string buf(static_cast<std::size_t>(count), '\0');
            MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            return std::make_pair(st, std::move(buf));
        }
        if (!wait) return std::nullopt;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

/// Rank 0's promise to the worker ranks: each is told to stop once, when the study is over or
/// when an error leaves run_paper before that.
struct StopWorkers {
    int size = 1;
    bool stopped = false;
    void operator()() {
        if (stopped) return;
        stopped = true;
        for (int r = 1; r < size; ++r)
            send_string("", r, tag_stop);
    }
    explicit StopWorkers(int s) : size(s) {}
    StopWorkers(const StopWorkers&) = delete;
    StopWorkers& operator=(const StopWorkers&) = delete;
    ~StopWorkers() { (*this)(); }
};

/// A worker rank (> 0): receives one task at a time from rank 0 (state, n, sample index, file
/// paths), prepares and analyses it with prepare_and_analyse, and sends the analysis back as a
/// JSON string, until rank 0 says stop.
void mpi_worker(int rank, const std::map<std::string, protocol::Recipe>& recipes) {
    try {
        for (;;) {
            auto msg = poll_message(0, true);
            if (msg->first.MPI_TAG == tag_stop) return;
            const nlohmann::json job = nlohmann::json::parse(msg->second);
            nlohmann::json reply{{"task", job.at("task")}};
            try {
                const auto state = job.at("state").get<std::string>();
                const auto rec = recipes.find(state);
                if (rec == recipes.end()) throw std::runtime_error("unknown state " + state);
                const SampleResult r = prepare_and_analyse(
                    rec->second, state, job.at("n").get<int>(), job.at("sample").get<int>(),
                    job.at("file").get<std::string>(), job.at("json").get<std::string>(),
                    job.at("from").get<std::string>(), job.at("label").get<std::string>(), true);
                reply["ok"] = true;
                reply["analysis"] = r.report;
                if (r.prepare_wall_s) reply["prepare_wall_s"] = *r.prepare_wall_s;
            } catch (const std::exception& e) {
                reply["ok"] = false;
                reply["error"] = e.what();
            }
            send_string(reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), 0,
                        tag_result);
        }
    } catch (const std::exception& e) {
        fmt::print(stderr, "paper: rank {}: {}\n", rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}
#endif

} // namespace

void add_paper(CLI::App& app) {
    cmd = app.add_subcommand("paper", "The study of the paper: every sample of every state, "
                                      "analysed; writes DIR/results.json and DIR/report.md");
    cmd->add_option("--n", args.n, "spheres per sample, 4 k^3")->capture_default_str();
    cmd->add_option("--samples", args.samples, "samples per state")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--states", args.states, "states (A, A', B, C, D, Z, QS10, QS100, gas10, ...)")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--out", args.out, "output directory")->capture_default_str();
    cmd->add_option("--jobs", args.jobs,
                    "samples prepared at once (threads; under mpirun each rank runs one)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    cmd->add_option("--threads", args.threads, "OpenMP threads per sample")->capture_default_str();
    cmd->add_option("--seed", args.seed, "seed of sample 1 (sample k uses seed + k - 1)")
        ->capture_default_str();
    cmd->add_option("--sizes", args.sizes,
                    "finite-size series: the same states and samples also at these n "
                    "(DIR/n<N>/<state>/s<k>.h5; results.json `sizes`, figure phi_vs_n.png)")
        ->delimiter(',');
    cmd->add_flag("!--no-rigidity", args.rigidity, "skip the rigidity analysis");
    cmd->add_flag("!--no-report", args.report, "write results.json only");
    cmd->add_flag("--existing-only", args.existing_only,
                  "prepare nothing: analyse and report the samples already in DIR");
}

std::optional<int> run_paper() {
    if (!cmd || !cmd->parsed()) return std::nullopt;
#ifdef GRANPACK_HAVE_MPI
    // Only `granpack paper` initialises MPI; without mpirun this is a singleton of size 1 and
    // the run is the threaded one below.
    MpiSession mpi;
    const int mpi_rank = mpi.rank, mpi_size = mpi.size;
#else
    [[maybe_unused]] const int mpi_rank = 0, mpi_size = 1;
#endif
    const auto t0 = std::chrono::steady_clock::now();
    try {
        fcc_cells_for(args.n);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--n: ") + e.what());
    }
    // The sample sizes: the main n first (DIR/<state>/...), then the finite-size series.
    std::vector<int> sizes{args.n};
    for (int n : args.sizes) {
        try {
            fcc_cells_for(n);
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--sizes: ") + e.what());
        }
        if (std::find(sizes.begin(), sizes.end(), n) == sizes.end()) sizes.push_back(n);
    }
    // Recipes, with the source states they need, sources first.
    std::map<std::string, protocol::Recipe> recipes;
    std::vector<std::string> order;
    std::set<std::string> requested(args.states.begin(), args.states.end());
    std::function<void(const std::string&)> add = [&](const std::string& s) {
        if (recipes.count(s)) return;
        protocol::Recipe r;
        try {
            r = protocol::load_recipe(s);
        } catch (const protocol::RecipeError& e) {
            throw UsageError(std::string("--states: ") + e.what());
        }
        recipes[s] = r;
        if (!r.source.empty()) add(r.source);
        order.push_back(s);
    };
    for (const auto& s : args.states)
        add(s);
#ifdef GRANPACK_HAVE_MPI
    if (mpi_rank > 0) {
        mpi_worker(mpi_rank, recipes);
        return 0;
    }
    StopWorkers stop_workers(mpi_size);
#endif

    fs::create_directories(args.out);
    std::vector<Task> tasks;
    std::map<std::tuple<int, std::string, int>, int> index;
    for (const int n : sizes) {
        const fs::path root =
            n == args.n ? fs::path(args.out) : fs::path(args.out) / ("n" + std::to_string(n));
        for (const auto& s : order) {
            fs::create_directories(root / dir_name(s));
            for (int k = 1; k <= args.samples; ++k) {
                Task t;
                t.state = s;
                t.n = n;
                t.sample = k;
                const auto base = root / dir_name(s) / ("s" + std::to_string(k));
                t.file = base.string() + ".h5";
                t.json = base.string() + ".json";
                if (args.existing_only && !fs::exists(t.file)) continue;
                if (!recipes[s].source.empty()) {
                    const auto src = index.find({n, recipes[s].source, k});
                    if (src != index.end())
                        t.source = src->second;
                    else if (!fs::exists(t.file))
                        continue; // its source sample is missing
                }
                index[{n, s, k}] = static_cast<int>(tasks.size());
                tasks.push_back(t);
            }
        }
    }
    std::string sizes_note;
    for (std::size_t i = 1; i < sizes.size(); ++i)
        sizes_note += (i == 1 ? ", also n = " : ", ") + std::to_string(sizes[i]);
    if (mpi_size > 1)
        fmt::print(stderr,
                   "paper: {} states ({} requested), {} samples each, n = {}{}, {} MPI ranks "
                   "-> {}\n",
                   order.size(), requested.size(), args.samples, args.n, sizes_note, mpi_size,
                   args.out);
    else
        fmt::print(stderr,
                   "paper: {} states ({} requested), {} samples each, n = {}{}, {} job(s) -> "
                   "{}\n",
                   order.size(), requested.size(), args.samples, args.n, sizes_note, args.jobs,
                   args.out);

    std::atomic<int> finished{0};
    std::string first_error;
    auto ready = [&](const Task& t) { return t.source < 0 || tasks[t.source].done; };
    auto elapsed = [&] {
        return format_duration(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    };
    // Progress of every running sample, labelled "STATE sK [nN]" with its stage and ETA:
    // redrawn in place for one job, whole lines every 30 s when samples share the screen.
    auto run_sample = [&](const Task& t, bool shared) {
        return prepare_and_analyse(recipes.at(t.state), t.state, t.n, t.sample, t.file, t.json,
                                   t.source >= 0 ? tasks[t.source].file : std::string(),
                                   task_label(t), shared);
    };
    // The next task whose source sample is done (nullptr: none now); a task whose source
    // failed fails too. `any_left` says whether some task is neither done, failed nor claimed.
    auto next_ready = [&](bool& any_left) -> Task* {
        any_left = false;
        for (auto& x : tasks)
            if (!x.done && !x.failed && !x.claimed) {
                any_left = true;
                if (x.source >= 0 && tasks[x.source].failed) x.failed = true;
            }
        for (auto& x : tasks)
            if (!x.done && !x.failed && !x.claimed && ready(x)) return &x;
        return nullptr;
    };
    auto task_failed = [&](Task& t, const std::string& what) {
        t.failed = true;
        if (first_error.empty()) first_error = task_label(t) + ": " + what;
    };

    if (mpi_size <= 1) {
        std::mutex m;
        std::condition_variable cv;
        auto worker = [&] {
            for (;;) {
                Task* t = nullptr;
                {
                    std::unique_lock<std::mutex> lk(m);
                    for (;;) {
                        bool any_left = false;
                        t = next_ready(any_left);
                        if (!any_left || !first_error.empty()) return;
                        if (t) {
                            t->claimed = true;
                            break;
                        }
                        cv.wait(lk);
                    }
                }
                try {
                    SampleResult r = run_sample(*t, args.jobs > 1);
                    fmt::print(stderr, "paper: {} done ({}/{}), elapsed {}\n", task_label(*t),
                               ++finished, tasks.size(), elapsed());
                    std::lock_guard<std::mutex> lk(m);
                    t->report = std::move(r.report);
                    t->prepare_wall_s = r.prepare_wall_s;
                    t->done = true;
                } catch (const std::exception& e) {
                    std::lock_guard<std::mutex> lk(m);
                    task_failed(*t, e.what());
                }
                cv.notify_all();
            }
        };
        std::vector<std::thread> pool;
        for (int j = 0; j < args.jobs; ++j)
            pool.emplace_back(worker);
        for (auto& th : pool)
            th.join();
    }
#ifdef GRANPACK_HAVE_MPI
    else {
        // Rank 0 schedules: it hands a task to an idle rank only once the task's source sample
        // is done, and gathers the analyses the ranks send back. It also prepares one sample at
        // a time itself, in a second thread (MPI is only called from this one), so that
        // `mpirun -np P` keeps P samples going.
        std::vector<int> busy(static_cast<std::size_t>(mpi_size), -1); // task per rank
        std::future<SampleResult> local;
        auto done = [&](int i, int rank, SampleResult r) {
            Task& t = tasks[static_cast<std::size_t>(i)];
            t.report = std::move(r.report);
            t.prepare_wall_s = r.prepare_wall_s;
            t.done = true;
            fmt::print(stderr, "paper: {} done on rank {} ({}/{}), elapsed {}\n", task_label(t),
                       rank, ++finished, tasks.size(), elapsed());
        };
        try {
            for (;;) {
                bool progressed = false;
                // Hand out what is ready to the idle ranks.
                for (int r = mpi.threads_ok ? 0 : 1; r < mpi_size && first_error.empty(); ++r) {
                    if (busy[static_cast<std::size_t>(r)] >= 0) continue;
                    bool any_left = false;
                    Task* t = next_ready(any_left);
                    if (!t) break;
                    t->claimed = true;
                    const int i = static_cast<int>(t - tasks.data());
                    busy[static_cast<std::size_t>(r)] = i;
                    fmt::print(stderr, "paper: rank {} runs {}\n", r, task_label(*t));
                    if (r == 0) {
                        local = std::async(std::launch::async,
                                           [&run_sample, t] { return run_sample(*t, true); });
                    } else {
                        const nlohmann::json job{
                            {"task", i},
                            {"state", t->state},
                            {"n", t->n},
                            {"sample", t->sample},
                            {"file", t->file},
                            {"json", t->json},
                            {"from", t->source >= 0 ? tasks[t->source].file : std::string()},
                            {"label", task_label(*t)}};
                        send_string(job.dump(), r, tag_task);
                    }
                    progressed = true;
                }
                // Rank 0's own sample.
                if (busy[0] >= 0 &&
                    local.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
                    const int i = busy[0];
                    busy[0] = -1;
                    try {
                        done(i, 0, local.get());
                    } catch (const std::exception& e) {
                        task_failed(tasks[static_cast<std::size_t>(i)], e.what());
                    }
                    progressed = true;
                }
                // The other ranks' samples.
                while (auto msg = poll_message(MPI_ANY_SOURCE, false)) {
                    const int r = msg->first.MPI_SOURCE;
                    const nlohmann::json reply = nlohmann::json::parse(msg->second);
                    const int i = reply.at("task");
                    busy[static_cast<std::size_t>(r)] = -1;
                    if (reply.at("ok").get<bool>()) {
                        SampleResult sr;
                        sr.report = reply.at("analysis");
                        if (reply.contains("prepare_wall_s"))
                            sr.prepare_wall_s = reply["prepare_wall_s"].get<double>();
                        done(i, r, std::move(sr));
                    } else {
                        task_failed(tasks[static_cast<std::size_t>(i)],
                                    "rank " + std::to_string(r) + ": " +
                                        reply.value("error", std::string("failed")));
                    }
                    progressed = true;
                }
                if (std::all_of(busy.begin(), busy.end(), [](int b) { return b < 0; })) {
                    bool any_left = false;
                    const Task* t = next_ready(any_left);
                    if (!any_left || !first_error.empty()) break;
                    if (!t && first_error.empty()) first_error = "no task can start";
                }
                if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            stop_workers();
        } catch (...) {
            // Ranks still busy would send a reply nobody receives: end them all. Idle ones
            // are told to stop as run_paper unwinds.
            if (std::any_of(busy.begin() + 1, busy.end(), [](int b) { return b >= 0; }))
                MPI_Abort(MPI_COMM_WORLD, 1);
            if (busy[0] >= 0) local.wait();
            throw;
        }
    }
#endif
    if (!first_error.empty()) throw std::runtime_error("paper: " + first_error);

    // results.json: per state, each quantity's mean, sample std and sample count; the same per
    // size of the finite-size series under `sizes`.
    auto states_at = [&](int n) {
        nlohmann::json states = nlohmann::json::object();
        for (const auto& s : order) {
            std::vector<nlohmann::json> reports;
            std::vector<double> walls;
            for (const auto& t : tasks)
                if (t.state == s && t.n == n) {
                    reports.push_back(t.report);
                    if (t.prepare_wall_s) walls.push_back(*t.prepare_wall_s);
                }
            states[s] = state_results(reports, walls);
        }
        return states;
    };
    nlohmann::json results;
    results["n"] = args.n;
    results["samples_per_state"] = args.samples;
    results["states"] = states_at(args.n);
    for (std::size_t i = 1; i < sizes.size(); ++i)
        results["sizes"][std::to_string(sizes[i])] = {{"n", sizes[i]},
                                                      {"states", states_at(sizes[i])}};
    const std::string results_path = (fs::path(args.out) / "results.json").string();
    write_json(results_path, results);
    fmt::print("paper: wrote {}\n", results_path);
    if (args.report) {
        const std::string script = std::string(GRANPACK_SOURCE_DIR) + "/scripts/paper_report.py";
        const std::string cmdline = "/usr/bin/python3 '" + script + "' '" + args.out + "' '" +
                                    GRANPACK_SOURCE_DIR + "/data/paper_targets.json'";
        if (std::system(cmdline.c_str()) != 0)
            throw std::runtime_error("paper: the report script failed: " + cmdline);
        fmt::print("paper: wrote {}/report.md\n", args.out);
    }
    return 0;
}

} // namespace granpack::cli
