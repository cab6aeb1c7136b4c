#pragma once
// MPI support (optional at build time: RENDEQ_HAVE_MPI). Under mpirun every rank renders a disjoint
// part of every pass; rank 0 takes the decisions and receives the exact sums (docs/distributed.md, "MPI").
#include <memory>
#include "rendeq/integrators/render.hpp"

namespace rendeq {

// True if this process was started by an MPI launcher (mpirun/srun set their environment).
bool launched_by_mpi();
// Initialises MPI and returns the share of this process; nullptr without MPI support.
std::unique_ptr<SampleShare> mpi_init(int* argc, char*** argv);
void mpi_finalize();

}  // namespace rendeq
