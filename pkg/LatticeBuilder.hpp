// Bulk creation of spheres and bonds from arrays, for packings of millions of particles.
#pragma once

#include "ParallelBondRole.hpp"
#include <lib/serialization/Serializable.hpp>
#include <core/Body.hpp>
#include <core/Material.hpp>

namespace yade {

class LatticeBuilder : public Serializable {
public:
	// Spheres at centres (x0,y0,z0,x1,...), all of one radius and material; returns the id of the first.
	Body::id_t addSpheres(const std::vector<Real>& centres, Real radius, const shared_ptr<Material>& material, const std::vector<int>& groupMasks) const;
	// Bond every pair (ids1[k], ids2[k]) with the given role, unstressed at the current geometry; returns the number of bonds.
	long addBonds(const std::vector<int>& ids1, const std::vector<int>& ids2, const shared_ptr<ParallelBondRole>& role) const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(LatticeBuilder,Serializable,
		"Creates spheres and parallel bonds from arrays in C++ (no Python loop), for the ply packing generator (``delam.packing``). "
		"Bonds are made with the scene's :yref:`InteractionLoop` functors, as :yref:`yade.utils.createInteraction` does, and then given their :yref:`ParallelBondRole`.",
		/* no attributes */,
		/* ctor */,
		/* py */
		.def("addSpheres",&LatticeBuilder::addSpheres,(boost::python::arg("centres"),boost::python::arg("radius"),boost::python::arg("material"),boost::python::arg("groupMasks")),
			"Append spheres of *radius* [m] and *material* at *centres* (flat sequence x0, y0, z0, x1, ... [m]), with one :yref:`groupMask<Body.groupMask>` per sphere (or one for all); return the id of the first.")
		.def("addBonds",&LatticeBuilder::addBonds,(boost::python::arg("ids1"),boost::python::arg("ids2"),boost::python::arg("role")),
			"Create an intact bond of *role* between each pair of bodies ``ids1[k]``, ``ids2[k]``, unstressed at the current positions; return how many were made.")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(LatticeBuilder);

} // namespace yade
