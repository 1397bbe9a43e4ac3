#include "AbiProbe.hpp"
#include <core/Scene.hpp>
#include <pkg/common/NormShearPhys.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/ScGeom.hpp>

namespace yade {

YADE_PLUGIN((AbiProbe));

void AbiProbe::action()
{
	dt               = scene->dt;
	iter             = scene->iter;
	time             = scene->time;
	found            = false;
	const auto& body = Body::byId(bodyId, scene);
	if (not body) return;
	pos  = body->state->pos;
	vel  = body->state->vel;
	mass = body->state->mass;
	if (const auto* sphere = dynamic_cast<const Sphere*>(body->shape.get())) radius = sphere->radius;
	const auto interaction = scene->interactions->find(interactionIds[0], interactionIds[1]);
	if (not interaction or not interaction->isReal()) return;
	const auto* geom = dynamic_cast<const ScGeom*>(interaction->geom.get());
	const auto* phys = dynamic_cast<const NormShearPhys*>(interaction->phys.get());
	if (not geom or not phys) return;
	penetrationDepth = geom->penetrationDepth;
	normal           = geom->normal;
	contactPoint     = geom->contactPoint;
	kn               = phys->kn;
	ks               = phys->ks;
	normalForce      = phys->normalForce;
	shearForce       = phys->shearForce;
	found            = true;
}

} // namespace yade
