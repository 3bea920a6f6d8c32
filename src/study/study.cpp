// study/ owns studies of many samples: the task graph, its run over threads or MPI ranks, the
// reuse of finished samples, results.json and the report. It may call protocol/, io/ and below.
#include "study/study.hpp"

#include "protocol/prepare.hpp"

#include "geometry/lattice.hpp"
#include "io/packing_file.hpp"
#include "protocol/parameters.hpp"
#include "protocol/state_name.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#ifdef GRANPACK_HAVE_MPI
#include <mpi.h>
#endif

namespace granpack::study {

namespace fs = std::filesystem;

void write_json_file(const std::string& path, const nlohmann::json& j) {
    const std::string tmp = path + ".tmp";
    std::ofstream(tmp) << j.dump(1) << "\n";
    fs::rename(tmp, path);
}

namespace {

/// A sample's preparation: protocol::prepare into its file with io's files, resuming from its
/// checkpoint; a checkpoint made with other parameters is started over.
Packing prepare_sample(const protocol::Recipe& rec, const protocol::RecipeParams& par,
                       const Sample& s, const std::string& from, bool shared,
                       const SampleWork& work) {
    protocol::PrepareOptions po;
    po.label = s.label;
    po.replace_stale = true;
    po.from = from;
    const protocol::PackingFiles files{io::read_packing, io::write_packing};
    return protocol::prepare(rec, par, s.file, po, files,
                             work.display ? work.display(shared) : protocol::Hooks{});
}

/// One sample, prepared (or reused, or resumed from its checkpoint by protocol::prepare) and
/// analysed (or its analysis reused): what a thread of the threaded run and an MPI rank both
/// run. `from` is the file of its source sample ("" for a state without a source).
SampleResult prepare_and_analyze(const StudyOptions& o, const protocol::Recipe& rec,
                                 const Sample& s, const std::string& from, bool shared,
                                 const SampleWork& work) {
    const auto ts = std::chrono::steady_clock::now();
    protocol::RecipeParams par = rec.params();
    par.n = s.n;
    par.seed = o.seed + static_cast<std::uint64_t>(s.sample - 1);
    par.threads = o.threads;
    Packing p;
    bool reuse = false;
    if (fs::exists(s.file)) {
        p = io::read_packing(s.file);
        // Reuse compares every run parameter, so a file made otherwise is never taken.
        reuse = protocol::same_parameters(p, par);
        if (!reuse) {
            fmt::print(stderr, "{}: {} was made with other parameters: preparing again\n",
                       o.command, s.file);
            fs::remove(s.json);
        }
    }
    if (!reuse) {
        if (work.prepare) {
            p = work.prepare(rec, par, s, from, shared);
        } else {
            p = prepare_sample(rec, par, s, from, shared, work);
        }
        const double prep_wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
        write_json_file(s.file + ".wall.json", {{"prepare_wall_s", prep_wall}});
    }
    if (!fs::exists(s.json)) {
        nlohmann::json r = work.analyze(p);
        r["file"] = s.file;
        r["state"] = s.state;
        r["sample"] = s.sample;
        write_json_file(s.json, r);
    }
    SampleResult out;
    std::ifstream in(s.json);
    out.report = nlohmann::json::parse(in);
    std::ifstream w(s.file + ".wall.json");
    if (w) out.prepare_wall_s = nlohmann::json::parse(w).value("prepare_wall_s", 0.0);
    return out;
}

/// Sample sizes (options.n first) and recipes with the sources they need, sources first. A size
/// that is not 4 k^3 is refused only when some recipe needs the fcc start.
void plan_states(const StudyOptions& o, StudyResults& st,
                 std::map<std::string, protocol::Recipe>& recipes) {
    st.sizes = {o.n};
    for (int n : o.sizes)
        if (std::find(st.sizes.begin(), st.sizes.end(), n) == st.sizes.end()) st.sizes.push_back(n);
    st.requested = std::set<std::string>(o.states.begin(), o.states.end()).size();
    std::function<void(const std::string&)> add = [&](const std::string& s) {
        if (recipes.count(s)) return;
        protocol::Recipe r;
        const auto given = std::find_if(o.recipes.begin(), o.recipes.end(),
                                        [&](const protocol::Recipe& g) { return g.name == s; });
        if (given != o.recipes.end()) {
            r = *given;
        } else {
            try {
                r = protocol::load_recipe(s);
            } catch (const protocol::RecipeError& e) {
                throw StudyError(std::string("--states: ") + e.what());
            }
        }
        recipes[s] = r;
        if (!r.source.empty()) add(r.source);
        st.order.push_back(s);
    };
    for (const auto& s : o.states)
        add(s);
    const bool fcc = std::any_of(recipes.begin(), recipes.end(),
                                 [](const auto& r) { return protocol::needs_fcc_start(r.second); });
    for (std::size_t i = 0; i < st.sizes.size(); ++i) {
        if (st.sizes[i] < 32)
            throw StudyError(fmt::format("{}: {} spheres: at least 32 are needed",
                                         i == 0 ? "--n" : "--sizes", st.sizes[i]));
        if (!fcc) continue;
        try {
            fcc_cells_for(st.sizes[i]);
        } catch (const std::invalid_argument& e) {
            throw StudyError(std::string(i == 0 ? "--n: " : "--sizes: ") + e.what());
        }
    }
}

/// The task graph: every sample of every state at every size, each pointing at its source
/// sample (same n, same index). With existing_only, or when a source sample is missing and
/// cannot be made, a sample whose file is not there is left out.
void plan_samples(const StudyOptions& o, StudyResults& st,
                  const std::map<std::string, protocol::Recipe>& recipes) {
    fs::create_directories(o.out);
    std::map<std::tuple<int, std::string, int>, int> index;
    for (const int n : st.sizes) {
        const fs::path root = n == o.n ? fs::path(o.out) : fs::path(o.out) / fmt::format("n{}", n);
        for (const auto& s : st.order) {
            const std::string stem = protocol::state_file_stem(s);
            fs::create_directories(root / stem);
            const protocol::Recipe& rec = recipes.at(s);
            for (int k = 1; k <= o.samples; ++k) {
                Sample t;
                t.state = s;
                t.n = n;
                t.sample = k;
                const auto base = root / stem / fmt::format("s{}", k);
                t.file = base.string() + ".h5";
                t.json = base.string() + ".json";
                t.label = fmt::format("{} s{}", s, k);
                if (n != o.n) t.label += fmt::format(" n{}", n);
                if (o.existing_only && !fs::exists(t.file)) continue;
                if (!rec.source.empty()) {
                    const auto src = index.find({n, rec.source, k});
                    if (src != index.end())
                        t.source = src->second;
                    else if (!fs::exists(t.file))
                        continue; // its source sample is missing
                }
                index[{n, s, k}] = static_cast<int>(st.samples.size());
                st.samples.push_back(t);
            }
        }
    }
}

/// Which samples are done, failed or taken, and the first failure: the state of a run.
class Schedule {
  public:
    explicit Schedule(const std::vector<Sample>& samples)
        : samples_(samples), done_(samples.size()), failed_(samples.size()),
          claimed_(samples.size()) {}
    /// The next sample whose source is done (-1: none now); a sample whose source failed
    /// fails too. `any_left`: some sample is neither done, failed nor claimed.
    int next_ready(bool& any_left) {
        any_left = false;
        for (std::size_t i = 0; i < samples_.size(); ++i)
            if (open(i)) {
                any_left = true;
                const int src = samples_[i].source;
                if (src >= 0 && failed_[static_cast<std::size_t>(src)]) failed_[i] = 1;
            }
        for (std::size_t i = 0; i < samples_.size(); ++i) {
            const int src = samples_[i].source;
            if (open(i) && (src < 0 || done_[static_cast<std::size_t>(src)]))
                return static_cast<int>(i);
        }
        return -1;
    }
    void claim(int i) { claimed_[static_cast<std::size_t>(i)] = 1; }
    void done(int i) { done_[static_cast<std::size_t>(i)] = 1; }
    void fail(int i, const std::string& what) {
        failed_[static_cast<std::size_t>(i)] = 1;
        if (first_error.empty())
            first_error = samples_[static_cast<std::size_t>(i)].label + ": " + what;
    }
    std::string first_error;

  private:
    bool open(std::size_t i) const { return !done_[i] && !failed_[i] && !claimed_[i]; }
    const std::vector<Sample>& samples_;
    std::vector<char> done_, failed_, claimed_;
};

/// The source file of sample `s` ("" for none).
std::string source_file(const StudyResults& st, const Sample& s) {
    return s.source >= 0 ? st.samples[static_cast<std::size_t>(s.source)].file : std::string();
}

/// `jobs` threads, each taking the next ready sample.
void run_threads(StudyResults& st, const std::map<std::string, protocol::Recipe>& recipes,
                 const SampleWork& work, Schedule& sched,
                 const std::function<std::string()>& elapsed) {
    const StudyOptions& o = st.options;
    std::atomic<int> finished{0};
    std::mutex m;
    std::condition_variable cv;
    auto worker = [&] {
        for (;;) {
            int i = -1;
            {
                std::unique_lock<std::mutex> lk(m);
                for (;;) {
                    bool any_left = false;
                    i = sched.next_ready(any_left);
                    if (!any_left || !sched.first_error.empty()) return;
                    if (i >= 0) {
                        sched.claim(i);
                        break;
                    }
                    cv.wait(lk);
                }
            }
            const Sample& s = st.samples[static_cast<std::size_t>(i)];
            try {
                SampleResult r = prepare_and_analyze(o, recipes.at(s.state), s, source_file(st, s),
                                                     o.jobs > 1, work);
                fmt::print(stderr, "{}: {} done ({}/{}), elapsed {}\n", o.command, s.label,
                           ++finished, st.samples.size(), elapsed());
                std::lock_guard<std::mutex> lk(m);
                st.results[static_cast<std::size_t>(i)] = std::move(r);
                sched.done(i);
            } catch (const std::exception& e) {
                std::lock_guard<std::mutex> lk(m);
                sched.fail(i, e.what());
            }
            cv.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < o.jobs; ++j)
        pool.emplace_back(worker);
    for (auto& th : pool)
        th.join();
}

#ifdef GRANPACK_HAVE_MPI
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
/// when an error leaves run_study before that.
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

/// A worker rank (> 0): receives one sample at a time from rank 0 (state, n, sample index,
/// file paths), prepares and analyses it, and sends the analysis back as a JSON string, until
/// rank 0 says stop.
void mpi_worker(int rank, const StudyOptions& o,
                const std::map<std::string, protocol::Recipe>& recipes, const SampleWork& work) {
    try {
        for (;;) {
            auto msg = poll_message(0, true);
            if (msg->first.MPI_TAG == tag_stop) return;
            const nlohmann::json job = nlohmann::json::parse(msg->second);
            nlohmann::json reply{{"task", job.at("task")}};
            try {
                Sample s;
                s.state = job.at("state").get<std::string>();
                s.n = job.at("n").get<int>();
                s.sample = job.at("sample").get<int>();
                s.file = job.at("file").get<std::string>();
                s.json = job.at("json").get<std::string>();
                s.label = job.at("label").get<std::string>();
                const auto rec = recipes.find(s.state);
                if (rec == recipes.end()) throw std::runtime_error("unknown state " + s.state);
                const SampleResult r = prepare_and_analyze(
                    o, rec->second, s, job.at("from").get<std::string>(), true, work);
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
        fmt::print(stderr, "{}: rank {}: {}\n", o.command, rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

/// Rank 0 schedules: it hands a sample to an idle rank only once the sample's source is done,
/// and gathers the analyses the ranks send back. It also prepares one sample at a time itself,
/// in a second thread (MPI is only called from this one), so that `mpirun -np P` keeps P
/// samples going.
void run_ranks(const MpiRanks& mpi, StudyResults& st,
               const std::map<std::string, protocol::Recipe>& recipes, const SampleWork& work,
               Schedule& sched, const std::function<std::string()>& elapsed,
               StopWorkers& stop_workers) {
    const StudyOptions& o = st.options;
    const int mpi_size = mpi.size;
    int finished = 0;
    std::vector<int> busy(static_cast<std::size_t>(mpi_size), -1); // sample per rank
    std::future<SampleResult> local;
    auto done = [&](int i, int rank, SampleResult r) {
        st.results[static_cast<std::size_t>(i)] = std::move(r);
        sched.done(i);
        fmt::print(stderr, "{}: {} done on rank {} ({}/{}), elapsed {}\n", o.command,
                   st.samples[static_cast<std::size_t>(i)].label, rank, ++finished,
                   st.samples.size(), elapsed());
    };
    try {
        for (;;) {
            bool progressed = false;
            // Hand out what is ready to the idle ranks.
            for (int r = mpi.threads_ok ? 0 : 1; r < mpi_size && sched.first_error.empty(); ++r) {
                if (busy[static_cast<std::size_t>(r)] >= 0) continue;
                bool any_left = false;
                const int i = sched.next_ready(any_left);
                if (i < 0) break;
                sched.claim(i);
                busy[static_cast<std::size_t>(r)] = i;
                const Sample& s = st.samples[static_cast<std::size_t>(i)];
                fmt::print(stderr, "{}: rank {} runs {}\n", o.command, r, s.label);
                if (r == 0) {
                    const protocol::Recipe& rec = recipes.at(s.state);
                    const std::string from = source_file(st, s);
                    local = std::async(std::launch::async, [&o, &rec, &s, from, &work] {
                        return prepare_and_analyze(o, rec, s, from, true, work);
                    });
                } else {
                    const nlohmann::json job{{"task", i},
                                             {"state", s.state},
                                             {"n", s.n},
                                             {"sample", s.sample},
                                             {"file", s.file},
                                             {"json", s.json},
                                             {"from", source_file(st, s)},
                                             {"label", s.label}};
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
                    sched.fail(i, e.what());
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
                    sched.fail(i, "rank " + std::to_string(r) + ": " +
                                      reply.value("error", std::string("failed")));
                }
                progressed = true;
            }
            if (std::all_of(busy.begin(), busy.end(), [](int b) { return b < 0; })) {
                bool any_left = false;
                const int i = sched.next_ready(any_left);
                if (!any_left || !sched.first_error.empty()) break;
                if (i < 0 && sched.first_error.empty()) sched.first_error = "no task can start";
            }
            if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        stop_workers();
    } catch (...) {
        // Ranks still busy would send a reply nobody receives: end them all. Idle ones are
        // told to stop as run_study unwinds.
        if (std::any_of(busy.begin() + 1, busy.end(), [](int b) { return b >= 0; }))
            MPI_Abort(MPI_COMM_WORLD, 1);
        if (busy[0] >= 0) local.wait();
        throw;
    }
}
#endif

} // namespace

#ifdef GRANPACK_HAVE_MPI
MpiRanks::MpiRanks() {
    int provided = MPI_THREAD_SINGLE;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    threads_ok = provided >= MPI_THREAD_FUNNELED;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
}
MpiRanks::~MpiRanks() {
    MPI_Finalize();
}
#else
MpiRanks::MpiRanks() = default;
MpiRanks::~MpiRanks() = default;
#endif

std::optional<StudyResults> run_study(const StudyOptions& options, const SampleWork& work,
                                      const MpiRanks* ranks) {
    // Without ranks, or a singleton of size 1 without mpirun, the run is the threaded one.
    [[maybe_unused]] const int mpi_rank = ranks ? ranks->rank : 0;
    const int mpi_size = ranks ? ranks->size : 1;
    const auto t0 = std::chrono::steady_clock::now();
    StudyResults st;
    st.options = options;
    std::map<std::string, protocol::Recipe> recipes;
    plan_states(options, st, recipes);
#ifdef GRANPACK_HAVE_MPI
    if (mpi_rank > 0) {
        mpi_worker(mpi_rank, options, recipes, work);
        return std::nullopt;
    }
    StopWorkers stop_workers(mpi_size);
#endif
    plan_samples(options, st, recipes);
    st.results.resize(st.samples.size());

    std::string sizes_note;
    for (std::size_t i = 1; i < st.sizes.size(); ++i)
        sizes_note += (i == 1 ? ", also n = " : ", ") + std::to_string(st.sizes[i]);
    if (mpi_size > 1)
        fmt::print(stderr,
                   "{}: {} states ({} requested), {} samples each, n = {}{}, {} MPI ranks "
                   "-> {}\n",
                   options.command, st.order.size(), st.requested, options.samples, options.n,
                   sizes_note, mpi_size, options.out);
    else
        fmt::print(stderr,
                   "{}: {} states ({} requested), {} samples each, n = {}{}, {} job(s) -> "
                   "{}\n",
                   options.command, st.order.size(), st.requested, options.samples, options.n,
                   sizes_note, options.jobs, options.out);

    const std::function<std::string()> elapsed = [&] {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return work.duration ? work.duration(s) : fmt::format("{:.0f}s", s);
    };
    Schedule sched(st.samples);
    if (mpi_size <= 1) run_threads(st, recipes, work, sched, elapsed);
#ifdef GRANPACK_HAVE_MPI
    else
        run_ranks(*ranks, st, recipes, work, sched, elapsed, stop_workers);
#endif
    if (!sched.first_error.empty())
        throw std::runtime_error(options.command + ": " + sched.first_error);
    return st;
}

} // namespace granpack::study
