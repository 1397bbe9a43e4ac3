#include "SphereNewtonIntegrator.hpp"
#include <core/Bound.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>

namespace yade {

YADE_PLUGIN((SphereNewtonIntegrator));
CREATE_LOGGER(SphereNewtonIntegrator);

namespace {
	// Cundall's local damping of the 2nd order, as NewtonIntegrator::cundallDamp2nd.
	inline void damp(Real damping, Real dt, const Vector3r& vel, Vector3r& accel)
	{
		for (int i = 0; i < 3; i++)
			accel[i] *= 1 - damping * math::sign(accel[i] * (vel[i] + 0.5 * dt * accel[i]));
	}
	// f / mass + g on the free axes, as NewtonIntegrator::computeAccel (and computeAccelWithoutGravity for g = 0: adding a
	// zero vector changes no bit).
	inline Vector3r linear(const Vector3r& f, Real mass, const Vector3r& g, unsigned blocked)
	{
		if (blocked == 0) return f / mass + g;
		Vector3r out(Vector3r::Zero());
		for (int i = 0; i < 3; i++)
			if (!(blocked & State::axisDOF(i, false))) out[i] += f[i] / mass + g[i];
		return out;
	}
	// torque / inertia on the free rotations, as NewtonIntegrator::computeAngAccel.
	inline Vector3r angular(const Vector3r& m, const Vector3r& inertia, unsigned blocked)
	{
		if (blocked == 0) return m.cwiseQuotient(inertia);
		Vector3r out(Vector3r::Zero());
		for (int i = 0; i < 3; i++)
			if (!(blocked & State::axisDOF(i, true))) out[i] += m[i] / inertia[i];
		return out;
	}
	inline Vector3r freeGravity(const Vector3r& g, unsigned blocked)
	{
		if (blocked == 0) return g;
		Vector3r out(Vector3r::Zero());
		for (int i = 0; i < 3; i++)
			if (!(blocked & State::axisDOF(i, false))) out[i] = g[i];
		return out;
	}
	// The turn by angVel over dt as a unit quaternion, q = (cos(theta/2), sin(theta/2) angVel/|angVel|) with
	// theta = |angVel| dt. For theta < 1e-3 the series: sin(h)/h = 1 - h^2/6 + h^4/120 and cos(h) = 1 - h^2/2 + h^4/24 - h^6/720,
	// h = theta/2, truncated below h^6/5040 resp. h^8/40320 (< 1e-22 relative): the same quaternion to rounding.
	inline Quaternionr turn(const Vector3r& angVel, Real angle2, Real dt)
	{
		const Real h2 = 0.25 * angle2 * dt * dt;
		if (h2 < 0.25e-6) {
			const Real s = 0.5 * dt * (1 - h2 * (1. / 6 - h2 * (1. / 120)));
			const Real c = 1 - h2 * (0.5 - h2 * (1. / 24 - h2 * (1. / 720)));
			return Quaternionr(c, s * angVel[0], s * angVel[1], s * angVel[2]);
		}
		const Real angle = math::sqrt(angle2);
		return Quaternionr(AngleAxisr(angle * dt, angVel / angle));
	}
}

// Why this scene needs NewtonIntegrator's own loop (nullptr: it does not).
const char* SphereNewtonIntegrator::unsupported() const
{
	if (scene->isPeriodic) return "periodic cell";
	if (densityScaling) return "densityScaling";
	if (mask > 0) return "mask";
	if (kinSplit and scene->trackEnergy) return "kinSplit";
#ifdef YADE_BODY_CALLBACK
	if (not callbacks.empty()) return "callbacks";
#endif
#ifdef YADE_MPI
	if (scene->subdomain != 0) return "MPI subdomain";
#endif
	if (not indexFlat) return "clumps, aspherical bodies or MPI subdomain bodies";
	return nullptr;
}

// Check the index against the container (a body added, erased, clumped or made aspherical since the last step) and rebuild it
// if needed; returns whether every body can be moved by the flat loop. The check is a pointer and two flags per body.
bool SphereNewtonIntegrator::reindex()
{
	auto&  bodies = *scene->bodies;
	size_t k      = 0;
	bool   same = true, movable = true;
	for (const auto& b : bodies) {
		if (not b) continue;
		same    = same and k < entries.size() and entries[k].body == b.get() and entries[k].state == b->state.get();
		movable = movable and b->clumpId == Body::ID_NONE and not(exactAsphericalRot and b->isAspherical());
#ifdef YADE_MPI
		movable = movable and b->subdomain == scene->subdomain and not b->getIsSubdomain() and not b->getIsFluidDomainBbox();
#endif
		k++;
	}
	if (not same or k != entries.size()) {
		entries.clear();
		for (const auto& b : bodies)
			if (b) entries.push_back({ b.get(), b->state.get(), b->getId() });
	}
	indexFlat = movable;
	return indexFlat;
}

void SphereNewtonIntegrator::action()
{
	reindex();
	const char* reason = unsupported();
	flat               = (reason == nullptr);
	why                = reason ? reason : "";
	if (not flat) {
		NewtonIntegrator::action();
		return;
	}
	flatStep();
}

void SphereNewtonIntegrator::flatStep()
{
	scene->forces.sync();
	if (warnNoForceReset and scene->forces.lastReset < scene->iter)
		LOG_WARN(
		        "O.forces last reset in step " << scene->forces.lastReset << ", while the current step is " << scene->iter
		                                       << ". Did you forget to include ForceResetter in O.engines?");
	const Real dt          = scene->dt;
	const bool trackEnergy = scene->trackEnergy;
	const long n           = long(entries.size());
	Real       maxima      = 0;
#pragma omp parallel for schedule(static) reduction(max : maxima)
	for (long k = 0; k < n; k++) {
		const Entry& e    = entries[k];
		State&       s    = *e.state;
		const auto&  f    = scene->forces.getForce(e.id);
		const auto&  m    = scene->forces.getTorque(e.id);
		const auto   dofs = s.blockedDOFs;
		if (trackEnergy) { // NewtonIntegrator::updateEnergy for a standalone sphere
			if (damping != 0 and s.isDamped) {
				scene->energy->add(s.vel.cwiseAbs().dot((f + s.mass * gravity).cwiseAbs()) * damping * dt, "nonviscDamp", nonviscDampIx, false);
				scene->energy->add(s.angVel.cwiseAbs().dot(m.cwiseAbs()) * damping * dt, "nonviscDamp", nonviscDampIx, false);
			}
			const Real translation = .5 * s.mass * s.vel.squaredNorm();
			const Real rotation    = 0.5 * s.angVel.dot(s.inertia.cwiseProduct(s.angVel));
			scene->energy->add(translation + rotation, "kinetic", kinEnergyIx, true);
			scene->energy->add(-gravity.dot(s.vel) * s.mass * dt, "gravWork", fieldWorkIx, false);
		}
		if (dofs != State::DOF_ALL) {
			Vector3r linAccel;
			if (dampGravity) { // gravity damped with the rest, as NewtonIntegrator's default
				linAccel = linear(f, s.mass, gravity, dofs);
				if (s.isDamped) damp(damping, dt, s.vel, linAccel);
			} else {
				linAccel = linear(f, s.mass, Vector3r::Zero(), dofs);
				if (s.isDamped) damp(damping, dt, s.vel, linAccel);
				linAccel += freeGravity(gravity, dofs);
			}
			s.vel += dt * linAccel;
			Vector3r angAccel = angular(m, s.inertia, dofs);
			if (s.isDamped) damp(damping, dt, s.angVel, angAccel);
			s.angVel += dt * angAccel;
		}
		s.pos += s.vel * dt;
		const Real angle2 = s.angVel.squaredNorm();
		if (angle2 != 0) s.ori = turn(s.angVel, angle2, dt) * s.ori;
		s.ori.normalize();
		// NewtonIntegrator::saveMaximaDisplacement: a mark for the collider, 2 when a body left its swept bound
		if (const Bound* bound = e.body->bound.get()) {
			const Vector3r d    = s.pos - bound->refPos;
			const Real     disp = math::max(math::abs(d[0]), math::max(math::abs(d[1]), math::abs(d[2])));
			maxima              = math::max(maxima, (disp == 0 or disp < bound->sweepLength) ? Real(0.5) : Real(2));
		}
	}
	maxVelocitySq = maxima;
}

} // namespace yade
