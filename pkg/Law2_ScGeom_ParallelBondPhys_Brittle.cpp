#include "Law2_ScGeom_ParallelBondPhys_Brittle.hpp"
#include <lib/base/LoggingUtils.hpp>
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>

namespace yade {

YADE_PLUGIN((Law2_ScGeom_ParallelBondPhys_Brittle));
CREATE_LOGGER(Law2_ScGeom_ParallelBondPhys_Brittle);

// F_n = k_n A u_n with u_n the opening since creation; F_s incremental in the rotated contact frame (Eqs. 4-5).
void Law2_ScGeom_ParallelBondPhys_Brittle::elasticForces(
        const ScGeom& geom, ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const
{
	const Real opening = phys.initialPenetration - geom.penetrationDepth;
	phys.normalForce   = -role.normalForce(opening, s) * geom.normal; // YADE's sign: positive along the normal in compression
	// ParallelBondPhys::rotateShear, with ScGeom's own (private) axes
	geom.rotate(phys.shearForce);
	phys.shearForce -= role.shearStiffness(s) * geom.shearIncrement();
}

void Law2_ScGeom_ParallelBondPhys_Brittle::elasticMoments(
        const ScGeom6D& geom, ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const
{
	phys.bendingMoment  = role.bendingMoment(geom.getBending(), s);
	phys.twistingMoment = role.twistingMoment(geom.getTwist(), geom.normal, s);
}

// Tractions of the parallel bond (Eqs. 8-9).
ParallelBondRole::Tractions Law2_ScGeom_ParallelBondPhys_Brittle::tractions(
        const ScGeom& geom, const ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const
{
	return role.tractions(-phys.normalForce.dot(geom.normal), phys.shearForce.squaredNorm(), phys.bendingMoment.norm(), phys.twistingMoment.norm(), s);
}

Real Law2_ScGeom_ParallelBondPhys_Brittle::storedEnergy(const ParallelBondPhys& phys, const ParallelBondRole& role, const ParallelBondRole::Section& s) const
{
	return role.storedEnergy(
	        phys.normalForce.squaredNorm(), phys.shearForce.squaredNorm(), phys.bendingMoment.squaredNorm(), phys.twistingMoment.squaredNorm(), s);
}

void Law2_ScGeom_ParallelBondPhys_Brittle::breakBond(const ScGeom& geom, ParallelBondPhys& phys, const Release& g, Real energy, const Interaction* I)
{
	if (scene->trackEnergy) scene->energy->add(energy, "bondFracture", fractureIx, /*reset*/ false);
	if (recordBreaks) {
#pragma omp critical(ParallelBondBreakRecord)
		breaks->add(scene->iter, scene->time, geom.contactPoint, geom.normal, I->getId1(), I->getId2(), phys.role->id, g.GI, g.GII, energy);
	}
	phys.bonded      = false;
	phys.normalForce = phys.shearForce = phys.bendingMoment = phys.twistingMoment = Vector3r::Zero();
	phys.kn                                                                       = phys.contactKn;
	phys.ks                                                                       = phys.contactKs;
}

// What is left of a broken bond: repulsion while the particles overlap, Coulomb friction, no tension.
bool Law2_ScGeom_ParallelBondPhys_Brittle::crackFaceContact(ScGeom& geom, ParallelBondPhys& phys)
{
	if (geom.penetrationDepth <= 0) {
		phys.normalForce = phys.shearForce = Vector3r::Zero();
		return false;
	}
	Real slip = 0;
	// ParallelBondPhys::rotateShear, with ScGeom's own (private) axes
	geom.rotate(phys.shearForce);
	const Real fn = ParallelBondPhys::crackFaceForces(
	        phys.kn, phys.ks, phys.tangensOfFrictionAngle, geom.penetrationDepth, geom.shearIncrement(), phys.shearForce, slip);
	phys.normalForce = fn * geom.normal;
	if (scene->trackEnergy and slip != 0) scene->energy->add(slip, "contactFriction", frictionIx, /*reset*/ false);
	if (scene->trackEnergy)
		scene->energy->add(ParallelBondPhys::contactEnergy(phys.kn, phys.ks, fn, phys.shearForce), "contactElastic", contactIx, /*reset*/ true);
	return true;
}

void Law2_ScGeom_ParallelBondPhys_Brittle::applyForces(const ScGeom& geom, const ParallelBondPhys& phys, const Interaction* I, bool moments)
{
	const Body::id_t id1 = I->getId1(), id2 = I->getId2();
	const Vector3r   shift2 = scene->isPeriodic ? scene->cell->intrShiftPos(I->cellDist) : Vector3r::Zero();
	applyForceAtContactPoint(
	        -phys.normalForce - phys.shearForce,
	        geom.contactPoint,
	        id1,
	        Body::byId(id1, scene)->state->pos,
	        id2,
	        Body::byId(id2, scene)->state->pos + shift2);
	if (moments) {
		const Vector3r moment = phys.bendingMoment + phys.twistingMoment;
		scene->forces.addTorque(id1, -moment);
		scene->forces.addTorque(id2, moment);
	}
}

bool Law2_ScGeom_ParallelBondPhys_Brittle::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	auto& geom = *static_cast<ScGeom*>(ig.get());
	auto& phys = *static_cast<ParallelBondPhys*>(ip.get());
	if (not phys.bonded) {
		if (not crackFaceContact(geom, phys)) return neverErase;
		applyForces(geom, phys, I, false);
		return true;
	}
	if (not phys.role) { // exceptions cannot leave the parallel loop: report and keep going as a contact
		LOG_ERROR("interaction " << I->getId1() << "-" << I->getId2() << " is bonded but its role is None: treated as broken");
		phys.bonded = false;
		phys.kn     = phys.contactKn;
		phys.ks     = phys.contactKs;
		return go(ig, ip, I);
	}
	const ParallelBondRole& role    = *phys.role;
	const auto              section = role.section(geom.radius1, geom.radius2);
	phys.kn                         = section.knA;
	phys.ks                         = role.shearStiffness(section);
	elasticForces(geom, phys, role, section);
	const auto* geom6 = role.moments ? dynamic_cast<const ScGeom6D*>(&geom) : nullptr;
	if (geom6) elasticMoments(*geom6, phys, role, section);
	else if (role.moments)
		LOG_ERROR_ONCE(
		        "ParallelBondRole '" << role.name
		                             << "' has moments but the geometry is not ScGeom6D: moments ignored (use Ig2_Sphere_Sphere_ScGeom6D)");
	if (role.breakable) {
		const auto t     = tractions(geom, phys, role, section);
		const Real index = role.failureIndex(t);
		noteIndex(role.id, index);
		if (index >= 1) { // Eq. 10 (ParallelBondRole::fails)
			breakBond(geom, phys, role.release(t), storedEnergy(phys, role, section), I);
			// Particles pressed together go on as a crack-face contact from the next step.
			return neverErase or geom.penetrationDepth > 0;
		}
	}
	if (scene->trackEnergy) scene->energy->add(storedEnergy(phys, role, section), "bondElastic", elasticIx, /*reset*/ true);
	applyForces(geom, phys, I, geom6 != nullptr);
	return true;
}

void Law2_ScGeom_ParallelBondPhys_Brittle::noteIndex(int roleId, Real index)
{
	const int tid = omp_get_thread_num();
	if (roleId < 0 or roleId >= 16 or tid >= int(indexRecords.size())) return;
	IndexRecord& r = indexRecords[tid];
	if (r.iter != scene->iter) {
		r.iter = scene->iter;
		r.byId.fill(0);
	}
	r.byId[roleId] = math::max(r.byId[roleId], index);
}

boost::python::list Law2_ScGeom_ParallelBondPhys_Brittle::pyMaxFailureIndexByRoleId() const
{
	long last = -1; // the last step any thread computed a breakable bond in
	for (const auto& r : indexRecords)
		last = std::max(last, r.iter);
	const Scene* s = Omega::instance().getScene().get();
	if (s and last < s->iter - 1) last = -2; // none in the last step: nothing is near failure here
	std::array<Real, 16> m {};
	for (const auto& r : indexRecords)
		if (r.iter == last)
			for (size_t k = 0; k < m.size(); k++)
				m[k] = math::max(m[k], r.byId[k]);
	boost::python::list out;
	for (Real v : m)
		out.append(v);
	return out;
}

} // namespace yade
