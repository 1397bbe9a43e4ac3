// All parallel bonds of a scene in one loop over contiguous arrays: the fast path beside the law functor.
#pragma once

#include "ParallelBondBreakRecord.hpp"
#include "ParallelBondRole.hpp"
#include <core/Body.hpp>
#include <core/GlobalEngine.hpp>
#include <algorithm>
#include <array>
#include <tuple>

namespace yade {

class ParallelBondEngine : public GlobalEngine {
	// Particle state gathered once per step, so that the bond loop reads contiguous memory.
	// here: the particle is in this scene; own: this process integrates it (its subdomain, under yade.mpy; every particle in a
	// serial scene).
	struct Particle {
		Vector3r    pos, vel, angVel;
		Quaternionr ori;
		bool        here = false, own = false;
	};
	// Contact kinematics of one bond, as ScGeom computes them; arm1, arm2: distances from the centres to the contact point.
	struct Kinematics {
		Vector3r normal, shearIncrement, orthonormalAxis, twistAxis;
		Real     penetration, arm1, arm2;
	};
	// The kinematics of a block of consecutive bonds, one array per component: computed in one loop over the block that the
	// compiler vectorises (the particles' states gathered by index), then read bond by bond.
	static constexpr size_t blockSize = 32;
	struct KinematicsBlock {
		Real nx[blockSize], ny[blockSize], nz[blockSize];    // normal
		Real sx[blockSize], sy[blockSize], sz[blockSize];    // shear increment
		Real ox[blockSize], oy[blockSize], oz[blockSize];    // orthonormal axis
		Real tx[blockSize], ty[blockSize], tz[blockSize];    // twist axis
		Real penetration[blockSize], arm1[blockSize], arm2[blockSize];
		Kinematics operator[](size_t i) const
		{
			return Kinematics { Vector3r(nx[i], ny[i], nz[i]), Vector3r(sx[i], sy[i], sz[i]), Vector3r(ox[i], oy[i], oz[i]),
				            Vector3r(tx[i], ty[i], tz[i]), penetration[i], arm1[i], arm2[i] };
		}
	};
	// The parameters of a role that set the stable time step, as seen at the last step (to notice a change).
	struct RoleStiffness {
		Real kn, ks, radiusMultiplier;
		bool moments;
	};
	// Energy terms of one step [J].
	struct Energies {
		Real elastic = 0, fracture = 0, contactElastic = 0, friction = 0;
		Real maxIndex = 0; // the largest failure index of the step's breakable bonds (not an energy; reduced the same way)
		std::array<Real, 16> roleMaxIndex {}; // the same per role, for the first 16 roles (maxFailureIndexByRole)
	};
	// A contiguous range of bonds, summing its forces into its own buffer (from offset) over the particles it touches.
	struct Chunk {
		size_t begin = 0, end = 0, offset = 0;
	};
	// Where the bonds of one chunk add their forces: a bond's particles at its local1, local2 indices.
	struct Accumulator {
		Vector3r *force, *torque;
	};
	// Parameters once per bond type (role and radii): the role and the section with its constants.
	struct BondType {
		const ParallelBondRole*   role;
		ParallelBondRole::Section section;
	};
	static constexpr size_t                  nChunks = 32; // fixed, so that results do not depend on the number of threads
	std::vector<Particle>                    particles;
	std::vector<RoleStiffness>               seenRoles;
	std::vector<Chunk>                       chunks;
	std::vector<Vector3r>                    chunkForce, chunkTorque;
	std::vector<int>                         local1, local2;             // per bond: its particles' indices in its chunk's buffer
	std::vector<size_t>                      scatterStart, scatterIndex; // per particle: its buffer entries, in chunk order
	std::vector<int>                         bondType;                   // per bond: its index in types
	std::vector<BondType>                    types;
	std::vector<std::tuple<int, Real, Real>> typeKeys; // per type: role index, radius1, radius2
	size_t                                   layoutBodies = 0, layoutBonds = 0;
	Real                                     checkedDt        = -1; // O.dt of the last step, to notice a user's change
	bool                                     needOrientations = false;
	bool                                     allOwn           = false; // every body is here and integrated here (a serial scene)
	bool                                     stateChanged     = false; // a bond broke or a contact ended in the last step
	long                                     removed          = 0;

	long       chunk(size_t c, Real dt, Energies& e);
	void       gather(size_t nBodies);
	void       scatter(size_t nBodies);
	void       layout(size_t nBodies);
	Real       criticalTimeStep() const;
	void       limitTimeStep();
	void       kinematics(size_t first, size_t n, Real dt, KinematicsBlock& k) const;
	bool       computed(size_t b) const;
	void       bond(size_t b, const Kinematics& k, Energies& e, Accumulator& acc);
	void       crackFace(size_t b, const Kinematics& k, Energies& e, Accumulator& acc);
	Vector3r   relativeRotation(size_t b, const Vector3r& normal, Real& twist) const;
	void       breakBond(size_t b, const Kinematics& k, const ParallelBondRole::Release& g, Real energy);
	void       applyForce(size_t b, const Kinematics& k, const Vector3r& force1, const Vector3r& moment1, Accumulator& acc) const;
	bool       rolesChanged();
	void       refreshTypes();
	void       compact();
	template <class Keep> void keepOnly(Keep keep);

public:
	// Prefetch what a loop over the bodies by id reads a few iterations on: the Body of id + 16 (its State pointer) and the
	// first four cache lines of the State of id + 8. Each State is two pointers away (Body, then State); fetched ahead, the
	// loads of several particles overlap instead of each waiting for its own chain (gather, LatticeIntegrator).
	static void prefetchState(const std::vector<shared_ptr<Body>>& bodies, long id)
	{
		constexpr long ahead = 8;
		const long     n     = long(bodies.size());
		if (id + 2 * ahead < n and bodies[id + 2 * ahead]) __builtin_prefetch(&bodies[id + 2 * ahead]->state);
		if (id + ahead < n and bodies[id + ahead]) {
			const char* next = reinterpret_cast<const char*>(bodies[id + ahead]->state.get());
			for (int line = 0; line < 4; line++)
				__builtin_prefetch(next + 64 * line);
		}
	}
	void                action() override;
	long                adopt(bool all);
	long                keepComputed();
	long                size() const { return long(bonded.size()) - long(std::count(bonded.begin(), bonded.end(), -1)); }
	long                countIntact() const;
	boost::python::list pyRoles() const;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(ParallelBondEngine,GlobalEngine,
		"The parallel bonds of a scene computed in one loop over contiguous arrays, instead of one :yref:`Interaction` each in the :yref:`InteractionLoop`. "
		"The physics (the parallel bond of Wan, Sheng, McCarthy, Yang, *A novel approach for 3D discrete element modelling the progressive delamination in unidirectional CFRP composites*, Engineering Fracture Mechanics 277 (2023) 108982) is that of :yref:`Law2_ScGeom_ParallelBondPhys_Brittle` with :yref:`Ig2_Sphere_Sphere_ScGeom6D` (``avoidGranularRatcheting=False``), to rounding: "
		"the same kinematics, forces, moments, failure criterion (Eq. 10), crack-face contact after a break, break record and energy terms; the shared parameters stay in the :yref:`ParallelBondRole` objects.\n\n"
		"Put it after :yref:`ForceResetter` and call :yref:`adopt<ParallelBondEngine.adopt>` once the bonds exist (e.g. made by ``LatticeBuilder``): the intact bonds move from :yref:`O.interactions<Omega.interactions>` into the engine. "
		"Bonds between particles a collider could bring into contact (both :yref:`bounded<Body.bounded>` and allowed by the first collider's :yref:`groupMask<Body.groupMask>` rules, :yref:`avoidSelfInteractionMask<Collider.avoidSelfInteractionMask>` included) stay in the interaction container unless ``all=True``, so that a collider in the scene does not create a second interaction beside a bond. "
		"Particle orientations are read only where a role has :yref:`moments<ParallelBondRole.moments>`. "
		"The bonds are summed in a fixed number of chunks in a fixed order, so that a run gives the same result with any number of OpenMP threads; :yref:`O.dt<Omega.dt>` above the bonds' stable step is reduced, with a warning (:yref:`limitDt<ParallelBondEngine.limitDt>`). A broken bond is a frictional contact while its particles touch and is dropped afterwards; periodic scenes are not supported.\n\n"
		"Under :ref:`yade.mpy<mpy>` each process computes the bonds of which it holds both particles and integrates one (the body's :yref:`subdomain<Body.subdomain>` equal to the scene's): a bond between two subdomains is computed on both, with the same arithmetic, and its energies and its break are counted on the process of its first particle only (``delam.mpi`` reduces them).",
		((bool,recordBreaks,false,,"Record every break in :yref:`breaks<ParallelBondEngine.breaks>`; nothing is recorded otherwise."))
		((shared_ptr<ParallelBondBreakRecord>,breaks,new ParallelBondBreakRecord,,"The break record (may be shared with the law functor)."))
		((std::vector<shared_ptr<ParallelBondRole>>,roleTable,,Attr::hidden,"Roles of the held bonds (``roles`` in Python)."))
		((std::vector<int>,id1,,Attr::readonly,"First particle of each bond [-]."))
		((std::vector<int>,id2,,Attr::readonly,"Second particle of each bond [-]."))
		((std::vector<int>,role,,Attr::readonly,"Index of each bond's role in ``roles`` [-]."))
		((std::vector<int>,bonded,,Attr::readonly,"State of each bond: 1 intact, 0 broken (crack-face contact), -1 dropped (removed at the next compaction) [-]."))
		((std::vector<Real>,radius1,,Attr::readonly,"Radius of particle 1 [m]."))
		((std::vector<Real>,radius2,,Attr::readonly,"Radius of particle 2 [m]."))
		((std::vector<Real>,initialPenetration,,Attr::readonly,"Penetration depth when the bond was made [m]; the opening is measured from it."))
		((std::vector<Vector3r>,normal,,Attr::readonly,"Bond normal from particle 1 to 2 [-]."))
		((std::vector<Vector3r>,shearForce,,Attr::readonly,"Shear force of the bond as sustained by particle 2, YADE's sign [N]."))
		((std::vector<Quaternionr>,rotation0,,Attr::hidden,"Relative orientation of the particles when the bond was made, $q_1^{0*}q_2^0$ (for roles with moments)."))
		((std::vector<Vector3r>,contact,,Attr::readonly,"Crack-face contact of each bond after it breaks: normal stiffness [N/m], shear stiffness [N/m], friction coefficient [-]."))
		((bool,limitDt,true,,"Reduce :yref:`O.dt<Omega.dt>` to :yref:`criticalDt<ParallelBondEngine.criticalDt>` (with a warning) when it is larger."))
		((Real,criticalDt,0,(Attr::readonly|Attr::noSave),"Time step below which the held bonds are stable by Gershgorin's bound, $\\min\\sqrt{2m/k}$ over the particles' translations and rotations, $k$ the sum of a particle's bonds' largest stiffnesses (per unit of the inertia :yref:`LatticeIntegrator.massScale` gives each axis, which makes it depend on the bonds' directions) [s]; updated when the bonds, the roles' stiffnesses or :yref:`O.dt<Omega.dt>` change."))
		((Real,maxFailureIndex,0,(Attr::readonly|Attr::noSave),"Largest failure index (left side of Eq. 10, or of the role's :yref:`criterion<ParallelBondRole.criterion>`) over the breakable bonds in the last step, the bonds that broke in it included [-]: how near the interface is to its next break, at no extra cost."))
		((std::vector<Real>,maxFailureIndexByRole,,(Attr::readonly|Attr::noSave),"``maxFailureIndex`` of each role in :yref:`roles<ParallelBondEngine.roles>` (0 for a role that cannot break or has no intact bond; NaN from the 17th role on) [-]: how near a given kind of bond (say the crack front's primary bonds) is to failure."))
		((bool,compactDropped,true,,"Drop the bonds that broke and separated from the arrays once they are a sixteenth of them (a shorter loop). Off, every bond keeps its place and its chunk: ``delam.mpi`` turns it off, since a process drops only the bonds it computes, and the chunks, and with them the grouping of each particle's sums, would differ from process to process."))
		((std::vector<long>,chunkEnds,,Attr::hidden,"End (one past the last bond) of each chunk when the bonds are those kept by :yref:`keepComputed<ParallelBondEngine.keepComputed>`, empty otherwise (the chunks split the list evenly) [-]."))
		((long,dtLimited,0,Attr::readonly,"How many times :yref:`O.dt<Omega.dt>` was reduced to :yref:`criticalDt<ParallelBondEngine.criticalDt>` [-]."))
		((int,elasticIx,-1,(Attr::hidden|Attr::noSave),"Index of ``bondElastic`` in :yref:`O.energy<Omega.energy>`."))
		((int,fractureIx,-1,(Attr::hidden|Attr::noSave),"Index of ``bondFracture`` in :yref:`O.energy<Omega.energy>`."))
		((int,contactIx,-1,(Attr::hidden|Attr::noSave),"Index of ``contactElastic`` in :yref:`O.energy<Omega.energy>`."))
		((int,frictionIx,-1,(Attr::hidden|Attr::noSave),"Index of ``contactFriction`` in :yref:`O.energy<Omega.energy>`."))
		,
		/* ctor */,
		/* py */
		.def("adopt",&ParallelBondEngine::adopt,(boost::python::arg("all")=false),
			"Move the intact parallel bonds of :yref:`O.interactions<Omega.interactions>` into the engine (see the class description for the ones left there unless *all*); return how many were moved. Bonds already held are kept.")
		.def("keepComputed",&ParallelBondEngine::keepComputed,
			"Drop the bonds this process does not compute (under :ref:`yade.mpy<mpy>`, after the split: those without both particles here or without one it integrates), so that a process holds its share of the bonds and not all of them; return how many were dropped. The bonds kept stay in the chunks they had, so each particle's forces are summed in the same grouping as before. Call it only while bodies do not migrate: a bond dropped is not brought back.")
		.def("__len__",&ParallelBondEngine::size,"Number of bonds and crack-face contacts held.")
		.def("countIntact",&ParallelBondEngine::countIntact,"Number of intact bonds held.")
		.add_property("roles",&ParallelBondEngine::pyRoles,"The :yref:`ParallelBondRole` objects of the held bonds (``role`` indexes them).")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(ParallelBondEngine);

} // namespace yade
