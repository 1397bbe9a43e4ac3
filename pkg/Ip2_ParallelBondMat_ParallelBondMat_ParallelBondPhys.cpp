#include "Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys.hpp"
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys));

void Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys::go(
        const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction)
{
	if (interaction->phys) return;
	const auto* mat1 = static_cast<const ParallelBondMat*>(m1.get());
	const auto* mat2 = static_cast<const ParallelBondMat*>(m2.get());
	const auto* geom = YADE_CAST<const ScGeom*>(interaction->geom.get());
	auto        phys = shared_ptr<ParallelBondPhys>(new ParallelBondPhys());
	// Crack-face contact: half the harmonic mean of the particles' stiffnesses 2 E R, as Ip2_FrictMat_FrictMat_FrictPhys.
	const Real kn1 = mat1->young * geom->radius1, kn2 = mat2->young * geom->radius2;
	const Real ks1 = kn1 * mat1->poisson, ks2 = kn2 * mat2->poisson;
	phys->contactKn              = (kn1 + kn2 > 0) ? 2 * kn1 * kn2 / (kn1 + kn2) : 0;
	phys->contactKs              = (ks1 + ks2 > 0) ? 2 * ks1 * ks2 / (ks1 + ks2) : 0;
	phys->tangensOfFrictionAngle = math::tan(math::min(mat1->frictionAngle, mat2->frictionAngle));
	phys->kn                     = phys->contactKn;
	phys->ks                     = phys->contactKs;
	interaction->phys            = phys;
	if (bondRole) bond(*interaction, bondRole);
}

void Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys::bond(Interaction& interaction, const shared_ptr<ParallelBondRole>& role)
{
	auto* geom = dynamic_cast<ScGeom*>(interaction.geom.get());
	auto* phys = dynamic_cast<ParallelBondPhys*>(interaction.phys.get());
	if (not geom or not phys) throw std::invalid_argument("bond: the interaction needs ScGeom and ParallelBondPhys");
	if (not role) throw std::invalid_argument("bond: role is None");
	phys->role               = role;
	phys->bonded             = true;
	phys->initialPenetration = geom->penetrationDepth;
	phys->shearForce         = Vector3r::Zero();
	phys->normalForce        = Vector3r::Zero();
	phys->bendingMoment      = Vector3r::Zero();
	phys->twistingMoment     = Vector3r::Zero();
	const auto section       = role->section(geom->radius1, geom->radius2);
	phys->kn                 = section.knA;
	phys->ks                 = section.ksA;
	if (auto* geom6 = dynamic_cast<ScGeom6D*>(geom)) {
		Scene* scene = Omega::instance().getScene().get();
		geom6->initRotations(*Body::byId(interaction.getId1(), scene)->state, *Body::byId(interaction.getId2(), scene)->state);
	}
}

void Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys::pyBond(const shared_ptr<Interaction>& interaction, const shared_ptr<ParallelBondRole>& role)
{
	if (not interaction) throw std::invalid_argument("bond: interaction is None");
	bond(*interaction, role);
}

} // namespace yade
