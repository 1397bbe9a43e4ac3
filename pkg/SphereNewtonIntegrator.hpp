// NewtonIntegrator's leap-frog for scenes of standalone spheres, over a flat index of their states.
#pragma once

#include <pkg/dem/NewtonIntegrator.hpp>

namespace yade {

class SphereNewtonIntegrator : public NewtonIntegrator {
	// What the flat loop needs of one body, gathered when the body container changes.
	struct Entry {
		Body*      body;
		State*     state;
		Body::id_t id;
	};
	std::vector<Entry> entries;
	bool               indexFlat = false; // every body of the last index is one the flat loop can move
	int                nonviscIx = -1, kineticIx = -1;

	bool        reindex();
	const char* unsupported() const;
	void        flatStep();

public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(SphereNewtonIntegrator,NewtonIntegrator,
		"The leap-frog of :yref:`NewtonIntegrator` (translation, spherical rotation, Cundall's local :yref:`damping<NewtonIntegrator.damping>` of the 2nd order, :yref:`gravity<NewtonIntegrator.gravity>`, :yref:`blockedDOFs<State.blockedDOFs>`, :yref:`isDamped<State.isDamped>`, the kinetic and damping energies) in one flat loop over the scene's bodies, for scenes of standalone bodies integrated as spheres: the bonded lattices of the delamination tests. "
		"Its attributes are NewtonIntegrator's; a scene it cannot move the same way (periodic cell, clumps, :yref:`densityScaling<NewtonIntegrator.densityScaling>`, a :yref:`mask<NewtonIntegrator.mask>`, aspherical bodies with :yref:`exactAsphericalRot<NewtonIntegrator.exactAsphericalRot>`, MPI subdomains) is handed to NewtonIntegrator's own loop, step by step, so that any scene is integrated. "
		"The flat loop does NewtonIntegrator's arithmetic in its order, except the rotation increment $q=(\\cos(\\theta/2),\\sin(\\theta/2)\\,\\omega/|\\omega|)$, $\\theta=|\\omega|\\Delta t$, which for $\\theta<10^{-3}$ is taken from the series of $\\cos$ and $\\sin(\\theta/2)/\\theta$ (truncation below $10^{-19}$, i.e. rounding): a DEM step turns a particle by far less, and the series saves a square root, a division, a sine and a cosine per particle.",
		((bool,flat,false,(Attr::readonly|Attr::noSave),"Whether the last step took the flat loop (false: NewtonIntegrator's own, see :yref:`why<SphereNewtonIntegrator.why>`) [-]."))
		((std::string,why,"",(Attr::readonly|Attr::noSave),"Why the last step did not take the flat loop (empty when it did)."))
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(SphereNewtonIntegrator);

} // namespace yade
