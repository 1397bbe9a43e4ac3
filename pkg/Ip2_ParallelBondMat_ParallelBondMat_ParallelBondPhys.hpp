// Creates ParallelBondPhys: bonds while a role is set, crack-face contacts otherwise.
#pragma once

#include "ParallelBondMat.hpp"
#include "ParallelBondPhys.hpp"
#include <core/Dispatching.hpp>

namespace yade {

class Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys : public IPhysFunctor {
public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction) override;
	// Turn an interaction with ScGeom and ParallelBondPhys into an intact bond of the given role, at its current geometry.
	static void bond(Interaction& interaction, const shared_ptr<ParallelBondRole>& role);
	void        pyBond(const shared_ptr<Interaction>& interaction, const shared_ptr<ParallelBondRole>& role);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys,IPhysFunctor,
		"Creates :yref:`ParallelBondPhys` for :yref:`Law2_ScGeom_ParallelBondPhys_Brittle`. "
		"While :yref:`bondRole<Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys.bondRole>` is set, every new interaction becomes an intact bond of that role, with its current distance as the unstressed length "
		"(so scripts set the role, create the interactions of that role, e.g. with :yref:`yade.utils.createInteraction`, and move to the next role). "
		"Without a role, new interactions are frictional crack-face contacts with stiffnesses from the materials as in :yref:`Ip2_FrictMat_FrictMat_FrictPhys`.",
		((shared_ptr<ParallelBondRole>,bondRole,,,"Role given to new interactions; ``None``: new interactions are frictional contacts, not bonds."))
		,
		/* ctor */,
		/* py */
		.def("bond",&Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys::pyBond,(boost::python::arg("interaction"),boost::python::arg("role")),
			"Make an existing interaction an intact bond of *role*, unstressed at the current geometry.")
	);
	// clang-format on
	FUNCTOR2D(ParallelBondMat, ParallelBondMat);
};
REGISTER_SERIALIZABLE(Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys);

} // namespace yade
