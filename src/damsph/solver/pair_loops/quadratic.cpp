// The pair loops for the Quadratic kernel (see pair_loops.hpp).
#include "damsph/solver/pair_loops/instantiate.hpp"

DAMSPH_PAIR_LOOPS(Quadratic)
