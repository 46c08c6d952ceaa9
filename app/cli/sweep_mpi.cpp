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
#include <cstdlib>
#include <future>
#include <iostream>
#include <set>

#include "sweep_runner.h"

namespace jw::cli::sweeprun {
namespace {

enum Tag : int { kRequest = 1, kTask = 2, kStop = 3, kHeartbeat = 4, kResult = 5 };

void sendBytes(const std::vector<std::uint8_t>& b, int dest, int tag) {
  MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

std::vector<std::uint8_t> recvBytes(const MPI_Status& st) {
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::vector<std::uint8_t> b(static_cast<std::size_t>(n));
  MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

void sendEmpty(int dest, int tag) {
  int zero = 0;
  MPI_Send(&zero, 1, MPI_INT, dest, tag, MPI_COMM_WORLD);
}

void recvEmpty(const MPI_Status& st) {
  int v = 0;
  MPI_Recv(&v, 1, MPI_INT, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

std::string rankName(int r) { return "rank " + std::to_string(r); }

// Waits for a message from rank 0 without spinning a core (MPI_Probe busy-polls).
MPI_Status probeFromRoot() {
  MPI_Status st;
  for (;;) {
    int flag = 0;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

int worker(int rank, const SweepCommandOptions& o) {
  // Tests: this rank dies (SIGKILL) when it receives its K-th run.
  int killAt = -1;
  if (const char* r = std::getenv("JW_SWEEP_TEST_KILL_RANK"); r && std::atoi(r) == rank)
    killAt = std::getenv("JW_SWEEP_TEST_KILL_AT_TASK") ? std::atoi(std::getenv("JW_SWEEP_TEST_KILL_AT_TASK")) : 1;
  int received = 0;
  const auto beat = std::chrono::milliseconds(static_cast<long>(o.heartbeat_s * 1000));
  for (;;) {
    sendEmpty(0, kRequest);
    MPI_Status st = probeFromRoot();
    if (st.MPI_TAG == kStop) {
      recvEmpty(st);
      break;
    }
    const sweep::SweepTask task = sweep::decodeTask(recvBytes(st));
    if (++received == killAt) std::raise(SIGKILL);
    auto fut = std::async(std::launch::async, [&] {
      return sweep::executeSweepTask(task, [] { return !stopRequested().load(); });
    });
    while (fut.wait_for(beat) != std::future_status::ready) {
      int idx = task.run_index;
      MPI_Send(&idx, 1, MPI_INT, 0, kHeartbeat, MPI_COMM_WORLD);
    }
    sweep::SweepOutcome out = fut.get();
    out.worker = rankName(rank);
    sendBytes(sweep::encodeOutcome(out), 0, kResult);
  }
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
  std::set<int> waiting, stopped, lost;
  const auto timeout = std::chrono::milliseconds(static_cast<long>(o.worker_timeout_s * 1000));
  if (!o.quiet)
    std::cerr << "MPI: " << size << " rank(s), " << (size - 1) << " worker rank(s) + " << jobs << " thread(s) on rank 0\n";
  c.progress(true);
  auto sendTask = [&](int r) {
    sendBytes(sweep::encodeTask(c.issue(rankName(r))), r, kTask);
    lastSeen[r] = clock::now();
  };
  for (;;) {
    bool busy = false;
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
        if (lost.count(r) || stopRequested().load()) {
          sendEmpty(r, kStop);
          stopped.insert(r);
        } else if (c.hasWork()) {
          sendTask(r);
        } else {
          waiting.insert(r);
        }
      } else if (st.MPI_TAG == kHeartbeat) {
        recvEmpty(st);
      } else if (st.MPI_TAG == kResult) {
        const sweep::SweepOutcome out = sweep::decodeOutcome(recvBytes(st));
        c.complete(out, rankName(r));
      } else {
        recvEmpty(st);
      }
    }
    // Silent workers with a run: presumed lost, their runs handed out again.
    for (int r = 1; r < size; ++r) {
      if (lost.count(r) || stopped.count(r) || c.runsOf(rankName(r)).empty()) continue;
      if (clock::now() - lastSeen[r] > timeout) {
        lost.insert(r);
        for (int idx : c.lose(rankName(r)))
          std::cerr << "\nworker " << rankName(r) << " silent for " << o.worker_timeout_s << " s: run " << idx
                    << " handed out again\n";
      }
    }
    // Waiting workers and rank 0's own threads get work.
    if (!stopRequested().load()) {
      while (c.hasWork() && !waiting.empty()) {
        const int r = *waiting.begin();
        waiting.erase(waiting.begin());
        sendTask(r);
      }
      while (c.hasWork() && pool.hasFreeSlot()) pool.submit(c.issue("rank 0"));
    }
    // Stop everyone waiting once nothing is left to hand out (or on Ctrl-C).
    if (c.allFinished() || stopRequested().load()) {
      for (int r : waiting) {
        sendEmpty(r, kStop);
        stopped.insert(r);
      }
      waiting.clear();
    }
    for (const auto& out : pool.take(std::chrono::milliseconds(busy ? 0 : 2))) c.complete(out, "rank 0");
    c.progress();
    bool everyoneStopped = true;
    for (int r = 1; r < size; ++r) everyoneStopped = everyoneStopped && (stopped.count(r) || lost.count(r));
    const bool nothingRunning = c.inflight() == 0 && pool.busy() == 0;
    // Workers still computing after a Ctrl-C send their outcome, then get stop at their next request.
    if (everyoneStopped && nothingRunning && (c.allFinished() || stopRequested().load())) break;
  }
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
  MPI_Finalize();
  return rc;
}

}  // namespace jw::cli::sweeprun
