// The list of broken parallel bonds, kept by the law functor and by the bond engine.
#pragma once

#include <lib/base/Math.hpp>
#include <lib/serialization/Serializable.hpp>

namespace yade {

class ParallelBondBreakRecord : public Serializable {
public:
	// One break: the caller holds the lock (it may run inside a parallel loop).
	void add(long iteration, Real t, const Vector3r& point, const Vector3r& n, int id1, int id2, int roleId, Real GI, Real GII, Real released);
	void clear();
	long size() const { return long(iter.size()); }
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ParallelBondBreakRecord,Serializable,
		"Record of broken parallel bonds, one entry per break in the order of breaking, written by :yref:`Law2_ScGeom_ParallelBondPhys_Brittle` and :yref:`ParallelBondEngine` when their ``recordBreaks`` is set. "
		"``delam.break_record`` turns it into numpy arrays and ``delam.write_break_record`` into CSV.",
		((std::vector<int>,iter,,Attr::readonly,"Iteration of each break [-]."))
		((std::vector<Real>,time,,Attr::readonly,"Time of each break [s]."))
		((std::vector<Vector3r>,pos,,Attr::readonly,"Contact point of each break [m]."))
		((std::vector<Vector3r>,normal,,Attr::readonly,"Bond normal (from particle 1 to 2) at each break [-]."))
		((std::vector<Vector2i>,ids,,Attr::readonly,"Particle ids of each break [-]."))
		((std::vector<int>,role,,Attr::readonly,"Role :yref:`id<ParallelBondRole.id>` of each break [-]."))
		((std::vector<Real>,GI,,Attr::readonly,"Mode I energy release rate $G_I$ at failure [J/m²]."))
		((std::vector<Real>,GII,,Attr::readonly,"Mode II energy release rate $G_{II}$ at failure [J/m²]."))
		((std::vector<Real>,energy,,Attr::readonly,"Elastic energy released by each break [J]."))
		,
		/* ctor */,
		/* py */
		.def("clear",&ParallelBondBreakRecord::clear,"Empty the record.")
		.def("__len__",&ParallelBondBreakRecord::size,"Number of recorded breaks.")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(ParallelBondBreakRecord);

} // namespace yade
