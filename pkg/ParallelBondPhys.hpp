// State of one parallel bond, or of the frictional contact left after it broke.
#pragma once

#include "ParallelBondRole.hpp"
#include <pkg/dem/FrictPhys.hpp>

namespace yade {

class ParallelBondPhys : public FrictPhys {
public:
	// A role made in Python is held here through boost.python's deleter, which needs the GIL; the InteractionLoop may
	// destroy the last bond of a role in one of its OpenMP threads, without it (ParallelBondPhys.cpp).
	virtual ~ParallelBondPhys();
	// Carry a shear force along with the contact frame's rotation since the last step: by the rotation of the normal
	// (orthonormalAxis = n_old x n) and the mean twist about it (twistAxis). The same arithmetic as ScGeom::rotate, which the law
	// functor calls (ScGeom's axes are private); the engine, which has no ScGeom, calls this (tests/test_engine.py: equal).
	static void rotateShear(Vector3r& fs, const Vector3r& orthonormalAxis, const Vector3r& twistAxis)
	{
		fs -= fs.cross(orthonormalAxis);
		fs -= fs.cross(twistAxis);
	}
	// A crack-face contact after its bond broke, for stiffnesses kn, ks [N/m] and friction tanPhi: the repulsion k_n * penetration
	// [N] (returned), and the shear force *fs*, rotated beforehand, incremented by -k_s du_s and capped by Coulomb's limit;
	// *slip* gets the energy the slip dissipated [J].
	static Real crackFaceForces(Real kn, Real ks, Real tanPhi, Real penetration, const Vector3r& shearIncrement, Vector3r& fs, Real& slip)
	{
		const Real fn = kn * penetration;
		fs -= ks * shearIncrement;
		slip = coulombSlip(fn, tanPhi, ks, fs);
		return fn;
	}
	// Elastic energy of a crack-face contact [J].
	static Real contactEnergy(Real kn, Real ks, Real fn, const Vector3r& fs)
	{
		return 0.5 * fn * fn / kn + ((ks > 0) ? 0.5 * fs.squaredNorm() / ks : Real(0));
	}
	// Coulomb limit of a crack-face contact: caps the shear force *fs* at tanPhi * fn; returns the energy dissipated by the slip [J].
	static Real coulombSlip(Real fn, Real tanPhi, Real ks, Vector3r& fs)
	{
		const Real maxFs = fn * tanPhi, norm = fs.norm();
		if (norm <= maxFs) return 0;
		const Vector3r trial = fs;
		fs *= maxFs / norm;
		return (ks > 0) ? (trial - fs).dot(fs) / ks : Real(0);
	}
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(ParallelBondPhys,FrictPhys,
		"Interaction physics of a parallel bond (section 2, Figs. 1-2 of Wan, Sheng, McCarthy, Yang, *A novel approach for 3D discrete element modelling the progressive delamination in unidirectional CFRP composites*, Engineering Fracture Mechanics 277 (2023) 108982) used by :yref:`Law2_ScGeom_ParallelBondPhys_Brittle`. "
		"While :yref:`bonded<ParallelBondPhys.bonded>`, :yref:`kn<NormPhys.kn>` and :yref:`ks<NormShearPhys.ks>` hold the bond's stiffnesses $k_nA$, $k_sA$ [N/m] (so that :yref:`GlobalStiffnessTimeStepper` sees them) "
		"and the shared parameters live in :yref:`role<ParallelBondPhys.role>`. After the bond broke, kn and ks are the crack-face contact stiffnesses and the interaction lasts only while the particles touch.",
		((shared_ptr<ParallelBondRole>,role,,,"Role of the bond (shared by all bonds of the role)."))
		((bool,bonded,false,,"Whether the bond is intact; false for a broken bond or a plain crack-face contact."))
		((Real,initialPenetration,0.,,"Penetration depth when the bond was created [m]; the bond's opening is measured from it, so bonds between particles that do not touch (negative value) work the same."))
		((Real,contactKn,0.,,"Normal stiffness of the crack-face contact after the bond broke [N/m]."))
		((Real,contactKs,0.,,"Shear stiffness of the crack-face contact after the bond broke [N/m]."))
		((Vector3r,bendingMoment,Vector3r::Zero(),,"Bending moment of the bond [N·m], as sustained by particle 2 (only for roles with :yref:`moments<ParallelBondRole.moments>`)."))
		((Vector3r,twistingMoment,Vector3r::Zero(),,"Twisting moment of the bond [N·m], as sustained by particle 2 (only for roles with :yref:`moments<ParallelBondRole.moments>`)."))
		,
		createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(ParallelBondPhys, FrictPhys);
};
REGISTER_SERIALIZABLE(ParallelBondPhys);

} // namespace yade
