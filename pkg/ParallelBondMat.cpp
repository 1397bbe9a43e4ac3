#include "ParallelBondMat.hpp"

namespace yade {

YADE_PLUGIN((ParallelBondMat));

} // namespace yade
