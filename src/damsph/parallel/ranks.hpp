// The ranks of one run. Stage 1 of running on several MPI ranks replicates
// the data and splits the work: every rank holds the whole particle store
// and steps it identically; only the rate pass is shared, each rank
// computing a contiguous range of its blocks, and an all-gather gives every
// rank all the rates. Each particle's sums come from the same full state in
// the same neighbour order, so the bits do not depend on the rank count.
//
// Built with MPI (DAMSPH_MPI) a Ranks is MPI_COMM_WORLD; built without it,
// or in a process that did not initialise MPI, it is one rank and every
// exchange is a no-op. Nothing else in the library includes MPI.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "damsph/core/exact_sum.hpp"
#include "damsph/core/types.hpp"

namespace damsph {

// Indices [lo, hi).
struct IndexRange {
  std::size_t lo = 0;
  std::size_t hi = 0;
  std::size_t size() const { return hi - lo; }
  friend bool operator==(const IndexRange&, const IndexRange&) = default;
};

// Splits the items 0 .. weights.size() into `parts` contiguous ranges, in
// order, covering all: part r ends at the item boundary nearest to r + 1
// parts' share of the total weight (so a part exceeds its share by at most
// one item's weight). With no weight at all, the items are split evenly by
// count. Pure integer arithmetic: every rank gets the same split.
std::vector<IndexRange> split_balanced(std::span<const std::size_t> weights, int parts);

// Whether this build can run on several ranks.
bool mpi_built();

// MPI_Init_thread (funneled: only the thread that calls MPI's functions, the
// master, communicates) on construction and MPI_Finalize on destruction,
// for the program's main, when an MPI launcher (mpirun, mpiexec, srun)
// started the process; nothing otherwise or without MPI.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();  // NOLINT(performance-trivially-destructible): it finalises MPI in the MPI build
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

struct Ranks {
  int rank = 0;
  int size = 1;

  // The ranks of this process's job: one unless MPI was initialised.
  static Ranks world();
  bool root() const { return rank == 0; }

  // Every rank holds its own part of `data`, parts[rank] (one range per
  // rank, contiguous and in order); afterwards every rank holds all of it.
  void allgather(std::span<Real> data, std::span<const IndexRange> parts) const;
  // The minimum and maximum over the ranks (exact: no rounding); min of a
  // span: element by element, in one all-reduce.
  Real min(Real x) const;
  Real max(Real x) const;
  void min(std::span<Real> x) const;
  // The exact sums over the ranks of each rank's partial sums, on every
  // rank (all of them in one all-reduce).
  void sum(ExactSum& s) const { sum(std::span<ExactSum>(&s, 1)); }
  void sum(std::span<ExactSum> s) const;
  // Element by element integer sums over the ranks, on every rank.
  void sum(std::span<std::uint64_t> values) const;
  // Bytes to every rank: send[r] goes to rank r; returns what each rank
  // sent to this one, in rank order (one buffer), with each part's range.
  std::vector<std::byte> exchange(const std::vector<std::vector<std::byte>>& send,
                                  std::vector<IndexRange>& parts) const;
  // `data` of rank `root` on every rank (resized to it).
  void broadcast(std::vector<std::byte>& data, int root) const;
  // Point to point: rank `to`'s receive(from) returns what rank `from` sent
  // it with send(data, to).
  void send(std::span<const std::byte> data, int to) const;
  std::vector<std::byte> receive(int from) const;
  // Every rank's `mine`, concatenated in rank order, on every rank, with
  // each rank's range.
  std::vector<std::byte> allgather(std::span<const std::byte> mine, std::vector<IndexRange>& parts) const;
  // Whether `x` holds on any rank: for a decision all ranks must take at the
  // same step (a signal reaches the ranks at different times).
  bool any(bool x) const;
  // Ends every rank of the job with `code`: for an error on some ranks
  // only, which would leave the others waiting in a collective.
  [[noreturn]] void abort(int code) const;
};

// The rank and the rank count an MPI launcher gave this process in its
// environment (Open MPI's mpirun, or a PMI launcher: MPICH, srun), whether
// or not this build has MPI; {0, 1} when none started it.
Ranks launched_ranks();

}  // namespace damsph
