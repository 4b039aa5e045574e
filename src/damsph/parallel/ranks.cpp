#include "damsph/parallel/ranks.hpp"

#include <algorithm>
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

Real Ranks::max(Real x) const {
  if (size == 1) return x;
  Real out = x;
  MPI_Allreduce(&x, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

void Ranks::min(std::span<Real> x) const {
  if (size == 1 || x.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, x.data(), static_cast<int>(x.size()), MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
}

void Ranks::sum(std::span<ExactSum> s) const {
  if (size == 1 || s.empty()) return;
  std::vector<std::int64_t> limbs;
  for (auto& x : s)
    for (const std::int64_t v : x.normalized_limbs()) limbs.push_back(v);
  MPI_Allreduce(MPI_IN_PLACE, limbs.data(), static_cast<int>(limbs.size()), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  std::size_t k = 0;
  for (auto& x : s)
    for (std::int64_t& v : x.normalized_limbs()) v = limbs[k++];
}

void Ranks::sum(std::span<std::uint64_t> values) const {
  if (size == 1 || values.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
}

namespace {
int mpi_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("exchange: more bytes than MPI counts hold");
  return static_cast<int>(n);
}

// The displacements of parts of `counts` bytes laid end to end, each part's
// range, and the total.
std::size_t lay_out(const std::vector<int>& counts, std::vector<int>& displs, std::vector<IndexRange>& parts) {
  displs.resize(counts.size());
  parts.assign(counts.size(), {});
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    displs[r] = mpi_count(total);
    parts[r] = {total, total + static_cast<std::size_t>(counts[r])};
    total += static_cast<std::size_t>(counts[r]);
  }
  return total;
}
}  // namespace

std::vector<std::byte> Ranks::exchange(const std::vector<std::vector<std::byte>>& send,
                                       std::vector<IndexRange>& parts) const {
  const auto n = static_cast<std::size_t>(size);
  if (send.size() != n) throw std::logic_error("exchange: one buffer per rank");
  if (size == 1) {
    parts.assign(1, {0, send[0].size()});
    return send[0];
  }
  std::vector<int> scount(n), sdispl(n), rcount(n), rdispl(n);
  std::vector<std::byte> out_buf;
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    scount[r] = mpi_count(send[r].size());
    sdispl[r] = mpi_count(total);
    total += send[r].size();
  }
  std::vector<std::byte> flat(total);
  for (std::size_t r = 0; r < n; ++r)
    std::copy(send[r].begin(), send[r].end(), flat.begin() + static_cast<std::ptrdiff_t>(sdispl[r]));
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  out_buf.resize(lay_out(rcount, rdispl, parts));
  MPI_Alltoallv(flat.data(), scount.data(), sdispl.data(), MPI_BYTE, out_buf.data(), rcount.data(), rdispl.data(),
                MPI_BYTE, MPI_COMM_WORLD);
  return out_buf;
}

void Ranks::broadcast(std::vector<std::byte>& data, int root) const {
  if (size == 1) return;
  auto count = static_cast<std::uint64_t>(data.size());
  MPI_Bcast(&count, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  data.resize(count);
  MPI_Bcast(data.data(), mpi_count(data.size()), MPI_BYTE, root, MPI_COMM_WORLD);
}

void Ranks::send(std::span<const std::byte> data, int to) const {
  auto count = static_cast<std::uint64_t>(data.size());
  MPI_Send(&count, 1, MPI_UINT64_T, to, 0, MPI_COMM_WORLD);
  MPI_Send(data.data(), mpi_count(data.size()), MPI_BYTE, to, 0, MPI_COMM_WORLD);
}

std::vector<std::byte> Ranks::receive(int from) const {
  std::uint64_t count = 0;
  MPI_Recv(&count, 1, MPI_UINT64_T, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::vector<std::byte> data(count);
  MPI_Recv(data.data(), mpi_count(data.size()), MPI_BYTE, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return data;
}

std::vector<std::byte> Ranks::allgather(std::span<const std::byte> mine, std::vector<IndexRange>& parts) const {
  const auto n = static_cast<std::size_t>(size);
  if (size == 1) {
    parts.assign(1, {0, mine.size()});
    return {mine.begin(), mine.end()};
  }
  const int count = mpi_count(mine.size());
  std::vector<int> counts(n), displs(n);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<std::byte> out(lay_out(counts, displs, parts));
  MPI_Allgatherv(mine.data(), count, MPI_BYTE, out.data(), counts.data(), displs.data(), MPI_BYTE, MPI_COMM_WORLD);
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
Real Ranks::max(Real x) const { return x; }
void Ranks::min(std::span<Real>) const {}
void Ranks::sum(std::span<ExactSum>) const {}
void Ranks::sum(std::span<std::uint64_t>) const {}
std::vector<std::byte> Ranks::exchange(const std::vector<std::vector<std::byte>>& send,
                                       std::vector<IndexRange>& parts) const {
  parts.assign(1, {0, send.at(0).size()});
  return send.at(0);
}
void Ranks::broadcast(std::vector<std::byte>&, int) const {}
void Ranks::send(std::span<const std::byte>, int) const { throw std::logic_error("send: one rank only"); }
std::vector<std::byte> Ranks::receive(int) const { throw std::logic_error("receive: one rank only"); }
std::vector<std::byte> Ranks::allgather(std::span<const std::byte> mine, std::vector<IndexRange>& parts) const {
  parts.assign(1, {0, mine.size()});
  return {mine.begin(), mine.end()};
}
bool Ranks::any(bool x) const { return x; }
void Ranks::abort(int code) const { std::exit(code); }

#endif

}  // namespace damsph
