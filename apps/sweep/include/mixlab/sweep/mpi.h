#pragma once
// The sweep runner over Open MPI ranks, for `mpirun -np N mixlab blend ...`.
//
// Every rank builds the same Sweep (same command line) and calls run_sweep_mpi. Rank 0 is the
// coordinator: it opens the database, decides which jobs are pending (resume), hands out job
// indices one at a time on request (dynamic load balancing), receives each worker's summary and
// commits it as it arrives, and reports progress. Only rank 0 touches the database, so writes are
// serialised exactly as in the thread pool, and the stored key, config, summary and files columns
// are identical to a thread-pool run of the same sweep.
//
// Rank 0 also computes: besides its coordinating thread (the only thread that calls MPI, so
// MPI_THREAD_FUNNELED is enough) it runs `threads` local worker threads (default 1, for one rank
// per core) that take job indices from the same dispenser as the remote ranks. With -np 2 on two
// cores this keeps both cores busy; the coordinator polls with MPI_Iprobe and a 1 ms sleep so it
// does not spin on a core of its own.
//
// The stop flag is read on every rank: rank 0 stops handing out jobs; a worker rank that sees its
// own flag finishes its run, sends it and leaves. Note that mpirun itself reacts to Ctrl-C by
// killing the job; committed runs stay valid and the runs in flight are redone on resume.
#include "mixlab/sweep/runner.h"

namespace mixlab::sweep {

/// True when this library was built with MPI (MIXLAB_WITH_MPI).
bool mpi_built();

/// True when the process was started by mpirun/mpiexec (Open MPI, PMIx or PMI environment), so a
/// program can choose the MPI runner without a flag.
bool launched_under_mpi();

/// This process's rank as the launcher set it (OMPI_COMM_WORLD_RANK, PMIX_RANK or PMI_RANK), 0
/// when not launched under MPI. Known before MPI starts, so rank 0 can do set-up work (checks,
/// files) that the other ranks skip, and a failure there ends the job before any rank waits in
/// MPI.
int launched_rank();

/// Initialises MPI (MPI_Init_thread, FUNNELED) for its lifetime and finalises it on destruction.
/// Throws SweepInputError when built without MPI, std::runtime_error when MPI cannot start.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

/// Runs `sweep` over the ranks of MPI_COMM_WORLD (an MpiSession must be alive). On rank 0 the
/// result is as from run_sweep; on other ranks `coordinator` is false and `runs` is empty. The
/// options `database`, `run_root` and `resume` matter on rank 0 only; `threads` is the number of
/// rank 0's local workers (0 means 1). Throws SweepInputError when built without MPI or when the
/// ranks do not hold the same sweep (compared by Sweep::id()).
SweepResult run_sweep_mpi(const Sweep& sweep, const RunFunction& run, const RunnerOptions& options);

}  // namespace mixlab::sweep
