// Run under mpirun by tests/mpi/test_mpi_runs.cpp (MpiDecomposed.HaloHoldsEveryNeighbour):
//
//   mpirun -np N mpi_halo_check CASE.toml STEPS [--set KEY=VALUE ...]
//
// Steps the case STEPS times decomposed (--decomposition space) and, on the
// same ranks, replicated (each rank the whole store), then compares each
// particle's neighbour list (the ids within the kernel support, in the
// order a pass visits them) from the ranks' parts and halos with the one
// from the whole store. Exit 0 when every particle is on exactly one rank
// and every list is the same; 1 with the first differences printed.
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "damsph/case/case_config.hpp"
#include "damsph/parallel/ranks.hpp"
#include "damsph/solver/simulation.hpp"

namespace {
using Lists = std::map<std::uint32_t, std::vector<std::uint32_t>>;

template <int Dim>
Lists lists_after(const damsph::CaseConfig& c, long steps, bool decompose, const damsph::Ranks& ranks,
                  std::size_t& halo, std::string& cuts) {
  damsph::Simulation<Dim> sim(c);
  if (decompose) sim.decompose();
  for (long s = 0; s < steps; ++s) {
    sim.step();
    if (sim.check_health()) {
      std::fprintf(stderr, "the case went unstable at step %ld\n", s);
      std::exit(2);
    }
  }
  std::vector<std::uint32_t> ids;
  const auto lists = sim.neighbour_lists(ids);
  halo = sim.last_halo_count();
  cuts = sim.partition().cuts();
  // Every rank's lists to every rank: id, count, neighbour ids.
  std::vector<std::uint32_t> flat;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    flat.push_back(ids[k]);
    flat.push_back(static_cast<std::uint32_t>(lists[k].size()));
    flat.insert(flat.end(), lists[k].begin(), lists[k].end());
  }
  std::vector<std::byte> mine(flat.size() * sizeof(std::uint32_t));
  std::memcpy(mine.data(), flat.data(), mine.size());
  std::vector<damsph::IndexRange> parts;
  const auto all = decompose ? ranks.allgather(mine, parts) : mine;  // replicated: every rank holds all
  std::vector<std::uint32_t> got(all.size() / sizeof(std::uint32_t));
  std::memcpy(got.data(), all.data(), all.size());
  Lists out;
  for (std::size_t k = 0; k < got.size();) {
    const std::uint32_t id = got[k], n = got[k + 1];
    if (out.count(id)) {
      std::fprintf(stderr, "particle %u is on two ranks\n", id);
      std::exit(1);
    }
    out[id].assign(got.begin() + static_cast<std::ptrdiff_t>(k + 2),
                   got.begin() + static_cast<std::ptrdiff_t>(k + 2 + n));
    k += 2 + n;
  }
  return out;
}

template <int Dim>
int check(const damsph::CaseConfig& c, long steps) {
  const auto ranks = damsph::Ranks::world();
  std::size_t halo = 0, unused = 0;
  std::string cuts, none;
  const Lists part = lists_after<Dim>(c, steps, true, ranks, halo, cuts);
  const Lists whole = lists_after<Dim>(c, steps, false, ranks, unused, none);
  int bad = 0;
  if (part.size() != whole.size()) {
    std::fprintf(stderr, "%zu particles on the ranks, %zu in the whole store\n", part.size(), whole.size());
    bad = 1;
  }
  std::size_t pairs = 0;
  for (const auto& [id, l] : whole) {
    pairs += l.size();
    const auto it = part.find(id);
    if (it == part.end() || it->second != l) {
      if (bad < 10)
        std::fprintf(stderr, "particle %u: %zu neighbours from its rank, %zu in the whole store\n", id,
                     it == part.end() ? std::size_t{0} : it->second.size(), l.size());
      ++bad;
    }
  }
  if (ranks.root())
    std::printf("%zu particles, %zu neighbour pairs, %zu halo particles on rank 0, %d lists differ; cuts across %s\n",
                whole.size(), pairs, halo, bad, cuts.c_str());
  return bad == 0 ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  const damsph::MpiSession mpi(argc, argv);
  omp_set_num_threads(1);  // the ranks share the cores (oversubscribed)
  if (argc < 3) {
    std::fprintf(stderr, "usage: mpi_halo_check CASE.toml STEPS [--set KEY=VALUE ...]\n");
    return 2;
  }
  std::vector<std::string> sets;
  for (int k = 3; k + 1 < argc; k += 2)
    if (std::string(argv[k]) == "--set") sets.emplace_back(argv[k + 1]);
  try {
    const auto c = damsph::read_case(argv[1], sets);
    const long steps = std::atol(argv[2]);
    return c.dimension == 2 ? check<2>(c, steps) : check<3>(c, steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpi_halo_check: %s\n", e.what());
    return 2;
  }
}
