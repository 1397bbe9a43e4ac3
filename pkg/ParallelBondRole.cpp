#include "ParallelBondRole.hpp"
#include <stdexcept>

namespace yade {

YADE_PLUGIN((ParallelBondRole));
CREATE_LOGGER(ParallelBondRole);

void ParallelBondRole::restore()
{
	kn               = accepted.kn;
	ks               = accepted.ks;
	GIc              = accepted.GIc;
	GIIc             = accepted.GIIc;
	sigmaC           = accepted.sigmaC;
	tauC             = accepted.tauC;
	radiusMultiplier = accepted.radiusMultiplier;
	momentFactor     = accepted.momentFactor;
}

void ParallelBondRole::check(const char* attr, Real value, bool allowZero) const
{
	if (math::isnan(value) or value < 0 or (value == 0 and not allowZero)) {
		throw std::invalid_argument(
		        std::string("ParallelBondRole '") + name + "': " + attr + " must be " + (allowZero ? ">= 0" : "> 0") + ", got "
		        + boost::lexical_cast<std::string>(value));
	}
}

// One mode of Eqs. 8-9: keep energy and strength consistent, taking whichever of the two was assigned.
Real ParallelBondRole::deriveEnergy(
        const char* energyName, Real& energy, const char* strengthName, Real& strength, Real k, Real oldEnergy, Real oldStrength) const
{
	const bool energySet = energy != oldEnergy, strengthSet = strength != oldStrength;
	if (strengthSet and not energySet) {
		check(strengthName, strength, k == 0);
		return (k > 0) ? strength * strength / (2 * k) : energy;
	}
	check(energyName, energy, false);
	if (strengthSet) check(strengthName, strength, k == 0);
	const Real derived = math::sqrt(2 * k * energy);
	if (strengthSet and energySet and math::abs(derived - strength) > 1e-9 * derived) {
		throw std::invalid_argument(
		        std::string("ParallelBondRole '") + name + "': give " + energyName + " or " + strengthName + ", not both (" + strengthName
		        + " = sqrt(2 k " + energyName + "))");
	}
	strength = derived;
	return energy;
}

void ParallelBondRole::postLoad(ParallelBondRole&)
{
	static const Real nan = std::numeric_limits<Real>::quiet_NaN();
	// Before the first validation every input counts as newly given, energies first.
	const Inputs old = (accepted.kn > 0) ? accepted : Inputs { nan, nan, nan, nan, sigmaC, tauC, nan, nan };
	try {
		check("kn", kn, false);
		check("ks", ks, true);
		check("radiusMultiplier", radiusMultiplier, false);
		check("momentFactor", momentFactor, true);
		if (math::isinf(kn) or math::isinf(ks)) throw std::invalid_argument("ParallelBondRole '" + name + "': kn and ks must be finite");
		GIc  = deriveEnergy("GIc", GIc, "sigmaC", sigmaC, kn, old.GIc, old.sigmaC);
		GIIc = deriveEnergy("GIIc", GIIc, "tauC", tauC, ks, old.GIIc, old.tauC);
	} catch (const std::invalid_argument&) {
		if (accepted.kn > 0) restore();
		throw;
	}
	accepted = Inputs { kn, ks, GIc, GIIc, sigmaC, tauC, radiusMultiplier, momentFactor };
}

} // namespace yade
