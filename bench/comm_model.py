#!/usr/bin/env python3
"""Weak-scaling model of one damsph step on R ranks (docs/mpi.md, "Weak scaling").

Stage 1 (built): every rank holds the whole store (N = R P particles), does
the serial "rest" of a step for all of them, the rate pass for its share, and
all-gathers the rates (1 + dim values a particle without XSPH).
Stage 2 (the design of docs/mpi.md): a rank holds its region's P particles
and a halo of the particles within 2h of its faces from its neighbours,
exchanged before each rate pass; particles that cross move once a step; the
time step is one all-reduce. "cube" subdomains are what
`--decomposition space` builds (a recursive bisection across the widest
spread at each level, so near-cubic regions); "slabs" are what it built
until 2026-12-22 (slabs along x, the halo a slab's whole section on each
face), in a domain that grows in every direction with the ranks (a cube of
R P particles) and in a flume that grows in length only (its section that
of one rank's cube).

The per-particle costs default to bench/weak_scaling.sh's one-rank runs on
this project's 2-core machine (one thread, per particle-step); the network to
an InfiniBand cluster (latency 2 us, 10 GB/s a rank, no overlap of
computation and communication). Every figure is an input:

  bench/comm_model.py [--per-rank P] [--threads T] [--latency-us A] [--gbytes-per-s B]
"""
import argparse
import math

# Measured (bench/weak_scaling.sh, one rank, one thread, 2026-12-22): the
# serial rest per particle-step, the rate pass per fluid particle-step (ns),
# the fluid's share of the particles and h / dx of the bench cases.
CASES = {
    "2d": dict(dim=2, rest_ns=20.4, pass_ns=172.0, fluid=0.98, h_over_dx=1.414),
    "3d": dict(dim=3, rest_ns=23.6, pass_ns=1753.0, fluid=0.70, h_over_dx=1.732),
}


def step_times(c, ranks, per_rank, threads, alpha, beta, evaluations=1):
    """Seconds a step takes on one rank: (ideal, stage 1, stage 2)."""
    dim = c["dim"]
    rest, work = c["rest_ns"] * 1e-9, c["pass_ns"] * 1e-9 * c["fluid"]
    ideal = (rest + work) * per_rank / threads
    n = ranks * per_rank
    log_r = math.ceil(math.log2(ranks)) if ranks > 1 else 0
    # Stage 1: the rest over the whole store, the pass over a rank's share,
    # an all-gather of (1 + dim) doubles a particle (recursive doubling).
    gather = alpha * log_r + 8 * (1 + dim) * n * (ranks - 1) / ranks / beta if ranks > 1 else 0.0
    stage1 = (rest * n + work * per_rank) / threads + evaluations * gather
    # Stage 2: a halo of w = ceil(2 h / dx) layers around a cube of P
    # particles (faces, edges and corners); a halo particle sends position, velocity,
    # density, mass and id (2 dim + 3 values); a twentieth of a layer of the
    # surface crosses a step (CFL: a particle moves under 0.1 dx a step, half
    # of them outwards); the time step is an all-reduce.
    layers = math.ceil(2 * c["h_over_dx"])
    halo = (per_rank ** (1 / dim) + 2 * layers) ** dim - per_rank if ranks > 1 else 0.0
    neighbours = min(ranks - 1, 3**dim - 1)
    values = 2 * dim + 3
    exchange = alpha * neighbours + 8 * values * halo / beta
    migrate = alpha * neighbours + 8 * values * 0.05 * halo / layers / beta
    stage2 = (rest * (per_rank + halo) + work * per_rank) / threads + evaluations * exchange + migrate + alpha * log_r

    # Slabs: the section of a domain of R P particles that grows in every
    # direction (cube) or in x only (flume), 2 faces (one at the ends).
    def slab_time(section):
        faces = min(2, ranks - 1)
        h = faces * layers * section if ranks > 1 else 0.0
        ex = alpha * faces + 8 * values * h / beta
        mig = alpha * faces + 8 * values * 0.05 * h / layers / beta
        return (rest * (per_rank + h) + work * per_rank) / threads + evaluations * ex + mig + alpha * log_r, h

    cube_section = (ranks * per_rank) ** ((dim - 1) / dim)
    flume_section = per_rank ** ((dim - 1) / dim)
    slabs_cube, halo_cube = slab_time(cube_section)
    slabs_flume, _ = slab_time(flume_section)
    return ideal, stage1, stage2, halo, slabs_cube, slabs_flume, halo_cube


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--per-rank", type=float, default=1e6, help="particles a rank holds (default 1e6)")
    p.add_argument("--threads", type=int, default=32, help="cores a rank runs on (default 32, a node)")
    p.add_argument("--latency-us", type=float, default=2.0, help="MPI message latency, us (default 2)")
    p.add_argument("--gbytes-per-s", type=float, default=10.0, help="bandwidth a rank, GB/s (default 10)")
    p.add_argument("--ranks", default="2,8,64,1024", help="rank counts (default 2,8,64,1024)")
    a = p.parse_args()
    alpha, beta = a.latency_us * 1e-6, a.gbytes_per_s * 1e9
    print(f"{a.per_rank:.3g} particles a rank on {a.threads} cores; latency {a.latency_us} us, "
          f"{a.gbytes_per_s} GB/s; efficiency = ideal step / modelled step")
    print(f"{'case':<4} {'ranks':>6} {'halo %':>7} {'stage 1':>8} {'stage 2':>8} {'slab halo %':>12}"
          f" {'slabs, cube':>12} {'slabs, flume':>13} {'stage 1 store GB/rank':>22}")
    for name, c in CASES.items():
        for r in (int(v) for v in a.ranks.split(",")):
            ideal, s1, s2, halo, sc, sf, hc = step_times(c, r, a.per_rank, a.threads, alpha, beta)
            bytes_per_particle = 150 if c["dim"] == 2 else 250  # issue 14's memory goals
            store = r * a.per_rank * bytes_per_particle / 1e9
            print(f"{name:<4} {r:>6} {100 * halo / a.per_rank:>7.1f} {ideal / s1:>8.3f} {ideal / s2:>8.3f}"
                  f" {100 * hc / a.per_rank:>12.1f} {ideal / sc:>12.3f} {ideal / sf:>13.3f} {store:>22.2f}")


if __name__ == "__main__":
    main()
