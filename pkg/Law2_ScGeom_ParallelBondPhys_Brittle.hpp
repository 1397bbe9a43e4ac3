// Linear elastic, brittle parallel bond failing by the mode-mixity criterion (paper Eqs. 4-10).
#pragma once

#include "ParallelBondBreakRecord.hpp"
#include "ParallelBondPhys.hpp"
#include <core/Dispatching.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <array>
#include <omp.h>

namespace yade {

class Law2_ScGeom_ParallelBondPhys_Brittle : public LawFunctor {
	using Release = ParallelBondRole::Release;
	void elasticForces(const ScGeom& geom, ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const;
	void elasticMoments(const ScGeom6D& geom, ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const;
	ParallelBondRole::Tractions
	     tractions(const ScGeom& geom, const ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const;
	Real storedEnergy(const ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const;
	void breakBond(const ScGeom& geom, ParallelBondPhys& phys, const Release& g, Real energy, const Interaction* I);
	bool crackFaceContact(ScGeom& geom, ParallelBondPhys& phys);
	void applyForces(const ScGeom& geom, const ParallelBondPhys& phys, const Interaction* I, bool moments);
	// The largest failure index of each role id in the step, one record per thread (threads run go() concurrently): a record
	// from an older step is stale and reset by its thread on first use.
	struct IndexRecord {
		long                 iter = -1;
		std::array<Real, 16> byId {};
	};
	std::vector<IndexRecord> indexRecords;
	void                     noteIndex(int roleId, Real index);

public:
	boost::python::list pyMaxFailureIndexByRoleId() const;
	bool go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I) override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_ParallelBondPhys_Brittle,LawFunctor,
		"Parallel bond, linear elastic and brittle (section 2, Eqs. 4-10 of Wan, Sheng, McCarthy, Yang, *A novel approach for 3D discrete element modelling the progressive delamination in unidirectional CFRP composites*, Engineering Fracture Mechanics 277 (2023) 108982; 'the paper' below), for :yref:`ParallelBondPhys` made by :yref:`Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys`.\n\n"
		"Normal force $F_n=k_nA\\,u_n$ (tension positive, $u_n$ the opening since the bond was created), shear force accumulated from shear displacement increments, $\\Delta F_s=-k_sA\\,\\Delta u_s$, rotated with the contact frame; "
		"for roles with :yref:`moments<ParallelBondRole.moments>` also bending and twisting moments $k_nI\\theta_b$, $k_sJ\\theta_t$ from the relative rotations of :yref:`ScGeom6D`. "
		"The bond breaks when $G_I/G_{Ic}+G_{II}/G_{IIc}\\ge1$ (Eq. 10), with $G_I=\\langle\\sigma\\rangle^2/(2k_n)$ and $G_{II}=\\tau^2/(2k_s)$; pure compression never breaks it. "
		"A broken bond carries no tension and no cohesion: while its particles touch it is a frictional contact (normal stiffness, Coulomb friction), otherwise the interaction is removed.\n\n"
		"Bonds need the relative velocity at the contact point: give the scene's :yref:`Ig2_Sphere_Sphere_ScGeom` :yref:`avoidGranularRatcheting<Ig2_Sphere_Sphere_ScGeom.avoidGranularRatcheting>` = False "
		"(otherwise the shear increment of a bond whose length $L$ differs from $R_1+R_2$ is scaled by $(R_1+R_2)/L$); ``delam.check_engines()`` checks it.\n\n"
		"With :yref:`O.trackEnergy<Omega.trackEnergy>`, ``bondElastic`` (stored in intact bonds), ``bondFracture`` (released at breaks, cumulative), ``contactElastic`` and ``contactFriction`` (crack faces) go into :yref:`O.energy<Omega.energy>`; without it no energy is computed.",
		((bool,recordBreaks,false,,"Record every break in :yref:`breaks<Law2_ScGeom_ParallelBondPhys_Brittle.breaks>`; nothing is recorded otherwise."))
		((shared_ptr<ParallelBondBreakRecord>,breaks,new ParallelBondBreakRecord,,"The break record (may be shared with a :yref:`ParallelBondEngine`)."))
		((bool,neverErase,false,,"Keep broken interactions whose particles do not touch (for another law acting on them)."))
		((int,elasticIx,-1,(Attr::hidden|Attr::noSave),"Index of ``bondElastic`` in :yref:`O.energy<Omega.energy>`."))
		((int,fractureIx,-1,(Attr::hidden|Attr::noSave),"Index of ``bondFracture`` in :yref:`O.energy<Omega.energy>`."))
		((int,contactIx,-1,(Attr::hidden|Attr::noSave),"Index of ``contactElastic`` in :yref:`O.energy<Omega.energy>`."))
		((int,frictionIx,-1,(Attr::hidden|Attr::noSave),"Index of ``contactFriction`` in :yref:`O.energy<Omega.energy>`."))
		,
		/* ctor */ indexRecords.resize(std::max(1, omp_get_max_threads()));,
		/* py */
		.add_property("maxFailureIndexByRoleId",&Law2_ScGeom_ParallelBondPhys_Brittle::pyMaxFailureIndexByRoleId,
			"Largest failure index (left side of Eq. 10, or of the role's :yref:`criterion<ParallelBondRole.criterion>`) of the intact breakable bonds this functor computed in the last step, the bonds that broke in it included, for each role :yref:`id<ParallelBondRole.id>` 0-15 (index = id; 0 where it computed no such bond) [-]: how near its bonds are to failure, as :yref:`ParallelBondEngine.maxFailureIndexByRole` for the engine's.")
	);
	// clang-format on
	FUNCTOR2D(ScGeom, ParallelBondPhys);
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Law2_ScGeom_ParallelBondPhys_Brittle);

} // namespace yade
