// The sweep command under MPI (OpenMPI): rank 0 hands out runs, runs some
// itself on --jobs local threads (default 1; 0: coordinate only) and is the
// only writer of the project database; every other rank is a worker that asks
// for a run, executes it, sends heartbeats while it runs and sends the outcome
// back. A worker that falls silent for --worker-timeout seconds is presumed
// lost: its run goes back to the queue and is handed out again; should its
// result still arrive, the first stored result wins and the other is dropped,
// so no run is lost or stored twice. (OpenMPI 4 aborts the whole job when a
// rank dies unless mpirun is given --enable-recovery; either way the project
// keeps every finished run and the next invocation resumes.)
//
// MPI_Init happens only here, so jointwear-cli without --mpi needs no mpirun.
// The C API only (OpenMPI would otherwise pull in its deprecated C++ bindings, which we do not link).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <csignal>
#include <cstring>
#include <list>
#include <memory>
#include <cstdlib>
#include <deque>
#include <future>
#include <iostream>
#include <set>

#include "sweep_runner.h"

namespace jw::cli::sweeprun {
namespace {

// Set when a rank was lost: OpenMPI 4 can hang in MPI_Finalize with a dead peer, so the survivors leave without it.
int g_peerLost = 0;

enum Tag : int { kRequest = 1, kTask = 2, kStop = 3, kHeartbeat = 4, kResult = 5, kBye = 6 };

// Every send is non-blocking: two ranks each sending a large message to the other (a task one way,
// an outcome the other) would otherwise wait for each other for ever (rendezvous protocol).
class Outbox {
 public:
  void post(std::vector<std::uint8_t> bytes, int dest, int tag) {
    auto m = std::make_unique<Msg>();
    m->bytes = std::move(bytes);
    m->dest = dest;
    MPI_Isend(m->bytes.data(), static_cast<int>(m->bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &m->req);
    msgs_.push_back(std::move(m));
  }
  void postEmpty(int dest, int tag, int value = 0) {
    std::vector<std::uint8_t> b(sizeof(int));
    std::memcpy(b.data(), &value, sizeof(int));
    post(std::move(b), dest, tag);
  }
  // Completes what it can; returns the number still pending (to ranks not in `ignore`).
  std::size_t progress(const std::set<int>& ignore = {}) {
    std::size_t pending = 0;
    for (auto it = msgs_.begin(); it != msgs_.end();) {
      int done = 0;
      MPI_Test(&(*it)->req, &done, MPI_STATUS_IGNORE);
      if (done) {
        it = msgs_.erase(it);
      } else {
        if (!ignore.count((*it)->dest)) ++pending;
        ++it;
      }
    }
    return pending;
  }
  void drain(const std::set<int>& ignore = {}) {
    while (progress(ignore) > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

 private:
  struct Msg {
    std::vector<std::uint8_t> bytes;
    int dest = 0;
    MPI_Request req = MPI_REQUEST_NULL;
  };
  std::list<std::unique_ptr<Msg>> msgs_;  // sends to a lost rank are abandoned here
};

std::vector<std::uint8_t> recvBytes(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

void recvEmpty(const MPI_Status& st) { recvBytes(st); }

std::string rankName(int r) { return "rank " + std::to_string(r); }

int worker(int rank, const SweepCommandOptions& o) {
  // Tests: this rank dies (SIGKILL) when it receives its K-th run.
  int killAt = -1;
  if (const char* r = std::getenv("JW_SWEEP_TEST_KILL_RANK"); r && std::atoi(r) == rank)
    killAt = std::getenv("JW_SWEEP_TEST_KILL_AT_TASK") ? std::atoi(std::getenv("JW_SWEEP_TEST_KILL_AT_TASK")) : 1;
  int received = 0;
  using clock = std::chrono::steady_clock;
  const auto beat = std::chrono::milliseconds(static_cast<long>(o.heartbeat_s * 1000));
  // Two runs in hand (one computing, one queued), so the next starts while rank 0 stores the last.
  std::deque<sweep::SweepTask> queue;
  std::future<sweep::SweepOutcome> fut;
  bool computing = false, stop = false;
  int requested = 0;  // requests not answered yet
  int computingIndex = -1;
  auto lastBeat = clock::now();
  Outbox out;
  for (;;) {
    out.progress();
    bool active = false;
    while (!stop && (computing ? 1 : 0) + static_cast<int>(queue.size()) + requested < 2) {
      out.postEmpty(0, kRequest);
      ++requested;
    }
    if (!computing && !queue.empty()) {
      const sweep::SweepTask t = std::move(queue.front());
      queue.pop_front();
      computingIndex = t.run_index;
      fut = std::async(std::launch::async, [t] {
        return sweep::executeSweepTask(t, [] { return !stopRequested().load(); });
      });
      computing = true;
    }
    if (stop && !computing && queue.empty()) break;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      active = true;
      if (st.MPI_TAG == kStop) {
        const auto b = recvBytes(st);
        if (b.size() >= sizeof(int)) std::memcpy(&g_peerLost, b.data(), sizeof(int));
        stop = true;
      } else {
        queue.push_back(sweep::decodeTask(recvBytes(st)));
        --requested;
        if (++received == killAt) {
          out.drain();  // dies between messages (a death inside a transfer can stall OpenMPI's shared-memory transport)
          std::raise(SIGKILL);
        }
      }
    }
    if (computing && fut.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      sweep::SweepOutcome oc = fut.get();
      oc.worker = rankName(rank);
      out.post(sweep::encodeOutcome(oc), 0, kResult);
      computing = false;
      active = true;
    } else if (computing && clock::now() - lastBeat >= beat) {
      out.postEmpty(0, kHeartbeat, computingIndex);
      lastBeat = clock::now();
    }
    if (!active) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  out.postEmpty(0, kBye);
  out.drain();
  return 0;
}

int root(int size, const SweepCommandOptions& o) {
  PreparedSweep ps;
  try {
    ps = prepareSweep(o);
  } catch (const std::exception& e) {
    std::cerr << "jointwear-cli sweep: error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
  Coordinator c(*ps.project, ps.def, ps.runs, ps.sweep_id, o.retry_failed);
  const int jobs = o.jobs >= 0 ? o.jobs : 1;
  LocalPool pool(jobs);
  using clock = std::chrono::steady_clock;
  std::map<int, clock::time_point> lastSeen;
  std::map<int, int> waiting;  // unanswered requests per worker (up to 2)
  std::set<int> stopped, lost, bye;
  const auto timeout = std::chrono::milliseconds(static_cast<long>(o.worker_timeout_s * 1000));
  if (!o.quiet)
    std::cerr << "MPI: " << size << " rank(s), " << (size - 1) << " worker rank(s) + " << jobs << " thread(s) on rank 0\n";
  c.progress(true);
  for (int r = 1; r < size; ++r) lastSeen[r] = clock::now();
  Outbox outbox;
  auto sendTask = [&](int r) {
    outbox.post(sweep::encodeTask(c.issue(rankName(r))), r, kTask);
    lastSeen[r] = clock::now();
  };
  for (;;) {
    bool busy = false;
    outbox.progress();
    // Messages from the workers.
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      busy = true;
      const int r = st.MPI_SOURCE;
      lastSeen[r] = clock::now();
      if (st.MPI_TAG == kRequest) {
        recvEmpty(st);
        if (lost.count(r) || stopped.count(r)) continue;  // it stops requesting once it has stop
        if (c.hasWork() && !stopRequested().load()) sendTask(r);
        else ++waiting[r];
      } else if (st.MPI_TAG == kResult) {
        const sweep::SweepOutcome out = sweep::decodeOutcome(recvBytes(st));
        c.complete(out, rankName(r));
      } else {
        recvEmpty(st);
        if (st.MPI_TAG == kBye) bye.insert(r);
      }
    }
    // Silent workers with a run: presumed lost, their runs handed out again.
    for (int r = 1; r < size; ++r) {
      if (lost.count(r) || bye.count(r) || c.runsOf(rankName(r)).empty()) continue;
      if (clock::now() - lastSeen[r] > timeout) {
        lost.insert(r);
        waiting.erase(r);
        for (int idx : c.lose(rankName(r)))
          std::cerr << "\nworker " << rankName(r) << " silent for " << o.worker_timeout_s << " s: run " << idx
                    << " handed out again\n";
      }
    }
    // Waiting workers and rank 0's own threads get work (the pool keeps one extra run per thread queued).
    if (!stopRequested().load()) {
      for (auto it = waiting.begin(); it != waiting.end() && c.hasWork();) {
        sendTask(it->first);
        if (--it->second == 0) it = waiting.erase(it);
      }
      while (c.hasWork() && pool.busy() < 2 * pool.threads()) pool.submit(c.issue("rank 0"));
    }
    // Once nothing is left (or on Ctrl-C), every worker gets stop; it finishes what it holds and says bye.
    if (c.allFinished() || stopRequested().load()) {
      for (int r = 1; r < size; ++r)
        if (!stopped.count(r) && !lost.count(r)) {
          outbox.postEmpty(r, kStop, lost.empty() ? 0 : 1);
          stopped.insert(r);
        }
      waiting.clear();
    }
    for (const auto& out : pool.take(std::chrono::milliseconds(busy ? 0 : 2))) c.complete(out, "rank 0");
    c.progress();
    bool everyoneGone = true;
    for (int r = 1; r < size; ++r) everyoneGone = everyoneGone && (bye.count(r) || lost.count(r));
    if (everyoneGone && c.inflight() == 0 && pool.busy() == 0) break;
  }
  outbox.drain(lost);
  g_peerLost = lost.empty() ? 0 : 1;
  return finishSweep(ps, c, o);
}

}  // namespace

int runMpi(const SweepCommandOptions& o) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  installStopHandlers();
  int rc = 0;
  try {
    rc = rank == 0 ? root(size, o) : worker(rank, o);
  } catch (const std::exception& e) {
    std::cerr << "jointwear-cli sweep (" << rankName(rank) << "): error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (g_peerLost) {
    if (rank == 0) std::cerr << "a worker rank was lost: leaving without MPI_Finalize (OpenMPI cannot finalize with a dead rank)\n";
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(rc);
  }
  MPI_Finalize();
  return rc;
}

}  // namespace jw::cli::sweeprun
