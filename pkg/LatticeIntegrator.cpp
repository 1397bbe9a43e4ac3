#include "LatticeIntegrator.hpp"
#include "ParallelBondEngine.hpp"
#include <lib/high-precision/Constants.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace yade {

YADE_PLUGIN((LatticeIntegrator));
CREATE_LOGGER(LatticeIntegrator);

namespace {
	// NewtonIntegrator::cundallDamp2nd: each component of the acceleration scaled by 1 -+ damping, opposing the motion.
	inline void damp(Real damping, Real dt, const Vector3r& vel, Vector3r& accel)
	{
		for (int i = 0; i < 3; i++) {
			const Real x = accel[i] * (vel[i] + 0.5 * dt * accel[i]);
			accel[i] *= 1 - damping * Real((Real(0) < x) - (x < Real(0)));
		}
	}
	// The rotation by angVel over dt as a quaternion, as Eigen's AngleAxis gives it: (cos h, sin h axis), h = |angVel| dt / 2. For
	// h below 1e-3 the series of cos h and sin h / h to h^4, whose errors (h^6 / 720, h^6 / 5040) lie far below rounding.
	inline Quaternionr increment(const Vector3r& angVel, Real angle2, Real dt)
	{
		const Real h2 = 0.25 * angle2 * dt * dt;
		if (h2 < 1e-6) {
			const Real  w = 1 - h2 * (0.5 - h2 * (1. / 24));
			const Real  s = 0.5 * dt * (1 - h2 * (1. / 6 - h2 * (1. / 120)));
			Quaternionr q;
			q.w()   = w;
			q.vec() = s * angVel;
			return q;
		}
		const Real angle = math::sqrt(angle2);
		return Quaternionr(AngleAxisr(angle * dt, angVel / angle));
	}
	// A body's translational kinetic energy over its mass, times 2: sum s_i v_i^2 under mass scaling, |v|^2 (NewtonIntegrator's
	// arithmetic, to the bit) without.
	inline Real twiceTranslational(const Vector3r& vel, bool scaled, const Vector3r& scale)
	{
		return scaled ? vel.dot(scale.cwiseProduct(vel)) : vel.squaredNorm();
	}
	// Quaternion::normalize: q / |q|. A unit quaternion times a unit increment is off unit by rounding only; there one Newton step
	// for 1/|q| (no square root, no division, whose latency the loop otherwise waits for) gives |q| = 1 as exactly: its error,
	// 3/8 e^2 for |q|^2 = 1 + e, lies far below rounding for |e| < 1e-9.
	inline void normalize(Quaternionr& q)
	{
		const Real e = q.squaredNorm() - 1;
		if (math::abs(e) < 1e-9) q.coeffs() *= 1 - 0.5 * e;
		else
			q.normalize();
	}
}

const char* LatticeIntegrator::unsupported()
{
	if (scene->isPeriodic) return "a periodic cell";
	if (densityScaling) return "density scaling";
#ifdef YADE_BODY_CALLBACK
	if (not callbacks.empty()) return "body callbacks";
#endif
	// The bodies' own flags: scanned when the container's size changes (a clump adds its own body) or while such a body was
	// seen; otherwise read in the last step's loop, which visits every body anyway (a second pass is a cache miss per Body).
	const auto& bodies = scene->bodies->body;
	if (bodies.size() != checkedBodies or otherBodies) {
		otherBodies = false;
		for (const auto& b : bodies)
			otherBodies = otherBodies or (b and not supported(*b));
		checkedBodies = bodies.size();
	}
	return otherBodies ? "clumps or aspherical bodies" : nullptr;
}

void LatticeIntegrator::action()
{
	if (not(massScale.minCoeff() > 0) or not std::isfinite(massScale.maxCoeff()))
		throw std::invalid_argument("LatticeIntegrator.massScale must be positive and finite on every axis");
	if (const char* why = unsupported()) {
		// NewtonIntegrator has one mass per body: its loop cannot take a step with another inertia along one axis
		if (massScale != Vector3r::Ones())
			throw std::runtime_error(
			        std::string("LatticeIntegrator.massScale is not (1, 1, 1), which only its own loop takes: this step has ") + why);
		fallbacks++;
		NewtonIntegrator::action();
		return;
	}
	integrate();
}

// NewtonIntegrator::action for standalone spheres in an aperiodic scene without density scaling: the same arithmetic in the
// same order, but the rotation increment's series and the energy terms, summed over the bodies before they are added. The
// bodies go in 32 blocks, statically over the threads: each thread takes nearly the particles it gathered in the bond engine.
void LatticeIntegrator::integrate()
{
	constexpr long nBlocks = 32; // as many as the bond engine's chunks: even shares for 1, 2, 4, ... threads
	const long     n       = long(scene->bodies->body.size());
	// the container sized for every body (addMaxId leaves it synced when it is), so that each body's total is read from its
	// array inline instead of by a call per body (ForceContainer's accessors are not inline)
	if (n > 0) scene->forces.addMaxId(Body::id_t(n - 1));
	scene->forces.syncSizesOfContainers();
	scene->forces.sync();
	if (warnNoForceReset and scene->forces.lastReset < scene->iter)
		LOG_WARN(
		        "O.forces last reset in step " << scene->forces.lastReset << ", while the current step is " << scene->iter
		                                       << ". Did you forget to include ForceResetter in O.engines?");
	const Vector3r* force  = n > 0 ? &scene->forces.getForce(0) : nullptr;
	const Vector3r* torque = n > 0 ? &scene->forces.getTorque(0) : nullptr;
	Real           maxDisp = 0, dissipated = 0, kinTrans = 0, kinRot = 0, gravityWork = 0;
	bool           other = false;
#pragma omp parallel for schedule(static) reduction(max : maxDisp) reduction(+ : dissipated, kinTrans, kinRot, gravityWork) reduction(|| : other)
	for (long k = 0; k < nBlocks; k++) {
		Sums sums;
		integrateRange(k * n / nBlocks, (k + 1) * n / nBlocks, force, torque, sums);
		maxDisp = math::max(maxDisp, sums.maxDisp);
		dissipated += sums.dissipated;
		kinTrans += sums.kinTrans;
		kinRot += sums.kinRot;
		gravityWork += sums.gravityWork;
		other = other or sums.other;
	}
	maxVelocitySq = maxDisp;
	otherBodies   = other; // for the next step's check
	if (scene->trackEnergy) {
		if (damping != 0) scene->energy->add(dissipated, "nonviscDamp", nonviscDampIx, /*non-incremental*/ false);
		if (not kinSplit) scene->energy->add(kinTrans + kinRot, "kinetic", kinEnergyIx, /*non-incremental*/ true);
		else {
			scene->energy->add(kinTrans, "kinTrans", kinEnergyTransIx, true);
			scene->energy->add(kinRot, "kinRot", kinEnergyRotIx, true);
		}
		scene->energy->add(gravityWork, "gravWork", fieldWorkIx, /*non-incremental*/ false);
	}
}

// The bodies from begin to end (ids), their totals in force and torque. Compiled twice, for baseline x86-64 and x86-64-v3 (AVX2),
// the one for the machine chosen at load time; the file is compiled without fused multiply-adds (CMakeLists.txt), which round
// otherwise than NewtonIntegrator's baseline arithmetic and would move runs whose course turns on rounding (doc/benchmarks.md).
[[gnu::target_clones("arch=x86-64-v3", "default"), gnu::flatten]] void
LatticeIntegrator::integrateRange(long begin, long end, const Vector3r* force, const Vector3r* torque, Sums& sums)
{
	const Real  dt         = scene->dt;
	const auto& bodies     = scene->bodies->body; // the container's vector: BodyContainer::operator[] is not inline
	const Real  damping    = this->damping;
	const bool  damped     = damping != 0;
	const bool  hasGravity = gravity != Vector3r::Zero();
	const bool  energy     = scene->trackEnergy;
	// the translational inertia along each axis (selective mass scaling); unscaled, the arithmetic is NewtonIntegrator's to the bit
	const bool     scaled = massScale != Vector3r::Ones();
	const Vector3r scale  = massScale;
	for (long id = begin; id < end; id++) {
		ParallelBondEngine::prefetchState(bodies, id);
		const Body* b = bodies[id].get();
		if (not b) continue;
		sums.other = sums.other or not supported(*b);
		if ((mask > 0) and not b->maskCompatible(mask)) continue;
#ifdef YADE_MPI
		if (scene->subdomain != b->subdomain or b->getIsSubdomain() or b->getIsFluidDomainBbox()) continue;
#endif
		State&          s       = *b->state;
		const unsigned  blocked = s.blockedDOFs;
		const Vector3r& f       = force[id];
		const Vector3r& m       = torque[id];
		if (energy) { // NewtonIntegrator::updateEnergy, before the velocities change; summed here, added once
			if (damped and s.isDamped)
				sums.dissipated += (s.vel.cwiseAbs().dot((f + s.mass * gravity).cwiseAbs()) + s.angVel.cwiseAbs().dot(m.cwiseAbs())) * damping * dt;
			sums.kinTrans += 0.5 * s.mass * twiceTranslational(s.vel, scaled, scale);
			sums.kinRot += 0.5 * s.angVel.dot(s.inertia.cwiseProduct(s.angVel));
			sums.gravityWork -= gravity.dot(s.vel) * s.mass * dt;
		}
		if (blocked != State::DOF_ALL) {
			Vector3r linAccel, angAccel;
			if (blocked == 0) {
				const Vector3r a = scaled ? Vector3r(f.cwiseQuotient(s.mass * scale)) : Vector3r(f / s.mass);
				linAccel         = dampGravity ? Vector3r(a + gravity) : a;
				angAccel = m.cwiseQuotient(s.inertia);
			} else {
				linAccel = angAccel = Vector3r::Zero();
				for (int i = 0; i < 3; i++) {
					if (not(blocked & State::axisDOF(i, false)))
						linAccel[i] += f[i] / (scaled ? s.mass * scale[i] : s.mass) + (dampGravity ? gravity[i] : Real(0));
					if (not(blocked & State::axisDOF(i, true))) angAccel[i] += m[i] / s.inertia[i];
				}
			}
			if (damped and s.isDamped) damp(damping, dt, s.vel, linAccel);
			if (not dampGravity and hasGravity)
				for (int i = 0; i < 3; i++)
					if (not(blocked & State::axisDOF(i, false))) linAccel[i] += gravity[i];
			s.vel += dt * linAccel;
			if (damped and s.isDamped) damp(damping, dt, s.angVel, angAccel);
			s.angVel += dt * angAccel;
		}
		s.pos += s.vel * dt;
		const Real angle2 = s.angVel.squaredNorm();
		if (angle2 != 0) s.ori = increment(s.angVel, angle2, dt) * s.ori;
		normalize(s.ori);
		if (b->bound) { // NewtonIntegrator::saveMaximaDisplacement: above 1 tells the collider to run
			const Vector3r disp = s.pos - b->bound->refPos;
			const Real     most = math::max(math::abs(disp[0]), math::max(math::abs(disp[1]), math::abs(disp[2])));
			sums.maxDisp        = math::max(sums.maxDisp, (not most or most < b->bound->sweepLength) ? Real(0.5) : Real(2));
		}
	}
}

Real LatticeIntegrator::kineticEnergy() const
{
	const bool scaled = massScale != Vector3r::Ones();
	Real       sum    = 0;
	for (const auto& b : scene->bodies->body) {
		if (not b or not b->isStandalone()) continue; // a clump's members move with it
		const State& s = *b->state;
		sum += 0.5 * s.mass * twiceTranslational(s.vel, scaled, massScale) + 0.5 * s.angVel.dot(s.inertia.cwiseProduct(s.angVel));
	}
	return sum;
}

} // namespace yade
