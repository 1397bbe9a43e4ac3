#include "ParallelBondBreakRecord.hpp"

namespace yade {

YADE_PLUGIN((ParallelBondBreakRecord));

void ParallelBondBreakRecord::add(
        long iteration, Real t, const Vector3r& point, const Vector3r& n, int id1, int id2, int roleId, Real gI, Real gII, Real released)
{
	iter.push_back(int(iteration));
	time.push_back(t);
	pos.push_back(point);
	normal.push_back(n);
	ids.push_back(Vector2i(id1, id2));
	role.push_back(roleId);
	GI.push_back(gI);
	GII.push_back(gII);
	energy.push_back(released);
}

void ParallelBondBreakRecord::clear()
{
	iter.clear();
	time.clear();
	pos.clear();
	normal.clear();
	ids.clear();
	role.clear();
	GI.clear();
	GII.clear();
	energy.clear();
}

} // namespace yade
