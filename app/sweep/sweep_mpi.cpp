#include "app/sweep/sweep_mpi.hpp"

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef MAGCHAIN_HAVE_MPI
#include <mpi.h>
#endif

namespace magchain {

namespace {
const char* const kRankVariables[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"};
}  // namespace

bool launched_by_mpi() {
  for (const char* v : kRankVariables)
    if (std::getenv(v)) return true;
  return false;
}

int launcher_rank() {
  for (const char* v : kRankVariables)
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return 0;
}

#ifdef MAGCHAIN_HAVE_MPI

bool built_with_mpi() { return true; }

namespace {
constexpr int kTagAssign = 1, kTagOutcome = 2, kTagStop = 3;

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

// Short sleeps between polls: a trial lasts milliseconds (stokes) to hours (sph).
void pause() { std::this_thread::sleep_for(std::chrono::microseconds(100)); }

class MpiTrialPool : public TrialPool {
 public:
  MpiTrialPool(LocalTrialPool& local, const std::vector<int>& slots) : local_(local), free_(slots) {
    free_[0] = 0;  // rank 0's own slots are local_'s
  }
  bool has_free_slot() const override {
    if (local_.has_free_slot()) return true;
    for (int f : free_)
      if (f > 0) return true;
    return false;
  }
  void start(int N, double ratio) override {
    ++busy_;
    // Other ranks first: rank 0 also has the coordinator's work.
    for (std::size_t r = 1; r < free_.size(); ++r)
      if (free_[r] > 0) {
        --free_[r];
        send_text(nlohmann::json{{"N", N}, {"ratio", ratio}}.dump(), static_cast<int>(r),
                  kTagAssign);
        return;
      }
    local_.start(N, ratio);
  }
  int busy() const override { return busy_; }
  TrialOutcome wait() override {
    for (;;) {
      if (auto t = local_.try_wait()) {
        --busy_;
        return *t;
      }
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagOutcome, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        const std::string text = receive_text(st);
        ++free_[static_cast<std::size_t>(st.MPI_SOURCE)];
        --busy_;
        try {
          return trial_from_json(nlohmann::json::parse(text));
        } catch (const std::exception& e) {
          throw std::runtime_error("rank " + std::to_string(st.MPI_SOURCE) +
                                   " sent a bad outcome: " + e.what());
        }
      }
      pause();
    }
  }

 private:
  LocalTrialPool& local_;
  std::vector<int> free_;
  int busy_ = 0;
};
}  // namespace

MpiSweep::MpiSweep(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &on_node_);
  MPI_Comm_free(&node);
}

MpiSweep::~MpiSweep() { MPI_Finalize(); }

std::string MpiSweep::broadcast(const std::string& text) const {
  long long n = static_cast<long long>(text.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::vector<int> MpiSweep::gather(int value) const {
  std::vector<int> all(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  MPI_Gather(&value, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  return all;
}

std::unique_ptr<TrialPool> MpiSweep::pool(LocalTrialPool& local,
                                          const std::vector<int>& slots) const {
  return std::make_unique<MpiTrialPool>(local, slots);
}

void MpiSweep::serve(LocalTrialPool& local) const {
  for (;;) {
    bool idle = true;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      idle = false;
      const std::string text = receive_text(st);
      if (st.MPI_TAG == kTagStop) return;
      const auto job = nlohmann::json::parse(text);
      local.start(job.at("N").get<int>(), job.at("ratio").get<double>());
    }
    if (auto t = local.try_wait()) {
      idle = false;
      t->rank = rank_;
      send_text(to_json(*t).dump(), 0, kTagOutcome);
    }
    if (idle) pause();
  }
}

void MpiSweep::stop_workers() const {
  for (int r = 1; r < size_; ++r) send_text("", r, kTagStop);
}

void MpiSweep::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

#else  // built without MPI

bool built_with_mpi() { return false; }

MpiSweep::MpiSweep(int*, char***) {
  throw std::runtime_error(
      "this magchain was built without MPI (cmake -DMAGCHAIN_MPI=OFF, or no MPI found): run "
      "`magchain "
      "sweep` without mpirun, or rebuild with libopenmpi-dev installed");
}
MpiSweep::~MpiSweep() = default;
std::string MpiSweep::broadcast(const std::string& text) const { return text; }
std::vector<int> MpiSweep::gather(int value) const { return {value}; }
std::unique_ptr<TrialPool> MpiSweep::pool(LocalTrialPool&, const std::vector<int>&) const {
  return nullptr;
}
void MpiSweep::serve(LocalTrialPool&) const {}
void MpiSweep::stop_workers() const {}
void MpiSweep::abort(int code) const { std::_Exit(code); }

#endif

}  // namespace magchain
