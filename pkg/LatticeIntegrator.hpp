// NewtonIntegrator's leap-frog for a scene of spheres, in one flat loop: the integration of a bonded lattice.
#pragma once

#include <pkg/dem/NewtonIntegrator.hpp>

namespace yade {

class LatticeIntegrator : public NewtonIntegrator {
	// Why the fast loop cannot take this step, or nullptr: a case it leaves to NewtonIntegrator's own loop.
	const char* unsupported();
	// What a block of bodies adds to the step's maxima and energy terms.
	struct Sums {
		Real maxDisp = 0, dissipated = 0, kinTrans = 0, kinRot = 0, gravityWork = 0;
		bool other   = false; // a body the fast loop does not integrate
	};
	void integrate(); // the fast loop
	void integrateRange(long begin, long end, const Vector3r* force, const Vector3r* torque, Sums& sums);
	// Whether the fast loop integrates this body: a standalone sphere (not a clump or its member, not aspherical).
	static bool supported(const Body& b) { return b.isStandalone() and not b.isAspherical(); }
	size_t      checkedBodies = size_t(-1); // size of the body container at the last full scan of the flags
	bool        otherBodies   = false;      // a body the fast loop does not integrate was seen

public:
	void action() override;
	Real kineticEnergy() const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(LatticeIntegrator,NewtonIntegrator,
		"NewtonIntegrator's leap-frog (the same translation, Cundall's local damping of the accelerations, :yref:`blockedDOFs<State.blockedDOFs>`, gravity and spherical rotation) in one flat loop over the bodies, for a scene of spheres such as a bonded lattice: the particles' :yref:`State` objects are fetched ahead (each is two pointers away), the damping's signs are taken without branches, a small rotation increment's quaternion comes from its series and the orientation's renormalisation from one Newton step (errors far below rounding), each body's force and torque are read from the force container's arrays, and the loop is compiled for baseline x86-64 and for x86-64-v3 (AVX2; chosen at load time) without fused multiply-adds, which would round otherwise; so the results equal NewtonIntegrator's to rounding at a fraction of its cost, and are the same on either instruction set. "
		"Every attribute is NewtonIntegrator's and means the same; a collider reads :yref:`maxVelocitySq<NewtonIntegrator.maxVelocitySq>` as from NewtonIntegrator.\n\n"
		"A step it does not cover falls back to NewtonIntegrator's own loop, with the same result: a periodic cell, clumps, an :yref:`aspherical<Body.aspherical>` body, density scaling or body callbacks. The bodies' flags are read in each step's own loop, for the next step: a clump is noticed at once (it adds a body), while a body made :yref:`aspherical<Body.aspherical>` between steps, no body being added, is integrated as a sphere for one more step. With :yref:`O.trackEnergy<Omega.trackEnergy>` it adds NewtonIntegrator's energy terms (kinetic, ``nonviscDamp``, ``gravWork``), each summed over the bodies once per step. :yref:`fallbacks<LatticeIntegrator.fallbacks>` counts those steps.",
		((long,fallbacks,0,Attr::readonly,"Steps integrated by NewtonIntegrator's own loop, because of a case the fast loop does not cover (see the class description) [-]."))
		((Vector3r,massScale,Vector3r::Ones(),,"Each body's translational inertia along the global x, y and z axes as a multiple of its :yref:`mass<State.mass>` [-] (selective mass scaling): a body accelerates by $F_i/(m s_i)$ along axis $i$ and its kinetic energy is $\\sum_i m s_i v_i^2/2$. Above 1 along the fibres (with the moments of inertia scaled in :yref:`State.inertia`), the stiff axial and rotational modes of a fibre lattice slow down, so that its critical time step grows, while its bending (the loading mode of a delamination test) hardly changes. (1, 1, 1), the default, is NewtonIntegrator's arithmetic; any other value needs this loop (no fallback: NewtonIntegrator has one mass per body)."))
		,
		/* ctor */,
		/* py */
		.def("kineticEnergy",&LatticeIntegrator::kineticEnergy,"Kinetic energy of the bodies as this integrator moves them [J]: $\\sum m (s \\circ v) \\cdot v / 2 + \\omega \\cdot (I \\circ \\omega) / 2$ with :yref:`massScale<LatticeIntegrator.massScale>` $s$ (``utils.kineticEnergy()`` when it is (1, 1, 1)).")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(LatticeIntegrator);

} // namespace yade
