#include "rendeq/dist/mpi.hpp"
#include <cstdlib>
#ifdef RENDEQ_HAVE_MPI
#include <mpi.h>
#endif

namespace rendeq {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef RENDEQ_HAVE_MPI
namespace {

// Adds 128-bit sums element by element (MPI_Op on a contiguous type of u128).
void add_u128(void* in, void* inout, int* len, MPI_Datatype*) {
  auto* a = static_cast<const u128*>(in);
  auto* b = static_cast<u128*>(inout);
  for (int i = 0; i < *len; ++i) b[i] += a[i];
}

class MpiShare final : public SampleShare {
 public:
  MpiShare() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Type_contiguous(int(sizeof(u128)), MPI_BYTE, &u128_);
    MPI_Type_commit(&u128_);
    MPI_Op_create(add_u128, /*commute=*/1, &add_);
  }
  ~MpiShare() override {
    MPI_Op_free(&add_);
    MPI_Type_free(&u128_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int broadcast(int v) override {
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v;
  }
  bool any(bool v) override {
    int x = v ? 1 : 0, r = 0;
    MPI_Allreduce(&x, &r, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return r != 0;
  }
  void reduce_film(Film& f) override {
    // Integer sums: the order of the reduction does not matter, the result is exact.
    static_assert(sizeof(PixelSums) == 9 * sizeof(u128));
    const std::size_t count = f.size() * 9;
    u128* data = reinterpret_cast<u128*>(&f.sums(0));
    constexpr std::size_t kChunk = 1 << 22;  // stay below INT_MAX elements per call
    for (std::size_t off = 0; off < count; off += kChunk) {
      int n = int(std::min(kChunk, count - off));
      if (rank_ == 0) MPI_Reduce(MPI_IN_PLACE, data + off, n, u128_, add_, 0, MPI_COMM_WORLD);
      else MPI_Reduce(data + off, nullptr, n, u128_, add_, 0, MPI_COMM_WORLD);
    }
  }
  void reduce_sum(std::uint64_t* v, int n) override {
    if (rank_ == 0) MPI_Reduce(MPI_IN_PLACE, v, n, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    else MPI_Reduce(v, nullptr, n, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  }
  std::vector<double> gather(double v) override {
    std::vector<double> all(rank_ == 0 ? std::size_t(size_) : 0);
    MPI_Gather(&v, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return all;
  }

 private:
  int rank_ = 0, size_ = 1;
  MPI_Datatype u128_;
  MPI_Op add_;
};

}  // namespace

std::unique_ptr<SampleShare> mpi_init(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  return std::make_unique<MpiShare>();
}
void mpi_finalize() { MPI_Finalize(); }
#else
std::unique_ptr<SampleShare> mpi_init(int*, char***) { return nullptr; }
void mpi_finalize() {}
#endif

}  // namespace rendeq
