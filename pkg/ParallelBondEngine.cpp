#include "ParallelBondEngine.hpp"
#include "LatticeIntegrator.hpp"
#include "ParallelBondPhys.hpp"
#include <lib/base/LoggingUtils.hpp>
#include <lib/high-precision/Constants.hpp>
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/common/Collider.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace yade {

YADE_PLUGIN((ParallelBondEngine));
CREATE_LOGGER(ParallelBondEngine);

// The per-bond functions are small and called once per bond and step: keep them in the loop's body.
#define YADE_BOND_INLINE [[gnu::always_inline]] inline

void ParallelBondEngine::gather(size_t nBodies)
{
	particles.resize(nBodies);
	const auto& bodies = scene->bodies->body; // the container's vector: BodyContainer::operator[] is not inline
	bool        all    = true;
#pragma omp parallel for schedule(static) reduction(&& : all)
	for (long id = 0; id < long(nBodies); id++) {
		prefetchState(bodies, id);
		const auto& b = bodies[id];
		Particle&   p = particles[id];
		p.here        = bool(b);
		if (not b) {
			p.own = all = false;
			continue;
		}
		p.own          = b->subdomain == scene->subdomain;
		all            = all and p.own;
		const State& s = *b->state;
		p.pos          = s.pos;
		p.vel          = s.vel;
		p.angVel       = s.angVel;
		if (needOrientations) p.ori = s.ori;
	}
	allOwn = all;
}

// Add the chunks' forces and torques to the scene, in chunk order (each chunk zeroes its own at its start). Each particle's sum is
// added by one thread straight into the container's total (which its sync() keeps): no per-thread copies to merge.
void ParallelBondEngine::scatter(size_t nBodies)
{
	// the container holds every particle; addMaxId, unlike adding a zero force, leaves it synced (after ForceResetter) when
	// its size is enough, so that the integrator's sync() does not sum the empty per-thread buffers over every body
	scene->forces.addMaxId(Body::id_t(nBodies) - 1);
	scene->forces.syncSizesOfContainers();
	// the totals' array, written inline (addForceUnsynced is a call per particle and does the same: total[id] += f)
	Vector3r* force  = const_cast<Vector3r*>(&scene->forces.getForceUnsynced(0));
	Vector3r* torque = const_cast<Vector3r*>(&scene->forces.getTorqueUnsynced(0));
#pragma omp parallel for schedule(static)
	for (long id = 0; id < long(nBodies); id++) {
		if (scatterStart[id] == scatterStart[id + 1]) continue;
		Vector3r f = Vector3r::Zero(), t = Vector3r::Zero();
		for (size_t k = scatterStart[id]; k < scatterStart[id + 1]; k++) {
			f += chunkForce[scatterIndex[k]];
			t += chunkTorque[scatterIndex[k]];
		}
		force[id] += f;
		torque[id] += t;
	}
}

// Split the bonds into a fixed number of contiguous chunks, each with its own force buffer over the particles it touches:
// the sums are then made in the same order whatever the number of threads.
void ParallelBondEngine::layout(size_t nBodies)
{
	const size_t n = id1.size();
	// dropped bonds not yet compacted (after a load from file too, so that compaction comes at the same step)
	removed = std::count_if(bonded.begin(), bonded.end(), [](int s) { return s < 0; });
	if (not chunkEnds.empty() and size_t(chunkEnds.back()) != n) chunkEnds.clear(); // bonds added since keepComputed
	if (chunkEnds.empty()) {
		chunks.assign(std::min<size_t>(nChunks, std::max<size_t>(n, 1)), Chunk {});
		for (size_t k = 0; k < chunks.size(); k++) {
			chunks[k].begin = k * n / chunks.size();
			chunks[k].end   = (k + 1) * n / chunks.size();
		}
	} else { // the chunks of the whole list, kept through keepComputed: each particle's sums grouped as before
		chunks.assign(chunkEnds.size(), Chunk {});
		for (size_t k = 0; k < chunks.size(); k++) {
			chunks[k].begin = k ? size_t(chunkEnds[k - 1]) : 0;
			chunks[k].end   = size_t(chunkEnds[k]);
		}
	}
	local1.resize(n);
	local2.resize(n);
	std::vector<long>                   stamp(nBodies, -1);
	std::vector<int>                    localOf(nBodies, 0);
	std::vector<std::pair<int, size_t>> owners; // (particle, buffer entry), in chunk order
	size_t                              offset = 0;
	for (size_t c = 0; c < chunks.size(); c++) {
		Chunk& ch = chunks[c];
		ch.offset = offset;
		int count = 0;
		for (size_t b = ch.begin; b < ch.end; b++) {
			for (int id : { id1[b], id2[b] }) {
				if (stamp[id] == long(c)) continue;
				stamp[id]   = long(c);
				localOf[id] = count++;
				owners.push_back({ id, offset + localOf[id] });
			}
			local1[b] = localOf[id1[b]];
			local2[b] = localOf[id2[b]];
		}
		offset += count;
	}
	std::stable_sort(owners.begin(), owners.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
	scatterStart.assign(nBodies + 1, 0);
	scatterIndex.resize(owners.size());
	for (size_t k = 0; k < owners.size(); k++) {
		scatterStart[owners[k].first + 1]++;
		scatterIndex[k] = owners[k].second;
	}
	for (size_t id = 0; id < nBodies; id++)
		scatterStart[id + 1] += scatterStart[id];
	// bond types: one per (role, radius1, radius2); their constants are refreshed every step (refreshTypes)
	std::map<std::tuple<int, Real, Real>, int> typeOf;
	typeKeys.clear();
	bondType.resize(n);
	for (size_t b = 0; b < n; b++) {
		const auto key   = std::make_tuple(role[b], radius1[b], radius2[b]);
		auto       found = typeOf.find(key);
		if (found == typeOf.end()) {
			found = typeOf.emplace(key, int(typeKeys.size())).first;
			typeKeys.push_back(key);
		}
		bondType[b] = found->second;
	}
	types.resize(typeKeys.size());
	chunkForce.assign(offset, Vector3r::Zero());
	chunkTorque.assign(offset, Vector3r::Zero());
	layoutBodies = nBodies;
	layoutBonds  = n;
}

// Whether this process computes bond b: both particles are in its scene and it integrates one of them. Serial: every bond;
// under yade.mpy a subdomain's own bonds and those to the copies of its neighbours' particles.
YADE_BOND_INLINE bool ParallelBondEngine::computed(size_t b) const
{
	if (allOwn) return true;
	const Particle &p1 = particles[id1[b]], &p2 = particles[id2[b]];
	return p1.here and p2.here and (p1.own or p2.own);
}

// Normal, penetration and shear increment as Ig2_Sphere_Sphere_ScGeom (avoidGranularRatcheting=False), for the n bonds from
// first on. The contact point lies on the normal, arm1 from centre 1 and arm2 from centre 2, so that every omega x arm is a
// multiple of omega x n. Written over plain arrays (a particle's state read at its offset in the gathered array) so that the
// compiler vectorises the loop: each bond's normal needs a square root and a division, the slowest steps of the bond.
YADE_BOND_INLINE void ParallelBondEngine::kinematics(size_t first, size_t n, Real dt, KinematicsBlock& k) const
{
	constexpr long stride = sizeof(Particle) / sizeof(Real);
	static_assert(sizeof(Particle) % sizeof(Real) == 0, "the gathered particles are read as an array of Real");
	const Real* pos    = particles[0].pos.data();
	const Real* vel    = particles[0].vel.data();
	const Real* angVel = particles[0].angVel.data();
	const Real* old    = normal[0].data();
	const int*  i1     = &id1[first];
	const int*  i2     = &id2[first];
	const Real* r1     = &radius1[first];
	const Real* r2     = &radius2[first];
	const Real  halfDt = 0.5 * dt;
#pragma omp simd
	for (size_t i = 0; i < n; i++) {
		const long a = i1[i] * stride, b = i2[i] * stride, o = 3 * long(first + i);
		const Real dx = pos[b] - pos[a], dy = pos[b + 1] - pos[a + 1], dz = pos[b + 2] - pos[a + 2];
		const Real dist = std::sqrt(dx * dx + dy * dy + dz * dz), inv = 1 / dist;
		const Real nx = dx * inv, ny = dy * inv, nz = dz * inv;
		const Real penetration = r1[i] + r2[i] - dist;
		const Real arm1 = r1[i] - 0.5 * penetration, arm2 = r2[i] - 0.5 * penetration;
		// rotation of the contact frame since the last step, to carry the shear force along
		const Real mx = old[o], my = old[o + 1], mz = old[o + 2];
		k.ox[i]         = my * nz - mz * ny;
		k.oy[i]         = mz * nx - mx * nz;
		k.oz[i]         = mx * ny - my * nx;
		const Real wx = angVel[a] + angVel[b], wy = angVel[a + 1] + angVel[b + 1], wz = angVel[a + 2] + angVel[b + 2];
		const Real twist = halfDt * (mx * wx + my * wy + mz * wz);
		k.tx[i]          = twist * mx;
		k.ty[i]          = twist * my;
		k.tz[i]          = twist * mz;
		// relative velocity at the contact point: (v2 - v1) - (arm2 w2 + arm1 w1) x n
		const Real ax = arm2 * angVel[b] + arm1 * angVel[a], ay = arm2 * angVel[b + 1] + arm1 * angVel[a + 1],
		           az = arm2 * angVel[b + 2] + arm1 * angVel[a + 2];
		const Real ux = (vel[b] - vel[a]) - (ay * nz - az * ny);
		const Real uy = (vel[b + 1] - vel[a + 1]) - (az * nx - ax * nz);
		const Real uz = (vel[b + 2] - vel[a + 2]) - (ax * ny - ay * nx);
		const Real un = nx * ux + ny * uy + nz * uz;
		k.sx[i]          = (ux - un * nx) * dt;
		k.sy[i]          = (uy - un * ny) * dt;
		k.sz[i]          = (uz - un * nz) * dt;
		k.nx[i]          = nx;
		k.ny[i]          = ny;
		k.nz[i]          = nz;
		k.penetration[i] = penetration;
		k.arm1[i]        = arm1;
		k.arm2[i]        = arm2;
	}
}

// Rotation of particle 1 relative to particle 2 since bonding, split into bending (vector) and twist, as ScGeom6D.
YADE_BOND_INLINE Vector3r ParallelBondEngine::relativeRotation(size_t b, const Vector3r& n, Real& twist) const
{
	Quaternionr delta(particles[id1[b]].ori * rotation0[b] * particles[id2[b]].ori.conjugate());
	if (delta.w() < 0) delta.coeffs() *= -1; // the same rotation, with angle in [0, pi]
	const Vector3r v  = delta.vec();
	const Real     s2 = v.squaredNorm();
	Vector3r       theta;
	if (s2 < 1e-6) theta = 2 * (1 + s2 * (1. / 6 + s2 * (3. / 40))) * v; // 2 asin(s)/s, series to s^4: error below s^6 = 1e-18
	else {
		const Real s = math::sqrt(s2);
		theta        = (2 * math::atan2(s, delta.w()) / s) * v;
	}
	twist = theta.dot(n);
	return theta - twist * n;
}

// Add force f1 on particle 1 (-f1 on particle 2) at the contact point, and the couple m1 on particle 1 (-m1 on 2). Each particle's
// torque is updated once: a second update of the same sum, read whole right after its parts were stored, would wait for them.
YADE_BOND_INLINE void ParallelBondEngine::applyForce(size_t b, const Kinematics& k, const Vector3r& f1, const Vector3r& m1, Accumulator& acc) const
{
	const int      i = local1[b], j = local2[b];
	const Vector3r c = k.normal.cross(f1); // (contact point - centre) x f1 = arm n x f1
	acc.force[i] += f1;
	acc.force[j] -= f1;
	acc.torque[i] += k.arm1 * c + m1;
	acc.torque[j] += k.arm2 * c - m1;
}

// An intact bond: elastic forces and moments (Eqs. 4-7), then the failure check (Eq. 10) with the tractions of Eqs. 8-9; every
// equation is the role's (ParallelBondRole), as in the law functor.
YADE_BOND_INLINE void ParallelBondEngine::bond(size_t b, const Kinematics& k, Energies& e, Accumulator& acc)
{
	const BondType&         type = types[bondType[b]];
	const ParallelBondRole& r    = *type.role;
	const auto& __restrict__ s   = type.section; // nothing the bond stores aliases it
	const Real              fn   = r.normalForce(initialPenetration[b] - k.penetration, s);
	Vector3r&               fs   = shearForce[b];
	ParallelBondPhys::rotateShear(fs, k.orthonormalAxis, k.twistAxis);
	fs -= r.shearStiffness(s) * k.shearIncrement;
	Vector3r bending = Vector3r::Zero();
	Real     twist   = 0;
	if (r.moments) bending = relativeRotation(b, k.normal, twist);
	const Vector3r mb = r.moments ? r.bendingMoment(bending, s) : Vector3r::Zero();
	const Vector3r mt = r.moments ? r.twistingMoment(twist, k.normal, s) : Vector3r::Zero();
	if (r.breakable) {
		const auto t     = r.tractions(fn, fs.squaredNorm(), r.moments ? mb.norm() : 0, r.moments ? mt.norm() : 0, s);
		const Real index = r.failureIndex(t);
		e.maxIndex       = math::max(e.maxIndex, index);
		if (size_t(role[b]) < e.roleMaxIndex.size()) e.roleMaxIndex[role[b]] = math::max(e.roleMaxIndex[role[b]], index);
		if (index >= 1) { // Eq. 10 (ParallelBondRole::fails)
			const Real released = r.storedEnergy(fn * fn, fs.squaredNorm(), mb.squaredNorm(), mt.squaredNorm(), s);
			e.fracture += released;
			breakBond(b, k, r.release(t), released);
			return;
		}
	}
	// the moments as sustained by particle 2: particle 1 gets -(mb + mt)
	applyForce(b, k, fn * k.normal - fs, r.moments ? Vector3r(-(mb + mt)) : Vector3r::Zero(), acc);
	if (scene->trackEnergy) e.elastic += r.storedEnergy(fn * fn, fs.squaredNorm(), mb.squaredNorm(), mt.squaredNorm(), s);
}

void ParallelBondEngine::breakBond(size_t b, const Kinematics& k, const ParallelBondRole::Release& g, Real energy)
{
	if (recordBreaks and particles[id1[b]].own) {
#pragma omp critical(ParallelBondBreakRecord)
		breaks->add(
		        scene->iter,
		        scene->time,
		        particles[id1[b]].pos + k.arm1 * k.normal,
		        k.normal,
		        id1[b],
		        id2[b],
		        roleTable[role[b]]->id,
		        g.GI,
		        g.GII,
		        energy);
	}
	shearForce[b] = Vector3r::Zero();
	// particles pressed together go on as a crack-face contact from the next step
	bonded[b] = (k.penetration > 0) ? 0 : -1;
}

// What is left of a broken bond: repulsion while the particles overlap, Coulomb friction, no tension.
YADE_BOND_INLINE void ParallelBondEngine::crackFace(size_t b, const Kinematics& k, Energies& e, Accumulator& acc)
{
	if (k.penetration <= 0) {
		bonded[b]     = -1;
		shearForce[b] = Vector3r::Zero();
		return;
	}
	const Real kn = contact[b][0], ks = contact[b][1];
	Vector3r&  fs = shearForce[b];
	Real       slip;
	ParallelBondPhys::rotateShear(fs, k.orthonormalAxis, k.twistAxis);
	const Real fn = ParallelBondPhys::crackFaceForces(kn, ks, contact[b][2], k.penetration, k.shearIncrement, fs, slip);
	e.friction += slip;
	if (scene->trackEnergy) e.contactElastic += ParallelBondPhys::contactEnergy(kn, ks, fn, fs);
	applyForce(b, k, -fn * k.normal - fs, Vector3r::Zero(), acc);
}

// The constants of every bond type from its role as it is now (a user may change a role between steps): a few types per lattice.
void ParallelBondEngine::refreshTypes()
{
	for (size_t t = 0; t < types.size(); t++) {
		const ParallelBondRole& r = *roleTable[std::get<0>(typeKeys[t])];
		types[t]                  = BondType { &r, r.section(std::get<1>(typeKeys[t]), std::get<2>(typeKeys[t])) };
	}
}

// Whether a role's stiffness changed since the last step (the stable step changes with it); notes which roles need orientations.
bool ParallelBondEngine::rolesChanged()
{
	bool changed = seenRoles.size() != roleTable.size();
	seenRoles.resize(roleTable.size());
	needOrientations = false;
	for (size_t r = 0; r < roleTable.size(); r++) {
		const ParallelBondRole& role = *roleTable[r];
		const RoleStiffness     c { role.kn, role.ks, role.radiusMultiplier, role.moments };
		const RoleStiffness&    old = seenRoles[r];
		changed          = changed or c.kn != old.kn or c.ks != old.ks or c.radiusMultiplier != old.radiusMultiplier or c.moments != old.moments;
		seenRoles[r]     = c;
		needOrientations = needOrientations or role.moments;
	}
	return changed;
}

void ParallelBondEngine::action()
{
	if (id1.empty()) return;
	const size_t nBodies = scene->bodies->size();
	bool         changed = rolesChanged();
	if (nBodies != layoutBodies or id1.size() != layoutBonds or chunks.empty()) {
		layout(nBodies);
		changed = true;
	}
	// masses may have changed too when the user changes O.dt; a break turns a bond into a contact of another stiffness
	if (changed or stateChanged or scene->dt != checkedDt) criticalDt = criticalTimeStep();
	limitTimeStep();
	checkedDt    = scene->dt;
	stateChanged = false;
	refreshTypes();
	gather(nBodies);
	const Real            dt = scene->dt;
	std::vector<Energies> energies(chunks.size());
	std::vector<long>     dropped(chunks.size(), 0);
	// Static: each thread takes the same chunks every step, and so the same bonds and nearly the same particles as its share of
	// gather, scatter and the integrator; their memory stays in its core's cache instead of passing between the cores (on a
	// small lattice, whose arrays fit in a core's cache, that traffic cost more than the second thread gave).
#pragma omp parallel for schedule(static)
	for (long c = 0; c < long(chunks.size()); c++) {
		Energies e; // local: the chunks' entries share cache lines
		dropped[c]  = chunk(c, dt, e);
		energies[c] = e;
	}
	scatter(nBodies);
	Energies sum;
	maxFailureIndex = 0;
	maxFailureIndexByRole.assign(roleTable.size(), std::numeric_limits<Real>::quiet_NaN());
	std::fill_n(maxFailureIndexByRole.begin(), std::min(roleTable.size(), sum.roleMaxIndex.size()), Real(0));
	for (size_t c = 0; c < chunks.size(); c++) {
		maxFailureIndex = math::max(maxFailureIndex, energies[c].maxIndex);
		for (size_t r = 0; r < std::min(roleTable.size(), sum.roleMaxIndex.size()); r++)
			maxFailureIndexByRole[r] = math::max(maxFailureIndexByRole[r], energies[c].roleMaxIndex[r]);
		sum.elastic += energies[c].elastic;
		sum.fracture += energies[c].fracture;
		sum.contactElastic += energies[c].contactElastic;
		sum.friction += energies[c].friction;
		removed += dropped[c];
		stateChanged = stateChanged or dropped[c] > 0;
	}
	stateChanged = stateChanged or sum.fracture != 0; // released energy is positive for every break
	if (scene->trackEnergy) {
		scene->energy->add(sum.elastic, "bondElastic", elasticIx, /*reset*/ true);
		scene->energy->add(sum.contactElastic, "contactElastic", contactIx, /*reset*/ true);
		if (sum.fracture != 0) scene->energy->add(sum.fracture, "bondFracture", fractureIx, /*reset*/ false);
		if (sum.friction != 0) scene->energy->add(sum.friction, "contactFriction", frictionIx, /*reset*/ false);
	}
	if (compactDropped and removed > long(id1.size()) / 16) compact();
}

// The bonds of one chunk; returns how many were dropped. Compiled twice, for baseline x86-64 and for x86-64-v3 (AVX2, FMA),
// the one for the machine chosen at load time: YADE's own build is baseline.
[[gnu::target_clones("arch=x86-64-v3", "default"), gnu::flatten]] long ParallelBondEngine::chunk(size_t c, Real dt, Energies& e)
{
	const Chunk& ch  = chunks[c];
	const size_t end = (size_t(c) + 1 < chunks.size()) ? chunks[c + 1].offset : chunkForce.size();
	std::fill(chunkForce.begin() + ch.offset, chunkForce.begin() + end, Vector3r::Zero()); // by the thread that adds to them
	std::fill(chunkTorque.begin() + ch.offset, chunkTorque.begin() + end, Vector3r::Zero());
	Accumulator acc { &chunkForce[ch.offset], &chunkTorque[ch.offset] };
	long         gone = 0;
	Energies     elsewhere; // the terms another process counts
	// The kinematics of a block of bonds first, then their forces: the square root and division of each bond's normal
	// are independent across the block and overlap, instead of each bond's force waiting for its own.
	KinematicsBlock block;
	for (size_t first = ch.begin; first < ch.end; first += blockSize) {
		const size_t n = std::min(blockSize, ch.end - first);
		kinematics(first, n, dt, block);
		for (size_t i = 0; i < n; i++) {
			const size_t b = first + i;
			if (bonded[b] < 0 or not computed(b)) continue;
			// a bond across two subdomains is computed on both, with the same arithmetic: its energies and its break count
			// on the process of its first particle only
			Energies&        counted = (allOwn or particles[id1[b]].own) ? e : elsewhere;
			const Kinematics k       = block[i];
			if (bonded[b]) bond(b, k, counted, acc);
			else
				crackFace(b, k, counted, acc);
			normal[b] = k.normal;
			gone += (bonded[b] < 0);
		}
	}
	return gone;
}

// Gershgorin's bound: the highest frequency of the bonded lattice is at most sqrt(2 k / m) per particle, k the sum of its bonds'
// largest stiffnesses (translation) or k_s A arm^2 + k_n I (rotation), so a step up to sqrt(2 m / k) is stable. Under selective
// mass scaling (LatticeIntegrator.massScale s along the axes) a bond's largest stiffness per unit mass is that of
// S^-1/2 (kn n n^T + ks (1 - n n^T)) S^-1/2, at most max(kn - ks, 0) |S^-1/2 n|^2 + ks / min(s): it depends on the bond's
// direction, the stiff fibres' along the heavy axis.
Real ParallelBondEngine::criticalTimeStep() const
{
	const size_t nBodies = scene->bodies->size();
	Vector3r     scale   = Vector3r::Ones(); // the translational inertia per axis the integrator gives the bodies
	for (const auto& e : scene->engines)
		if (const auto* integrator = dynamic_cast<const LatticeIntegrator*>(e.get())) scale = integrator->massScale;
	const bool        scaled = scale != Vector3r::Ones();
	std::vector<Real> kt(nBodies, 0), kr(nBodies, 0); // kt: the stiffnesses over the inertia's scale along their directions
	for (size_t b = 0; b < id1.size(); b++) {
		if (bonded[b] < 0) continue;
		Real kn, ks, bendingStiffness = 0;
		if (bonded[b]) {
			const ParallelBondRole& r = *roleTable[role[b]];
			const auto              s = r.section(radius1[b], radius2[b]);
			kn                        = s.knA;
			ks                        = s.ksA;
			if (r.moments) bendingStiffness = math::max(s.knI, s.ksJ);
		} else {
			kn = contact[b][0];
			ks = contact[b][1];
		}
		const Real largest = scaled ? ks / scale.minCoeff() + math::max(kn - ks, Real(0)) * normal[b].cwiseAbs2().cwiseQuotient(scale).sum()
		                            : math::max(kn, ks);
		kt[id1[b]] += largest;
		kt[id2[b]] += largest;
		kr[id1[b]] += ks * radius1[b] * radius1[b] + bendingStiffness;
		kr[id2[b]] += ks * radius2[b] * radius2[b] + bendingStiffness;
	}
	Real dt = std::numeric_limits<Real>::infinity();
	for (size_t id = 0; id < nBodies; id++) {
		const auto& body = (*scene->bodies)[id];
		if (not body) continue;
		const State& s = *body->state;
		if (kt[id] > 0 and s.mass > 0) dt = math::min(dt, math::sqrt(2 * s.mass / kt[id]));
		if (kr[id] > 0 and s.inertia.minCoeff() > 0) dt = math::min(dt, math::sqrt(2 * s.inertia.minCoeff() / kr[id]));
	}
	return dt;
}

void ParallelBondEngine::limitTimeStep()
{
	if (not limitDt or not(scene->dt > criticalDt)) return;
	LOG_WARN(
	        "O.dt = " << scene->dt << " s exceeds the stable time step of the parallel bonds, " << criticalDt
	                  << " s (Gershgorin bound sqrt(2 m / k)): reduced to " << criticalDt << " s. Set a smaller O.dt, or limitDt=False to keep it.");
	scene->dt = criticalDt;
	dtLimited++;
}

// Drop the entries of bonds that broke and separated, keeping the order of the others.
void ParallelBondEngine::compact()
{
	keepOnly([this](size_t b) { return bonded[b] >= 0; });
	removed = 0;
}

// Keep the bonds for which keep(b) holds, in their order; bonds kept through keepComputed keep their chunks.
template <class Keep> void ParallelBondEngine::keepOnly(Keep keep)
{
	size_t            out = 0;
	std::vector<long> ends;
	for (size_t b = 0, c = 0; b < id1.size(); b++) {
		for (; c < chunkEnds.size() and size_t(chunkEnds[c]) <= b; c++)
			ends.push_back(long(out));
		if (not keep(b)) continue;
		id1[out]                = id1[b];
		id2[out]                = id2[b];
		role[out]               = role[b];
		bonded[out]             = bonded[b];
		radius1[out]            = radius1[b];
		radius2[out]            = radius2[b];
		initialPenetration[out] = initialPenetration[b];
		normal[out]             = normal[b];
		shearForce[out]         = shearForce[b];
		rotation0[out]          = rotation0[b];
		contact[out]            = contact[b];
		out++;
	}
	if (not chunkEnds.empty()) {
		ends.resize(chunkEnds.size(), long(out));
		chunkEnds = ends;
	}
	for (auto* v : { &id1, &id2, &role, &bonded })
		v->resize(out);
	for (auto* v : { &radius1, &radius2, &initialPenetration })
		v->resize(out);
	for (auto* v : { &normal, &shearForce, &contact })
		v->resize(out);
	rotation0.resize(out);
	layoutBonds = 0; // lay the chunks out again at the next step
}

long ParallelBondEngine::keepComputed()
{
	if (not scene) scene = Omega::instance().getScene().get();
	const size_t nBodies = scene->bodies->size();
	const size_t before  = id1.size();
	if (before == 0) return 0;
	layout(nBodies); // the chunks of the list as it is
	chunkEnds.clear();
	for (const Chunk& ch : chunks)
		chunkEnds.push_back(long(ch.end));
	gather(nBodies);
	keepOnly([this](size_t b) { return computed(b); });
	for (auto* v : { &id1, &id2, &role, &bonded })
		v->shrink_to_fit();
	for (auto* v : { &radius1, &radius2, &initialPenetration })
		v->shrink_to_fit();
	for (auto* v : { &normal, &shearForce, &contact })
		v->shrink_to_fit();
	rotation0.shrink_to_fit();
	removed = std::count_if(bonded.begin(), bonded.end(), [](int st) { return st < 0; });
	return long(before - id1.size());
}

long ParallelBondEngine::adopt(bool all)
{
	if (not scene) scene = Omega::instance().getScene().get();
	if (scene->isPeriodic) throw std::invalid_argument("ParallelBondEngine.adopt: periodic scenes are not supported");
	// a pair the scene's collider could find stays an interaction: the engine must not own it twice
	Collider* collider = nullptr;
	for (const auto& e : scene->engines)
		if (not collider) collider = dynamic_cast<Collider*>(e.get());
	auto visible = [&](const Body* b1, const Body* b2) {
		if (not collider or all or not b1->isBounded() or not b2->isBounded()) return false;
#ifdef YADE_MPI
		return collider->mayCollide(b1, b2, scene->subdomain);
#else
		return collider->mayCollide(b1, b2);
#endif
	};
	struct Taken {
		shared_ptr<Interaction> I;
		int                     roleIndex;
	};
	std::vector<Taken>                     taken;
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
		if (visible(b1, b2)) continue;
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
		shearForce.push_back(phys.shearForce);
		const Quaternionr& q1 = geom6 ? geom6->initialOrientation1 : Body::byId(t.I->getId1(), scene)->state->ori;
		const Quaternionr& q2 = geom6 ? geom6->initialOrientation2 : Body::byId(t.I->getId2(), scene)->state->ori;
		rotation0.push_back(q1.conjugate() * q2);
		contact.push_back(Vector3r(phys.contactKn, phys.contactKs, phys.tangensOfFrictionAngle));
	}
	for (const auto& t : taken)
		scene->interactions->erase(t.I->getId1(), t.I->getId2(), t.I->linIx);
	criticalDt = criticalTimeStep();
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
