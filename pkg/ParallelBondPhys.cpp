#include "ParallelBondPhys.hpp"

namespace yade {

YADE_PLUGIN((ParallelBondPhys));

} // namespace yade
