#include "ParallelBondEngine.hpp"
#include "ParallelBondPhys.hpp"
#include <lib/base/LoggingUtils.hpp>
#include <lib/high-precision/Constants.hpp>
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Collider.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <algorithm>
#include <map>
#include <stdexcept>
#ifdef YADE_OPENMP
#include <omp.h>
#endif

namespace yade {

YADE_PLUGIN((ParallelBondEngine));
CREATE_LOGGER(ParallelBondEngine);

namespace {
	int threadNum()
	{
#ifdef YADE_OPENMP
		return omp_get_thread_num();
#else
		return 0;
#endif
	}
	int threadCount()
	{
#ifdef YADE_OPENMP
		return omp_get_max_threads();
#else
		return 1;
#endif
	}
}

void ParallelBondEngine::gather(size_t nBodies)
{
	particles.resize(nBodies);
	const auto& bodies = *scene->bodies;
#pragma omp parallel for schedule(static)
	for (long id = 0; id < long(nBodies); id++) {
		const auto& b = bodies[id];
		if (not b) continue;
		const State& s  = *b->state;
		Particle&    p  = particles[id];
		p.pos           = s.pos;
		p.vel           = s.vel;
		p.angVel        = s.angVel;
		if (needOrientations) p.ori = s.ori;
	}
}

// Sum the threads' force and torque buffers into the scene, and zero them for the next step.
void ParallelBondEngine::scatter(size_t nBodies, int nThreads)
{
#pragma omp parallel for schedule(static)
	for (long id = 0; id < long(nBodies); id++) {
		Vector3r f = Vector3r::Zero(), t = Vector3r::Zero();
		for (int th = 0; th < nThreads; th++) {
			Vector3r& tf = threadForce[th * nBodies + id];
			Vector3r& tt = threadTorque[th * nBodies + id];
			f += tf;
			t += tt;
			tf = tt = Vector3r::Zero();
		}
		if (f != Vector3r::Zero()) scene->forces.addForce(id, f);
		if (t != Vector3r::Zero()) scene->forces.addTorque(id, t);
	}
}

// Normal, penetration, contact point and shear increment as Ig2_Sphere_Sphere_ScGeom (avoidGranularRatcheting=False).
ParallelBondEngine::Kinematics ParallelBondEngine::kinematics(size_t b, Real dt) const
{
	const Particle& p1 = particles[id1[b]];
	const Particle& p2 = particles[id2[b]];
	Kinematics      k;
	const Vector3r  d    = p2.pos - p1.pos;
	const Real      dist = d.norm();
	k.normal             = d / dist;
	k.penetration        = radius1[b] + radius2[b] - dist;
	k.contactPoint       = p1.pos + (radius1[b] - 0.5 * k.penetration) * k.normal;
	// rotation of the contact frame since the last step, to carry the shear force along
	k.orthonormalAxis        = normal[b].cross(k.normal);
	k.twistAxis              = (dt * 0.5 * normal[b].dot(p1.angVel + p2.angVel)) * normal[b];
	const Vector3r relative  = (p2.vel + p2.angVel.cross(k.contactPoint - p2.pos)) - (p1.vel + p1.angVel.cross(k.contactPoint - p1.pos));
	k.shearIncrement         = (relative - k.normal.dot(relative) * k.normal) * dt;
	return k;
}

// Relative rotation of the two particles since bonding, split into bending (vector) and twist, as ScGeom6D.
Vector3r ParallelBondEngine::relativeRotation(size_t b, const Vector3r& n, Real& twist) const
{
	const Particle& p1 = particles[id1[b]];
	const Particle& p2 = particles[id2[b]];
	Quaternionr     delta((p1.ori * orientation1[b].conjugate()) * (orientation2[b] * p2.ori.conjugate()));
	delta.normalize();
	AngleAxisr aa(delta);
	if (math::isnan(aa.angle())) aa.angle() = 0; // Eigen gives NaN near the identity
	if (aa.angle() > Mathr::PI) aa.angle() -= Mathr::TWO_PI;
	twist = aa.angle() * aa.axis().dot(n);
	return aa.angle() * aa.axis() - twist * n;
}

void ParallelBondEngine::applyForce(size_t b, const Kinematics& k, const Vector3r& f1, Vector3r* force, Vector3r* torque) const
{
	const int i = id1[b], j = id2[b];
	force[i] += f1;
	force[j] -= f1;
	torque[i] += (k.contactPoint - particles[i].pos).cross(f1);
	torque[j] -= (k.contactPoint - particles[j].pos).cross(f1);
}

// An intact bond: elastic forces and moments (Eqs. 4-7), then the failure check (Eq. 10).
void ParallelBondEngine::bond(size_t b, const Kinematics& k, Energies& e, Vector3r* force, Vector3r* torque)
{
	const ParallelBondRole& r = *roleTable[role[b]];
	const auto              s = r.section(radius1[b], radius2[b]);
	normalForce[b]            = r.kn * s.area * (initialPenetration[b] - k.penetration);
	Vector3r& fs              = shearForce[b];
	fs -= fs.cross(k.orthonormalAxis);
	fs -= fs.cross(k.twistAxis);
	fs -= (r.ks * s.area) * k.shearIncrement;
	if (r.moments) {
		Real twist;
		bendingMoment[b]  = (r.kn * s.inertia) * relativeRotation(b, k.normal, twist);
		twistingMoment[b] = r.ks * s.polar * twist;
	}
	const Real fn = normalForce[b];
	const Real fs2 = fs.squaredNorm(), mb2 = bendingMoment[b].squaredNorm(), mt2 = twistingMoment[b] * twistingMoment[b];
	if (r.breakable) {
		const auto g = r.release(fn, math::sqrt(fs2), math::sqrt(mb2), math::abs(twistingMoment[b]), s);
		if (r.fails(g)) {
			const Real released = r.storedEnergy(fn * fn, fs2, mb2, mt2, s);
			e.fracture += released;
			breakBond(b, k, g, released);
			return;
		}
	}
	if (scene->trackEnergy) e.elastic += r.storedEnergy(fn * fn, fs2, mb2, mt2, s);
	applyForce(b, k, fn * k.normal - fs, force, torque);
	if (r.moments) {
		const Vector3r moment = bendingMoment[b] + twistingMoment[b] * k.normal;
		torque[id1[b]] -= moment;
		torque[id2[b]] += moment;
	}
}

void ParallelBondEngine::breakBond(size_t b, const Kinematics& k, const ParallelBondRole::Release& g, Real energy)
{
	if (recordBreaks) {
#pragma omp critical(ParallelBondBreakRecord)
		breaks->add(scene->iter, scene->time, k.contactPoint, k.normal, id1[b], id2[b], roleTable[role[b]]->id, g.GI, g.GII, energy);
	}
	normalForce[b]    = 0;
	shearForce[b]     = bendingMoment[b] = Vector3r::Zero();
	twistingMoment[b] = 0;
	// particles pressed together go on as a crack-face contact from the next step
	bonded[b] = (k.penetration > 0) ? 0 : -1;
}

// What is left of a broken bond: repulsion while the particles overlap, Coulomb friction, no tension.
void ParallelBondEngine::crackFace(size_t b, const Kinematics& k, Energies& e, Vector3r* force, Vector3r* torque)
{
	if (k.penetration <= 0) {
		bonded[b]      = -1;
		normalForce[b] = 0;
		shearForce[b]  = Vector3r::Zero();
		return;
	}
	const Real kn = contact[b][0], ks = contact[b][1];
	const Real fn  = kn * k.penetration;
	Vector3r&  fs  = shearForce[b];
	fs -= fs.cross(k.orthonormalAxis);
	fs -= fs.cross(k.twistAxis);
	fs -= ks * k.shearIncrement;
	e.friction += ParallelBondPhys::coulombSlip(fn, contact[b][2], ks, fs);
	if (scene->trackEnergy) e.contactElastic += 0.5 * fn * fn / kn + ((ks > 0) ? 0.5 * fs.squaredNorm() / ks : Real(0));
	normalForce[b] = -fn;
	applyForce(b, k, -fn * k.normal - fs, force, torque);
}

void ParallelBondEngine::action()
{
	if (id1.empty()) return;
	const size_t nBodies  = scene->bodies->size();
	const int    nThreads = threadCount();
	if (threadForce.size() != nBodies * nThreads) {
		threadForce.assign(nBodies * nThreads, Vector3r::Zero());
		threadTorque.assign(nBodies * nThreads, Vector3r::Zero());
	}
	needOrientations = false;
	for (const auto& r : roleTable)
		needOrientations = needOrientations or r->moments;
	gather(nBodies);
	const Real dt = scene->dt;
	Real       elastic = 0, fracture = 0, contactElastic = 0, friction = 0;
	long       dropped = 0;
#pragma omp parallel for schedule(static) reduction(+ : elastic, fracture, contactElastic, friction, dropped)
	for (long b = 0; b < long(id1.size()); b++) {
		if (bonded[b] < 0) continue;
		const int        th = threadNum();
		Energies         e;
		const Kinematics k = kinematics(b, dt);
		if (bonded[b]) bond(b, k, e, &threadForce[th * nBodies], &threadTorque[th * nBodies]);
		else
			crackFace(b, k, e, &threadForce[th * nBodies], &threadTorque[th * nBodies]);
		normal[b] = k.normal;
		elastic += e.elastic;
		fracture += e.fracture;
		contactElastic += e.contactElastic;
		friction += e.friction;
		dropped += (bonded[b] < 0);
	}
	scatter(nBodies, nThreads);
	if (scene->trackEnergy) {
		scene->energy->add(elastic, "bondElastic", elasticIx, /*reset*/ true);
		scene->energy->add(contactElastic, "contactElastic", contactIx, /*reset*/ true);
		if (fracture != 0) scene->energy->add(fracture, "bondFracture", fractureIx, /*reset*/ false);
		if (friction != 0) scene->energy->add(friction, "contactFriction", frictionIx, /*reset*/ false);
	}
	removed += dropped;
	if (removed > long(id1.size()) / 16) compact();
}

// Drop the entries of bonds that broke and separated, keeping the order of the others.
void ParallelBondEngine::compact()
{
	size_t out = 0;
	for (size_t b = 0; b < id1.size(); b++) {
		if (bonded[b] < 0) continue;
		id1[out]                = id1[b];
		id2[out]                = id2[b];
		role[out]               = role[b];
		bonded[out]             = bonded[b];
		radius1[out]            = radius1[b];
		radius2[out]            = radius2[b];
		initialPenetration[out] = initialPenetration[b];
		normal[out]             = normal[b];
		normalForce[out]        = normalForce[b];
		shearForce[out]         = shearForce[b];
		bendingMoment[out]      = bendingMoment[b];
		twistingMoment[out]     = twistingMoment[b];
		orientation1[out]       = orientation1[b];
		orientation2[out]       = orientation2[b];
		contact[out]            = contact[b];
		out++;
	}
	for (auto* v : { &id1, &id2, &role, &bonded })
		v->resize(out);
	for (auto* v : { &radius1, &radius2, &initialPenetration, &normalForce, &twistingMoment })
		v->resize(out);
	for (auto* v : { &normal, &shearForce, &bendingMoment, &contact })
		v->resize(out);
	orientation1.resize(out);
	orientation2.resize(out);
	removed = 0;
}

long ParallelBondEngine::adopt(bool all)
{
	if (not scene) scene = Omega::instance().getScene().get();
	if (scene->isPeriodic) throw std::invalid_argument("ParallelBondEngine.adopt: periodic scenes are not supported");
	bool collider = false;
	for (const auto& e : scene->engines)
		collider = collider or bool(dynamic_cast<Collider*>(e.get()));
	struct Taken {
		shared_ptr<Interaction> I;
		int                     roleIndex;
	};
	std::vector<Taken>                 taken;
	std::map<const ParallelBondRole*, int> index;
	for (size_t r = 0; r < roleTable.size(); r++)
		index[roleTable[r].get()] = int(r);
	for (const auto& I : *scene->interactions) {
		if (not I->isReal()) continue;
		const auto* phys = dynamic_cast<const ParallelBondPhys*>(I->phys.get());
		const auto* geom = dynamic_cast<const ScGeom*>(I->geom.get());
		if (not phys or not geom or not phys->bonded or not phys->role) continue;
		const Body* b1 = Body::byId(I->getId1(), scene).get();
		const Body* b2 = Body::byId(I->getId2(), scene).get();
		if (collider and not all and b1->isBounded() and b2->isBounded() and b1->maskCompatible(b2->groupMask)) continue;
		auto found = index.find(phys->role.get());
		if (found == index.end()) {
			found = index.emplace(phys->role.get(), int(roleTable.size())).first;
			roleTable.push_back(phys->role);
		}
		taken.push_back({ I, found->second });
	}
	// bonds sorted by their particles, so that neighbouring bonds touch neighbouring memory
	std::sort(taken.begin(), taken.end(), [](const Taken& a, const Taken& b) {
		return std::make_pair(a.I->getId1(), a.I->getId2()) < std::make_pair(b.I->getId1(), b.I->getId2());
	});
	for (const auto& t : taken) {
		const auto& phys  = static_cast<const ParallelBondPhys&>(*t.I->phys);
		const auto& geom  = static_cast<const ScGeom&>(*t.I->geom);
		const auto* geom6 = dynamic_cast<const ScGeom6D*>(&geom);
		id1.push_back(t.I->getId1());
		id2.push_back(t.I->getId2());
		role.push_back(t.roleIndex);
		bonded.push_back(1);
		radius1.push_back(geom.radius1);
		radius2.push_back(geom.radius2);
		initialPenetration.push_back(phys.initialPenetration);
		normal.push_back(geom.normal);
		normalForce.push_back(-phys.normalForce.dot(geom.normal));
		shearForce.push_back(phys.shearForce);
		bendingMoment.push_back(phys.bendingMoment);
		twistingMoment.push_back(phys.twistingMoment.dot(geom.normal));
		orientation1.push_back(geom6 ? geom6->initialOrientation1 : Body::byId(t.I->getId1(), scene)->state->ori);
		orientation2.push_back(geom6 ? geom6->initialOrientation2 : Body::byId(t.I->getId2(), scene)->state->ori);
		contact.push_back(Vector3r(phys.contactKn, phys.contactKs, phys.tangensOfFrictionAngle));
	}
	for (const auto& t : taken)
		scene->interactions->erase(t.I->getId1(), t.I->getId2(), t.I->linIx);
	return long(taken.size());
}

long ParallelBondEngine::countIntact() const { return long(std::count(bonded.begin(), bonded.end(), 1)); }

boost::python::list ParallelBondEngine::pyRoles() const
{
	boost::python::list out;
	for (const auto& r : roleTable)
		out.append(r);
	return out;
}

} // namespace yade
