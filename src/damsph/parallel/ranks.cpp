#include "damsph/parallel/ranks.hpp"

#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#ifdef DAMSPH_MPI
#include <mpi.h>
#endif

namespace damsph {

std::vector<IndexRange> split_balanced(std::span<const std::size_t> weights, int parts) {
  if (parts < 1) throw std::invalid_argument("split_balanced: parts < 1");
  const std::size_t n = weights.size();
  const auto np = static_cast<std::size_t>(parts);
  std::size_t total = 0;
  for (const std::size_t w : weights) total += w;
  std::vector<IndexRange> out(np);
  if (total == 0) {
    for (std::size_t r = 0; r < np; ++r) out[r] = {n * r / np, n * (r + 1) / np};
    return out;
  }
  // Part r ends where the running weight is nearest to total (r + 1) / parts,
  // compared as weight * parts against total * (r + 1), in integers.
  if (total > std::numeric_limits<std::uint64_t>::max() / (np + 1))
    throw std::overflow_error("split_balanced: total weight too large");
  std::size_t item = 0;
  std::uint64_t before = 0;  // weight of items [0, item)
  for (std::size_t r = 0; r < np; ++r) {
    const std::size_t lo = item;
    const std::uint64_t target = static_cast<std::uint64_t>(total) * (r + 1);
    while (item < n && r + 1 < np) {
      const std::uint64_t b = before * np;
      if (b >= target) break;
      const std::uint64_t a = (before + weights[item]) * np;
      // Take the item while the boundary after it is no farther from the target.
      if (a > target && a - target > target - b) break;
      before += weights[item];
      ++item;
    }
    if (r + 1 == np) item = n;
    out[r] = {lo, item};
  }
  return out;
}

Ranks launched_ranks() {
  Ranks r;
  auto number = [](std::initializer_list<const char*> names, int fallback) {
    for (const char* v : names)
      if (const char* s = std::getenv(v)) return std::atoi(s);
    return fallback;
  };
  r.rank = number({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}, 0);
  r.size = number({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}, 1);
  return r;
}

#ifdef DAMSPH_MPI

bool mpi_built() { return true; }

namespace {
// Started by an MPI launcher: mpirun / mpiexec (Open MPI's variables, or
// MPICH's PMI ones) or srun (PMIx or PMI-2).
bool under_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  // A plain start stays one rank without MPI: Open MPI's start-up on its own
  // (a singleton) takes about a second, too much for every small run.
  if (!under_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
}

MpiSession::~MpiSession() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Finalize();
}

Ranks Ranks::world() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  Ranks r;
  if (initialized && !finalized) {
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  }
  return r;
}

void Ranks::allgather(std::span<Real> data, std::span<const IndexRange> parts) const {
  if (size == 1) return;
  if (parts.size() != static_cast<std::size_t>(size)) throw std::logic_error("allgather: one part per rank");
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("allgather: more values than MPI counts hold");
  std::vector<int> counts(parts.size()), displs(parts.size());
  for (std::size_t r = 0; r < parts.size(); ++r) {
    counts[r] = static_cast<int>(parts[r].size());
    displs[r] = static_cast<int>(parts[r].lo);
  }
  static_assert(sizeof(Real) == sizeof(double));
  MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, data.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 MPI_COMM_WORLD);
}

Real Ranks::min(Real x) const {
  if (size == 1) return x;
  Real out = x;
  MPI_Allreduce(&x, &out, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

bool Ranks::any(bool x) const {
  if (size == 1) return x;
  int in = x ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out != 0;
}

void Ranks::abort(int code) const {
  if (size > 1) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else

bool mpi_built() { return false; }
MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() = default;
Ranks Ranks::world() { return {}; }
void Ranks::allgather(std::span<Real>, std::span<const IndexRange>) const {}
Real Ranks::min(Real x) const { return x; }
bool Ranks::any(bool x) const { return x; }
void Ranks::abort(int code) const { std::exit(code); }

#endif

}  // namespace damsph
